#!/usr/bin/env python3
"""Rewrites io::default_pickup_categories() in src/io/roles.cpp from the knowledge base: every key
and alias of data/knowledge/categories.json whose role is "movable", sorted (the importers' role
rule without a knowledge base; IoRoles.DefaultListIsTheShippedKnowledgeBase keeps the two equal).
Run scripts/format.sh afterwards.

  scripts/kb-pickup-list.py [--knowledge data/knowledge/categories.json] [--source src/io/roles.cpp]
"""
import argparse
import json
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--knowledge", default="data/knowledge/categories.json")
    ap.add_argument("--source", default="src/io/roles.cpp")
    a = ap.parse_args()
    names = set()
    for key, c in json.load(open(a.knowledge, encoding="utf-8"))["categories"].items():
        if c.get("role") == "movable":
            names.add(key)
            names.update(c.get("aliases", []))
    src = open(a.source, encoding="utf-8").read()
    start = src.index("constexpr const char* kPickupNames[] = {")
    end = src.index("};", start) + 2
    body = "constexpr const char* kPickupNames[] = {" + ", ".join(json.dumps(n) for n in sorted(names)) + "};"
    with open(a.source, "w", encoding="utf-8") as f:
        f.write(src[:start] + body + src[end:])
    print(f"{a.source}: {len(names)} movable names")
    return 0


if __name__ == "__main__":
    sys.exit(main())
