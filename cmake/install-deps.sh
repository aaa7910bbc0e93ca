#!/usr/bin/env bash
# Installs the Debian 12 packages halleyvs needs. Idempotent: when everything is
# present it only checks (dpkg-query) and returns; otherwise it runs
# `apt-get update` once and installs what is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libvisp-dev          # ViSP 3.5.0: features, servo, simulator, pose
  libeigen3-dev        # fixed-size linear algebra in the hot path
  libopencv-dev        # cv::solveP3P for the first pose, cv::moments for the gray-level centroid
  libgtest-dev         # unit tests (GoogleTest + ctest)
  visp-images-data     # ViSP's recorded sequences: the cube frames of tests/test_dot_tracker.cpp
  libbenchmark-dev     # hvs-bench (Google Benchmark)
  nlohmann-json3-dev   # scenario files
  libcli11-dev         # app options
  python3-matplotlib   # figures, run with Debian's /usr/bin/python3
  pybind11-dev         # the Python module halleyvs (src/python), built for Debian's /usr/bin/python3
  python3-dev          # Python.h for that module (pybind11-dev does not depend on it)
  python3-numpy        # the module's arrays in and out
  python3-pytest       # its tests (tests/python, ctest label python)
  python3-jsonschema   # test scenario.schema_validates: data/scenario.schema.json against the reader
  slurm-wlm munge      # tests/test_slurm_cluster.sh: a one-node Slurm cluster runs apps/hvs-sweep/slurm/
  parallel             # tests/test_sweep_parallel.sh: the README's GNU parallel line
  doxygen              # the API reference (cmake --build build --target doc)
  clang-format-14      # .ci/lint: formatting (.clang-format)
  clang-tidy-14        # .ci/lint: static analysis (.clang-tidy), run-clang-tidy-14
  clang libclang-rt-14-dev   # fuzz targets (tests/run.sh --fuzz): clang 14 with libFuzzer, ASan, UBSan
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
