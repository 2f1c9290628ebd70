#!/usr/bin/env python3
"""Folds of the knowledge base's movable categories, for training with categories held out.

Fold K of N holds every movable (or "both") category of data/knowledge/categories.json whose key's
SHA-1, read as a number, is K modulo N: a split that depends on nothing but the name, so that the
same category is held out by csg-train (--exclude-targets) and evaluated apart by csg-eval
(--targets / --exclude-targets), and by the PyTorch prototype (scripts/prototype/pairwise.py).

  scripts/heldout-folds.py [--folds 5] [--knowledge data/knowledge/categories.json] [--out out/folds]

Writes OUT/fold-K.txt, one key per line. Python 3 standard library only.
"""
import argparse
import hashlib
import json
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--folds", type=int, default=5)
    ap.add_argument("--knowledge", default="data/knowledge/categories.json")
    ap.add_argument("--out", default="out/folds")
    a = ap.parse_args()
    if a.folds < 2:
        print("heldout-folds.py: --folds must be at least 2", file=sys.stderr)
        return 2
    cats = json.load(open(a.knowledge, encoding="utf-8"))["categories"]
    folds = [[] for _ in range(a.folds)]
    for key, c in cats.items():
        if c.get("role", "both") == "stationary":
            continue
        folds[int(hashlib.sha1(key.encode()).hexdigest(), 16) % a.folds].append(key)
    os.makedirs(a.out, exist_ok=True)
    for k, keys in enumerate(folds):
        with open(os.path.join(a.out, f"fold-{k}.txt"), "w", encoding="utf-8") as f:
            f.write(f"# fold {k} of {a.folds}: movable categories held out (scripts/heldout-folds.py)\n")
            f.write("\n".join(sorted(keys)) + "\n")
        print(f"fold {k}: {len(keys)} categories")
    return 0


if __name__ == "__main__":
    sys.exit(main())
