#!/usr/bin/env python3
"""A ProcTHOR-10K-sized JSON Lines file from the shared ProcTHOR houses, for scale runs.

  scripts/make-scale-houses.py [--data ../shared/data] [--houses 10000] [--distinct K] OUT.jsonl.gz

Reads every house of the public sets the project uses (docs/results.md; fetched by
scripts/fetch-data.sh): procthor/houses/*.json (27 ProcTHOR-10K houses), procthor_more/ram81-1k,
roseh-ai2-tiny and roseh-ai2-objaverse-tiny (*.jsonl.gz), in that order, and writes them round-robin
over the sets, again and again, until OUT has --houses lines. Each line is the house unchanged
except its "id", which is made unique: "<set>/<file stem>:<line>#<copy>". The first K lines of the
10,000-house file are the K-house file. With --distinct K only the first K houses of that order are
used, cycled (copy c of house k is line c*K + k): a 10,000-house file of 10 copies of the
1,000-house one, so that a time measured at both sizes compares the same houses (`--distinct 1000`).
With --same-ids as well, every copy keeps the id of its first copy: the tools seed a house's
episodes from its id, so the copies repeat the 1,000 houses' episodes exactly and the file is 10
times their work, which times a tool's growth without the sampling noise of new episodes (its
outputs then repeat ids; for timing only).
The asset database the loader finds for OUT is the one of procthor/ (give csg tools
--asset-db DATA/procthor/asset-database.json when OUT is elsewhere). The output is not committed.
"""
import argparse
import gzip
import json
import os
import sys


def sources(data):
    sets = []
    folder = os.path.join(data, "procthor", "houses")
    if os.path.isdir(folder):
        houses = []
        for name in sorted(os.listdir(folder)):
            if name.endswith(".json"):
                with open(os.path.join(folder, name), encoding="utf-8") as f:
                    houses.append((f"procthor/{name[:-5]}:1", json.load(f)))
        sets.append(houses)
    for rel in ("ram81-1k/train.jsonl.gz", "ram81-1k/val.jsonl.gz", "roseh-ai2-tiny/tiny-train.jsonl.gz",
                "roseh-ai2-tiny/tiny-val.jsonl.gz", "roseh-ai2-tiny/tiny-test.jsonl.gz",
                "roseh-ai2-objaverse-tiny/train.jsonl.gz", "roseh-ai2-objaverse-tiny/val.jsonl.gz",
                "roseh-ai2-objaverse-tiny/test.jsonl.gz"):
        path = os.path.join(data, "procthor_more", rel)
        if not os.path.exists(path):
            continue
        houses = []
        with gzip.open(path, "rt", encoding="utf-8") as f:
            for k, line in enumerate(f, 1):
                if line.strip():
                    houses.append((f"{rel.split('/')[0]}/{rel.split('/')[1].split('.')[0]}:{k}", json.loads(line)))
        sets.append(houses)
    return [s for s in sets if s]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data"))
    ap.add_argument("--houses", type=int, default=10000)
    ap.add_argument("--distinct", type=int, default=0, help="cycle the first K houses of the mix (0 = all)")
    ap.add_argument("--same-ids", action="store_true", help="with --distinct: copies keep the first copy's id")
    args = ap.parse_args()
    if args.same_ids and args.distinct <= 0:
        print("error: --same-ids needs --distinct K", file=sys.stderr)
        return 2
    sets = sources(args.data)
    if not sets:
        print(f"error: no ProcTHOR houses under {args.data} (scripts/fetch-data.sh fetches them)", file=sys.stderr)
        return 2
    # Round-robin over the sets, each cycled: the mix is the same at every prefix length.
    order, index = [], [0] * len(sets)
    while len(order) < args.houses:
        for s, houses in enumerate(sets):
            if len(order) == args.houses:
                break
            k = index[s]
            index[s] += 1
            order.append((s, k % len(houses), k // len(houses)))
    if args.distinct > 0:
        base = order[:args.distinct]
        order = [(s, k, copy if args.same_ids else c * 1000 + copy)
                 for c in range(args.houses // len(base) + 1) for s, k, copy in base]
        order = order[:args.houses]
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    tmp = args.out + ".part"
    with gzip.open(tmp, "wt", encoding="utf-8", compresslevel=6) as out:
        for s, k, copy in order:
            name, house = sets[s][k]
            house = dict(house)
            house["id"] = f"{name}#{copy}"
            out.write(json.dumps(house, separators=(",", ":")) + "\n")
    os.replace(tmp, args.out)
    distinct = len({(s, k) for s, k, _ in order})
    print(f"{args.out}: {len(order)} houses, {distinct} distinct, from {len(sets)} sets")
    return 0


if __name__ == "__main__":
    sys.exit(main())
