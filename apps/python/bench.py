#!/usr/bin/python3
"""What a call from Python costs (docs/performance.md, "From Python"), timed with timeit:

    PYTHONPATH=build/python /usr/bin/python3 apps/python/bench.py \
        --hvs-bench build/apps/hvs-bench/hvs-bench --hvs-servo build/apps/hvs-servo/hvs-servo

1. law.compute() of every law on the paper's initial state (three points, true depths), against the same law in C++
   on the same state (hvs-bench's BM_Law/<law>/initial, median CPU time of 5 repetitions): the difference is the
   cost of the conversions (numpy arrays to ViSP and back) and of the call;
2. run_servo(paper_scenario(), law, iterations=N) against the same run of hvs-servo --output (its CSV written to a
   temporary folder), both in CPU time (user + system, what a loaded machine disturbs least): the process's minus
   that of hvs-servo --help (its start-up: loading ViSP and OpenCV), medians of --runs runs each, alternated.
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import tempfile
import time
import timeit

import numpy as np

import halleyvs

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--hvs-bench", required=True)
parser.add_argument("--hvs-servo", required=True)
parser.add_argument("--runs", type=int, default=5)
parser.add_argument("--laws", default="C,Ki,Reach", help="laws of the run_servo comparison")
args = parser.parse_args()

sc = halleyvs.paper_scenario()


def seen(cMo):
    P = sc.target_points
    Q = P @ cMo[:3, :3].T + cMo[:3, 3]
    return np.column_stack([Q[:, 0] / Q[:, 2], Q[:, 1] / Q[:, 2], Q[:, 2]])


s, L, H = halleyvs.stack_point_features(seen(sc.initial_pose.matrix()))
ss, Ls, Hs = halleyvs.stack_point_features(seen(sc.desired_pose.matrix()))

bench = subprocess.run([args.hvs_bench, "--benchmark_filter=BM_Law/.*/initial$", "--benchmark_repetitions=5",
                        "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                       check=True, capture_output=True, text=True).stdout
cpp = {b["run_name"].split("/")[1]: b["cpu_time"] * {"ns": 1e-3, "us": 1.0}[b["time_unit"]]
       for b in json.loads(bench)["benchmarks"] if b.get("aggregate_name") == "median"}

print("| law | C++ law (us) | law.compute() from Python (us) | conversions and call (us) |")
print("|---|---|---|---|")
for name in halleyvs.law_names():
    law = halleyvs.make_law(name)
    number = 2000
    per_call = [t / number * 1e6 for t in timeit.repeat(lambda: law.compute(s, ss, L, Ls, H, Hs), number=number,
                                                         repeat=5)]
    py = statistics.median(per_call)
    print(f"| {name} | {cpp[name]:.2f} | {py:.2f} | {py - cpp[name]:.2f} |")

print()
print("| law | iterations asked, run | hvs-servo --help (s) | hvs-servo --output, CPU minus start-up (s) | run_servo, CPU (s) "
      "| ratio |")
print("|---|---|---|---|---|---|")


def child_cpu(cmd):
    """User + system CPU time of the command (a child process)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, capture_output=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


with tempfile.TemporaryDirectory() as tmp:
    for name in args.laws.split(","):
        for n in (1500, 15000):
            start, app, py = [], [], []
            for _ in range(args.runs):
                start.append(child_cpu([args.hvs_servo, "--help"]))  # loading ViSP and OpenCV, parsing options
                app.append(child_cpu([args.hvs_servo, "--law", name, "--iterations", str(n), "--output",
                                      os.path.join(tmp, "run.csv")]))
                t0 = time.process_time()
                r = halleyvs.run_servo(sc, name, iterations=n)
                py.append(time.process_time() - t0)
                # Every row of the run; Reach and PBVS end it when their task reports the goal reached.
                ran = len(r.rows["iter"])
                assert ran == n or (ran < n and r.status == "converged"), (name, n, ran, r.status)
            a, p = statistics.median(app) - statistics.median(start), statistics.median(py)
            print(f"| {name} | {n}, {ran} | {statistics.median(start):.3f} | {a:.3f} | {p:.3f} | {p / a:.2f} |")
