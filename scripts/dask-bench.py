#!/usr/bin/env python3
"""Times N localizations (default 400) in one process and on a Dask LocalCluster of W worker
processes (default 2, one thread each, loopback), in one run, checks that both give the same
bytes, and prints the load average before and after. The scenes: the shipped apartment, and the
iTHOR rooms of $CSG_DATA_DIR when present (every job a (scene, target, robot) triple).

    PYTHONPATH=build/python python3 scripts/dask-bench.py [--jobs 400] [--workers 2] [--chunk 20]
"""
import argparse
import json
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load_average():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=400)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=20, help="localizations per Dask task")
    ap.add_argument("--data", default=os.environ.get("CSG_DATA_DIR", str(ROOT.parent / "shared" / "data")))
    args = ap.parse_args()

    import csg.dask
    from distributed import Client, LocalCluster

    scenes = [str(ROOT / "data" / "scenes" / "apartment.json")]
    rooms = Path(args.data) / "ithor" / "rooms"
    if rooms.is_dir():
        scenes += [str(p) for p in sorted(rooms.glob("FloorPlan*_physics.json"))[:19]]
    targets = ["mug", "apple", "book", "towel", "the remote I left in the living room"]
    jobs = [(scenes[i % len(scenes)], targets[(i // len(scenes)) % len(targets)], None) for i in range(args.jobs)]

    print(f"load average before: {load_average()}", flush=True)
    csg.dask.run_local("localize", jobs[:1])  # load the model once, as each worker does below
    t0 = time.perf_counter()
    local = csg.dask.run_local("localize", jobs)
    t_local = time.perf_counter() - t0

    with LocalCluster(n_workers=args.workers, processes=True, threads_per_worker=1, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        # Warm-up: every worker loads the model before the clock starts (a service would keep it).
        client.run(lambda: csg.dask.run_local("localize", jobs[:1]))
        t0 = time.perf_counter()
        remote = csg.dask.localize(client, jobs, chunk=args.chunk)
        t_dask = time.perf_counter() - t0

    same = "\n".join(local) == "\n".join(remote)
    print(json.dumps({
        "localizations": len(local), "scenes": len(scenes), "workers": args.workers, "chunk": args.chunk,
        "one_process_s": round(t_local, 3), "dask_s": round(t_dask, 3), "speedup": round(t_local / t_dask, 3),
        "byte_identical": same, "load_average_after": load_average(), "cores": os.cpu_count(),
    }))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
