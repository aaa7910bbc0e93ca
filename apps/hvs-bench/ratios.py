#!/usr/bin/python3
"""Ratio table of hvs-bench's JSON output (Markdown), for the README.

    hvs-bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true \\
              --benchmark_format=json > bench.json
    /usr/bin/python3 apps/hvs-bench/ratios.py bench.json

Each figure is the median over the repetitions (the "median" aggregate; without repetitions, the median of
the runs of each benchmark). Times are CPU times of the benchmark's thread: on a shared, loaded machine the
wall-clock times also count the other processes. A loop iteration's time is the per_iteration counter of
BM_LoopIteration (see hvs-bench's main.cpp). A missing benchmark (e.g. filtered out) prints as n/a.
Exit status: 0 (the targets are reported, not enforced), 2 on unreadable input.
"""
import json
import statistics
import sys

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
STATES = ("initial", "desired")


def load(path):
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    runs = {}
    medians = {}  # insertion order: the order of the output
    for b in doc.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        if b.get("error_occurred"):
            continue
        cpu = b["cpu_time"] * UNIT[b.get("time_unit", "ns")]
        real = b["real_time"] * UNIT[b.get("time_unit", "ns")]
        entry = {"cpu": cpu, "real": real, "loop": b.get("per_iteration"), "loop_real": b.get("per_iteration_real")}
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = entry
        else:
            runs.setdefault(name, []).append(entry)
    for name, entries in runs.items():
        if name not in medians:
            medians[name] = {k: (statistics.median(e[k] for e in entries) if entries[0][k] is not None else None)
                             for k in entries[0]}
    return doc.get("context", {}), medians


def main(argv):
    if len(argv) != 2:
        print("usage: ratios.py BENCH.json", file=sys.stderr)
        return 2
    try:
        ctx, m = load(argv[1])
    except (OSError, ValueError, KeyError) as e:
        print(f"ratios.py: {argv[1]}: {e}", file=sys.stderr)
        return 2

    def cpu(name):
        e = m.get(name)
        return e["cpu"] if e else None

    def loop(name):
        e = m.get(name)
        return e["loop"] if e and e["loop"] is not None else None

    def fmt_us(x):
        return "n/a" if x is None else f"{x * 1e6:.2f}"

    print(f"Machine: {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} x {ctx.get('mhz_per_cpu', '?')} MHz, "
          f"load average {', '.join(f'{x:.1f}' for x in ctx.get('load_avg', []))}; {ctx.get('date', '?')}; "
          "medians of CPU times (us).\n")

    # Times.
    print("| benchmark | initial | desired |")
    print("|---|---|---|")
    laws = []  # in the order of the output, which is hvs::lawNames()
    for n in m:
        if n.startswith("BM_Law/") and n.split("/")[1] not in laws:
            laws.append(n.split("/")[1])
    for law in laws:
        print(f"| BM_Law/{law} | {fmt_us(cpu(f'BM_Law/{law}/initial'))} | {fmt_us(cpu(f'BM_Law/{law}/desired'))} |")
    for law in ("D", "C", "M"):
        print(f"| BM_vpServo/{law} | {fmt_us(cpu(f'BM_vpServo/{law}/initial'))} | "
              f"{fmt_us(cpu(f'BM_vpServo/{law}/desired'))} |")
    print(f"| BM_PointHessians | {fmt_us(cpu('BM_PointHessians'))} | |")
    print(f"| BM_Pose | {fmt_us(cpu('BM_Pose'))} | |")
    print("\n| loop iteration (per_iteration) | depth true | depth pose | centered circle (true) | image (true) |")
    print("|---|---|---|---|---|")
    for law in laws:
        print(f"| BM_LoopIteration/{law} | {fmt_us(loop(f'BM_LoopIteration/{law}/true'))} | "
              f"{fmt_us(loop(f'BM_LoopIteration/{law}/pose'))} | {fmt_us(loop(f'BM_LoopIteration/{law}/circle'))} | "
              f"{fmt_us(loop(f'BM_LoopIteration/{law}/image'))} |")

    # Ratios: (label, numerator per state, denominator per state, target).
    rows = []
    for law in ("D", "C", "M"):
        rows.append((f"{law} / vpServo {law}", lambda s, l=law: cpu(f"BM_Law/{l}/{s}"),
                     lambda s, l=law: cpu(f"BM_vpServo/{l}/{s}"), 1.0))
    for law, target in (("Ki", 1.3), ("N", 1.3), ("G", 1.3), ("K", 2.2), ("Ks", 2.2)):
        rows.append((f"{law} / C", lambda s, l=law: cpu(f"BM_Law/{l}/{s}"), lambda s: cpu(f"BM_Law/C/{s}"), target))
    for depth, target in (("true", 2.0), ("pose", 4.0)):
        for law in ("D", "C", "M", "G", "N", "K", "Ks", "Ki"):
            rows.append((f"loop {law} ({depth} depth) / {law}", lambda s, l=law, d=depth: loop(f"BM_LoopIteration/{l}/{d}"),
                         lambda s, l=law: cpu(f"BM_Law/{l}/{s}"), target))
    # The image sensor (render, track) against the Gaussian one, same law, same run (issue: at most 120 times).
    for law in ("C", "Ki"):
        rows.append((f"loop {law} (image) / loop {law} (gaussian, true depth)",
                     lambda s, l=law: loop(f"BM_LoopIteration/{l}/image"),
                     lambda s, l=law: loop(f"BM_LoopIteration/{l}/true"), 120.0))
    print("\n| ratio of medians | target | initial | desired | met |")
    print("|---|---|---|---|---|")
    missed = 0
    for label, num, den, target in rows:
        vals = []
        for s in STATES:
            a, b = num(s), den(s)
            vals.append(a / b if a is not None and b else None)
        known = [v for v in vals if v is not None]
        met = "n/a" if not known else ("yes" if max(known) <= target else "no")
        missed += met == "no"
        cells = " | ".join("n/a" if v is None else f"{v:.2f}" for v in vals)
        print(f"| {label} | <= {target:g} | {cells} | {met} |")
    print(f"\n{missed} target(s) missed (a loop iteration is compared with its law at each state; "
          "\"met\" takes the larger ratio).")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
