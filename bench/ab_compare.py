#!/usr/bin/env python3
"""Two builds of a Google Benchmark suite, interleaved: A, B, A, B, ... for --rounds rounds, then
the median time (and `of_peak` where a benchmark has it) of each benchmark in each build and
A/B. Interleaving puts both builds into the same phases of a machine whose speed drifts, which
one run after the other does not.

  bench/ab_compare.py --a /tmp/base/build/bench/csg_bench_model --b build/bench/csg_bench_model \\
      --filter 'BM_Forward/both_ways/(50|1000)$' --rounds 5

Each binary runs in the folder two levels above it (the source tree of its build folder), so
that benchmarks reading data/ find their own tree's files.
"""
import argparse
import json
import os
import statistics
import subprocess


def run(binary, flt, min_time):
    cwd = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(binary))))
    out = subprocess.run([os.path.abspath(binary), f"--benchmark_filter={flt}", f"--benchmark_min_time={min_time}",
                          "--benchmark_format=json"], cwd=cwd, capture_output=True, text=True, check=True).stdout
    return json.loads(out)["benchmarks"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a", required=True, help="the baseline benchmark binary")
    ap.add_argument("--b", required=True, help="the benchmark binary under test")
    ap.add_argument("--filter", default=".", help="--benchmark_filter for both")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--min-time", default="0.2")
    args = ap.parse_args()
    res = {"A": {}, "B": {}}
    for _ in range(args.rounds):
        for key, binary in (("A", args.a), ("B", args.b)):
            for bm in run(binary, args.filter, args.min_time):
                res[key].setdefault(bm["name"], []).append(bm)
    with open("/proc/loadavg") as f:
        print("load average at the end:", " ".join(f.read().split()[:3]))
    print("| benchmark | A | B | A / B | of_peak A | of_peak B |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, a in res["A"].items():
        b = res["B"].get(name)
        if not b:
            continue
        ta = statistics.median(x["real_time"] for x in a)
        tb = statistics.median(x["real_time"] for x in b)
        pa = statistics.median(x.get("of_peak", 0.0) for x in a)
        pb = statistics.median(x.get("of_peak", 0.0) for x in b)
        unit = a[0]["time_unit"]
        peak = f"{pa:.3f} | {pb:.3f}" if pa > 0 else "|"
        print(f"| {name} | {ta:.1f} {unit} | {tb:.1f} {unit} | {ta / tb:.3f} | {peak} |")


if __name__ == "__main__":
    main()
