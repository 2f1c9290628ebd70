#!/usr/bin/env python3
"""CSG-TL inference, libcsg vs PyTorch (eager and TorchScript), side by side.

  /usr/bin/python3 bench/pytorch_compare.py [--driver BUILD/bench/csg_bench_compare] [--sizes 10 50 200 1000]

The driver (bench/compare_driver.cpp) writes one random model of the benchmark widths (F = 300,
D_text = 200, G = 4, GAT 4x32 twice, TC 4x32, MLP 64) and one input per size N, with graphs of the
real iTHOR/ProcTHOR in-degree distribution. Both sides then run the same weights file on the same
inputs: PyTorch through tests/python/csg_torch_reference.py (plain PyTorch with PyTorch
Geometric's semantics, no_grad) in two modes: eager, and TorchScript — the reference traced per
input (torch.jit.trace), frozen (torch.jit.freeze: the weights become constants) and optimized
(torch.jit.optimize_for_inference), the strongest mode Debian's torch 1.13 has (no torch.compile);
libcsg through the driver. Every output must agree to 1e-5 relative; the script prints the latency
of each, and libcsg's speed-up over the faster PyTorch mode, as Markdown tables,
first with one thread each, then with all cores (PyTorch: its default intra-op threads; libcsg: a
batch of queries over the cores, one Workspace per thread).

Exits 0 when every output agrees, 1 on a mismatch, 77 when torch is not importable.
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import warnings

try:
    import torch
except ImportError as e:  # pragma: no cover
    print(f"SKIP: torch is not importable ({e})", file=sys.stderr)
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))
import csg_torch_reference as ref  # noqa: E402

REL = 1e-5


def find_driver():
    for d in ("build", "build-release", "../build-bench", "../build-main"):
        p = os.path.join(HERE, "..", d, "bench", "csg_bench_compare")
        if os.path.exists(p):
            return os.path.normpath(p)
    return None


def time_torch(fn, min_time, clock=time.perf_counter):
    """Median run time of fn (>= 5 runs and >= min_time s) on `clock`: wall-clock, or
    time.thread_time (this thread's CPU time) when other processes share the cores."""
    for _ in range(3):
        fn()
    t, start = [], time.perf_counter()
    while len(t) < 5 or time.perf_counter() - start < min_time:
        t0 = clock()
        fn()
        t.append(clock() - t0)
    return statistics.median(t)


class _Reference(torch.nn.Module):
    """The reference forward as a module of the graph's tensors, for tracing: the weights are
    buffers (freezing folds them), the architecture and the graph's non-tensor fields constants."""

    def __init__(self, header, T, g):
        super().__init__()
        self.header = header
        self.wkeys = list(T)
        for i, k in enumerate(self.wkeys):
            self.register_buffer(f"w{i}", T[k])
        self.gkeys = [k for k, v in g.items() if torch.is_tensor(v)]
        self.static = {k: v for k, v in g.items() if not torch.is_tensor(v)}

    def forward(self, *tensors):
        g = dict(zip(self.gkeys, tensors))
        g.update(self.static)
        return ref.forward(self.header, {k: getattr(self, f"w{i}") for i, k in enumerate(self.wkeys)}, g)


def torchscript(header, T, g):
    """The reference traced on `g`, frozen and optimized for inference; a no-argument callable."""
    mod = _Reference(header, T, g).eval()
    args = tuple(g[k] for k in mod.gkeys)
    with torch.no_grad(), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # tracer warnings about shape-dependent Python branches: per input
        ts = torch.jit.optimize_for_inference(torch.jit.freeze(torch.jit.trace(mod, args)))
    return lambda: ts(*args)


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def run_driver(driver, *args):
    out = subprocess.run([driver, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--driver", default=find_driver(), help="path of csg_bench_compare")
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 50, 200, 1000])
    ap.add_argument("--min-time", type=float, default=0.5, help="seconds of repetitions per measurement")
    ap.add_argument("--targets", type=int, default=30, help="targets per scene for the cached many-target time")
    ap.add_argument("--batch", type=int, default=32, help="queries per batch in the all-cores run")
    ap.add_argument("--keep", help="write the model and inputs here and keep them")
    args = ap.parse_args()
    if not args.driver or not os.path.exists(args.driver):
        print("error: csg_bench_compare not found; build it (cmake --build BUILD --target csg_bench_compare) "
              "and pass --driver", file=sys.stderr)
        return 2
    default_threads = torch.get_num_threads()
    cores = os.cpu_count() or 1
    work = args.keep or tempfile.mkdtemp(prefix="csg-compare-")
    subprocess.run([args.driver, "gen", work, *map(str, args.sizes)], check=True, capture_output=True)
    model = os.path.join(work, "model.csgmodel")
    header, T = ref.load_weights(model, torch.float32)

    graphs, failures = {}, 0
    rows1, rows_all = [], []
    torch.set_num_threads(1)
    for N in args.sizes:
        inp = os.path.join(work, f"input_{N}.json")
        g = ref.graph_from_json(json.load(open(inp)), torch.float32)
        graphs[N] = g
        c = run_driver(args.driver, "time", model, inp, "--min-time", str(args.min_time), "--targets", str(args.targets))
        ts = torchscript(header, T, g)
        with torch.no_grad():
            want = torch.tensor(c["prob"], dtype=torch.float32)
            err = 0.0
            for mode, fn in (("eager", lambda: ref.forward(header, T, g)), ("TorchScript", ts)):
                prob = torch.sigmoid(fn())
                e = float(((want - prob).abs() / prob.abs().clamp_min(1e-6)).max())
                if e > REL:
                    print(f"FAIL N={N}: libcsg and PyTorch {mode} differ by {e:.2e} relative (limit {REL})")
                    failures += 1
                err = max(err, e)
            t = time_torch(lambda: ref.forward(header, T, g), args.min_time)
            tcpu = time_torch(lambda: ref.forward(header, T, g), args.min_time, time.thread_time)
            ts_cpu = time_torch(ts, args.min_time, time.thread_time)
        rows1.append((N, c["E"], t * 1e6, c["median_us"], tcpu * 1e6, ts_cpu * 1e6, c["median_cpu_us"],
                      c.get("per_target_us"), err, c["gflops"]))

    all_threads = max(default_threads, cores)
    torch.set_num_threads(all_threads)
    for N in args.sizes:
        inp = os.path.join(work, f"input_{N}.json")
        with torch.no_grad():
            t = time_torch(lambda: ref.forward(header, T, graphs[N]), args.min_time)
        c = run_driver(args.driver, "time", model, inp, "--min-time", str(args.min_time), "--threads", str(cores),
                       "--batch", str(args.batch))
        rows_all.append((N, t * 1e6, c["batch_per_query_us"], c["batch_1thread_per_query_us"]))

    params = sum(v.numel() for v in T.values())
    print(f"CSG-TL forward, libcsg vs PyTorch {torch.__version__} eager and TorchScript; {cpu_name()}, {cores} cores; "
          f"model {params} parameters (F = {header['architecture']['node_features']}, "
          f"D_text = {header['architecture']['edge_text_features']}, "
          f"G = {header['architecture']['edge_numeric_features']}); median of >= {args.min_time} s of runs\n")
    print("One thread each (torch.set_num_threads(1)):\n")
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float("nan")
    print(f"Load average at the end: {load:.1f} on {cores} cores. Wall-clock and thread-CPU medians; the "
          f"ratios use CPU time, which other processes sharing the cores disturb less.\n")
    print(f"| N | edges | PyTorch eager wall (µs) | libcsg wall (µs) | PyTorch eager CPU (µs) "
          f"| TorchScript CPU (µs) | libcsg CPU (µs) | speed-up over the faster PyTorch (CPU) "
          f"| libcsg GFLOP/s | libcsg per target, {args.targets} cached (µs CPU) | best PyTorch / per target "
          f"| max rel. diff |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for N, E, tt, tc, ttc, tsc, tcc, pt, err, gf in rows1:
        best = min(ttc, tsc)
        ptxt = f"{pt:.2f}" if pt else "–"
        rtxt = f"{best / pt:.0f}×" if pt else "–"
        print(f"| {N} | {E} | {tt:.0f} | {tc:.1f} | {ttc:.0f} | {tsc:.0f} | {tcc:.1f} | {best / tcc:.1f}× | {gf:.1f} "
              f"| {ptxt} | {rtxt} | {err:.1e} |")
    print(f"\nAll cores, wall-clock (PyTorch: {all_threads} intra-op threads, one query at a time; "
          f"libcsg: batches of {args.batch} queries over {cores} threads, time per query):\n")
    print("| N | PyTorch (µs/query) | libcsg (µs/query) | speed-up | libcsg scaling vs 1 thread |")
    print("|---:|---:|---:|---:|---:|")
    for N, tt, tc, t1 in rows_all:
        print(f"| {N} | {tt:.0f} | {tc:.1f} | {tt / tc:.1f}× | {t1 / tc:.2f}× |")
    print(f"\noutputs: {len(rows1)} sizes compared (eager and TorchScript), limit {REL} relative; {failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
