#!/usr/bin/env python3
"""List every category name the shipped knowledge base must cover and check that each resolves.

Sources (all under the public data folder, default ../shared/data relative to the repository):
  1. iTHOR: the "objectType" of every object in ithor/rooms/*.json (118 types).
  2. ProcTHOR: the keys and objectTypes of procthor/asset-database.json, plus every objectType
     reachable from the assetIds of procthor/houses/*.json (objects, their children, doors, windows).
  3. ProcTHOR-10K-style house lists: the objectType of every object (and child, door, window) of
     every house of procthor_more/*/*.jsonl.gz (gzip JSON Lines, one house per line). Objaverse
     types carry the prefix "Obja" ("ObjaChest"), which is dropped ("chest").
  4. ScanNet: the N (default 200) most frequent raw_category values of
     scannet_meta/scanrefer/scannetv2-labels.combined.tsv, ranked by the column "count", ties kept in
     file order.
  5. Spark-DSG: the label names of spark_dsg/label_spaces/*.yaml (uHumans2), except "unknown".
  6. Housekeep: the object and receptacle categories of housekeep/episodes/*.json.gz (objs_cats,
     recs_cats) and of the human votes housekeep/human/orm_votes_trainval.json (its objects and the
     receptacles of its "room|receptacle" pairs).

Each name is normalised as data/knowledge format "csg-knowledge" v1 prescribes (kb-format):
CamelCase and acronyms split, snake_case and hyphens become spaces, letters and digits split,
lower case, single spaces. A name resolves if it equals a category key or an alias.

The script also checks the knowledge base itself (format tag, normalised keys and aliases, no alias
colliding with another key or alias, non-empty texts, the optional role and wordnet fields).
Per data set it prints how many of its names are entries; `csg-knowledge check --names` reports the
same per data set and, for names that are not entries, how the resolver falls back. Exit status: 0 all good, 1 missing names or
an invalid knowledge base, 2 usage / unreadable input. Python 3 standard library only.
"""

import argparse
import csv
import glob
import gzip
import json
import os
import re
import sys

# Boundaries inside a CamelCase word: "counterTop" (lower|digit -> upper), "TVStand" (the last
# capital of an acronym starts the next word), and letter <-> digit ("Shelf2").
_CAMEL = [
    (re.compile(r"([a-z])([A-Z])"), r"\1 \2"),
    (re.compile(r"([A-Z]+)([A-Z][a-z])"), r"\1 \2"),
    (re.compile(r"([A-Za-z])([0-9])"), r"\1 \2"),
    (re.compile(r"([0-9])([A-Za-z])"), r"\1 \2"),
]


def normalise(name):
    """Normalised category name: lower-case words joined by single spaces."""
    s = name
    for pattern, repl in _CAMEL:
        s = pattern.sub(repl, s)
    # Underscores, hyphens and any other punctuation separate words.
    s = re.sub(r"[^A-Za-z0-9]+", " ", s)
    return " ".join(s.lower().split())


# The examples of kb-format.md, checked by --self-test.
_NORMALISE_EXAMPLES = {
    "CounterTop": "counter top", "TVStand": "tv stand", "ShowerCurtain": "shower curtain",
    "CD": "cd", "HousePlant": "house plant", "kitchen_counter": "kitchen counter",
    "Shelf2": "shelf 2", "trash-can": "trash can", "  Paper   Towel ": "paper towel",
    "wardrobe ": "wardrobe", "ArmChair": "arm chair", "Doorframe": "doorframe",
}


def self_test():
    bad = [(raw, normalise(raw), want) for raw, want in _NORMALISE_EXAMPLES.items()
           if normalise(raw) != want]
    for raw, got, want in bad:
        print("self-test: normalise(%r) = %r, expected %r" % (raw, got, want), file=sys.stderr)
    print("self-test: %d of %d normalisation examples pass"
          % (len(_NORMALISE_EXAMPLES) - len(bad), len(_NORMALISE_EXAMPLES)), file=sys.stderr)
    return 1 if bad else 0


def die(msg):
    print("kb-category-list: " + msg, file=sys.stderr)
    sys.exit(2)


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        die("%s: cannot read: %s" % (path, e.strerror))
    except json.JSONDecodeError as e:
        die("%s: line %d column %d: malformed JSON: %s" % (path, e.lineno, e.colno, e.msg))


def ithor_types(data):
    files = sorted(glob.glob(os.path.join(data, "ithor", "rooms", "*.json")))
    if not files:
        die("%s: no iTHOR room files" % os.path.join(data, "ithor", "rooms"))
    types = set()
    for path in files:
        rooms = load_json(path)
        if not isinstance(rooms, dict):
            die("%s: top level: expected an object keyed by objectId" % path)
        for oid, obj in rooms.items():
            t = obj.get("objectType") if isinstance(obj, dict) else None
            if not isinstance(t, str) or not t:
                die("%s: %s.objectType: missing or not a string" % (path, oid))
            types.add(t)
    return types


def procthor_types(data):
    db_path = os.path.join(data, "procthor", "asset-database.json")
    db = load_json(db_path)
    if not isinstance(db, dict):
        die("%s: top level: expected an object keyed by object type" % db_path)
    types = set(db)
    asset_type = {}
    for key, assets in db.items():
        if not isinstance(assets, list):
            die("%s: %s: expected a list of assets" % (db_path, key))
        for i, a in enumerate(assets):
            if not isinstance(a, dict) or not isinstance(a.get("objectType"), str):
                die("%s: %s[%d].objectType: missing or not a string" % (db_path, key, i))
            types.add(a["objectType"])
            if isinstance(a.get("assetId"), str):
                asset_type[a["assetId"]] = a["objectType"]

    unresolved = set()

    def visit(obj, path, where):
        aid = obj.get("assetId") if isinstance(obj, dict) else None
        if isinstance(aid, str):
            if aid in asset_type:
                types.add(asset_type[aid])
            else:
                unresolved.add("%s: %s" % (path, where))
        for j, child in enumerate((obj.get("children") or []) if isinstance(obj, dict) else []):
            visit(child, path, "%s.children[%d]" % (where, j))

    houses = sorted(glob.glob(os.path.join(data, "procthor", "houses", "*.json")))
    if not houses:
        die("%s: no ProcTHOR house files" % os.path.join(data, "procthor", "houses"))
    for path in houses:
        house = load_json(path)
        for section in ("objects", "doors", "windows"):
            for i, obj in enumerate(house.get(section) or []):
                visit(obj, path, "%s[%d]" % (section, i))
    for u in sorted(unresolved):
        print("kb-category-list: warning: assetId not in the asset database: " + u, file=sys.stderr)
    return types


def objaverse_type(t):
    """An Objaverse objectType without its "Obja" prefix ("ObjaChest" -> "Chest")."""
    return t[4:] if len(t) > 4 and t.startswith("Obja") and t[4].isupper() else t


def procthor_more_types(data):
    files = sorted(glob.glob(os.path.join(data, "procthor_more", "*", "*.jsonl.gz")))
    if not files:
        die("%s: no ProcTHOR house lists (*.jsonl.gz)" % os.path.join(data, "procthor_more"))
    types = set()

    def visit(obj, path, where):
        if not isinstance(obj, dict):
            die("%s: %s: expected an object" % (path, where))
        t = obj.get("objectType")
        if isinstance(t, str) and t:
            types.add(objaverse_type(t))
        for j, child in enumerate(obj.get("children") or []):
            visit(child, path, "%s.children[%d]" % (where, j))

    for path in files:
        try:
            with gzip.open(path, "rt", encoding="utf-8") as f:
                for n, line in enumerate(f, 1):
                    if not line.strip():
                        continue
                    try:
                        house = json.loads(line)
                    except json.JSONDecodeError as e:
                        die("%s: line %d: malformed JSON: %s" % (path, n, e.msg))
                    for section in ("objects", "doors", "windows"):
                        for i, obj in enumerate(house.get(section) or []):
                            visit(obj, path, "line %d.%s[%d]" % (n, section, i))
        except OSError as e:
            die("%s: cannot read: %s" % (path, e))
    return types


def spark_labels(data):
    files = sorted(glob.glob(os.path.join(data, "spark_dsg", "label_spaces", "*.yaml")))
    if not files:
        die("%s: no label spaces (*.yaml)" % os.path.join(data, "spark_dsg", "label_spaces"))
    names = set()
    entry = re.compile(r"^\s*-\s*\{\s*label:\s*\d+\s*,\s*name:\s*([^}]+?)\s*\}\s*$")
    for path in files:
        try:
            with open(path, encoding="utf-8") as f:
                for line in f:
                    m = entry.match(line)
                    if m and m.group(1) != "unknown":
                        names.add(m.group(1))
        except OSError as e:
            die("%s: cannot read: %s" % (path, e.strerror))
    return names


def housekeep_names(data):
    """Housekeep's object and receptacle categories (episodes and votes); empty without the data."""
    names = set()
    for f in sorted(glob.glob(os.path.join(data, "housekeep", "episodes", "*.json.gz"))):
        with gzip.open(f, "rt", encoding="utf-8") as fh:
            for ep in json.load(fh)["episodes"]:
                names.update(ep["objs_cats"])
                names.update(ep["recs_cats"])
    votes = os.path.join(data, "housekeep", "human", "orm_votes_trainval.json")
    if os.path.exists(votes):
        v = load_json(votes)
        names.update(v["objects"])
        names.update(rr.split("|")[1] for rr in v["room_receptacles"])
    return sorted(names)


def scannet_top(data, n):
    path = os.path.join(data, "scannet_meta", "scanrefer", "scannetv2-labels.combined.tsv")
    try:
        with open(path, encoding="utf-8", newline="") as f:
            rows = list(csv.DictReader(f, delimiter="\t"))
    except OSError as e:
        die("%s: cannot read: %s" % (path, e.strerror))
    ranked = []
    for i, row in enumerate(rows):
        try:
            count = int(row["count"])
        except (KeyError, TypeError, ValueError):
            die("%s: row %d: count: not an integer" % (path, i + 2))
        raw = row.get("raw_category")
        if not raw:
            die("%s: row %d: raw_category: missing" % (path, i + 2))
        ranked.append((-count, i, raw))
    ranked.sort()  # by count descending, then file order
    return [raw for _, _, raw in (ranked[:n] if n > 0 else ranked)]


def check_kb(kb_path):
    """Returns (name -> key map, list of problems) for the knowledge base file."""
    kb = load_json(kb_path)
    problems = []
    if not isinstance(kb, dict):
        return {}, ["top level: expected an object"]
    if kb.get("format") != "csg-knowledge":
        problems.append('format: expected "csg-knowledge"')
    if kb.get("version") not in (1, 2):
        problems.append("version: expected 1 or 2")
    cats = kb.get("categories")
    if not isinstance(cats, dict):
        return {}, problems + ["categories: expected an object"]
    resolve = {}
    for key, entry in cats.items():
        where = "categories.%s" % key
        if normalise(key) != key:
            problems.append('%s: key is not normalised (expected "%s")' % (where, normalise(key)))
        if key in resolve:
            problems.append("%s: key is already an alias of %s" % (where, resolve[key]))
        resolve.setdefault(key, key)
    for key, entry in cats.items():
        where = "categories.%s" % key
        if not isinstance(entry, dict):
            problems.append("%s: expected an object" % where)
            continue
        for field in ("location", "usage"):
            text = entry.get(field)
            if not isinstance(text, str) or not text.strip():
                problems.append("%s.%s: missing or empty text" % (where, field))
            elif not text.isascii():
                problems.append("%s.%s: not plain ASCII" % (where, field))
        known_fields = ("aliases", "role", "wordnet", "location", "usage")
        if kb.get("version") == 2:
            known_fields += ("rooms", "receptacles", "kind_of")
        for field in entry:
            if field not in known_fields:
                problems.append("%s.%s: unknown field" % (where, field))
        if "role" in entry and entry["role"] not in ("movable", "stationary", "both"):
            problems.append("%s.role: %r is not movable, stationary or both" % (where, entry["role"]))
        if "wordnet" in entry:
            senses = entry["wordnet"]
            if not isinstance(senses, list) or not all(
                    isinstance(x, str) and re.fullmatch(r"[^ A-Z]+\.n\.[0-9]+", x) for x in senses):
                problems.append("%s.wordnet: expected a list of WordNet noun senses lemma.n.NN" % where)
        aliases = entry.get("aliases", [])
        if not isinstance(aliases, list):
            problems.append("%s.aliases: expected a list" % where)
            continue
        for i, alias in enumerate(aliases):
            aw = "%s.aliases[%d]" % (where, i)
            if not isinstance(alias, str) or normalise(alias) != alias or not alias:
                problems.append("%s: alias %r is not a normalised name" % (aw, alias))
                continue
            if alias in resolve:
                problems.append('%s: "%s" already names %s' % (aw, alias, resolve[alias]))
                continue
            resolve[alias] = key
    return resolve, problems


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data", nargs="?", default=os.path.join(repo, "..", "shared", "data"),
                    help="public data folder (default: ../shared/data relative to the repository)")
    ap.add_argument("--kb", default=os.path.join(repo, "data", "knowledge", "categories.json"),
                    help="knowledge base file to check (default: data/knowledge/categories.json)")
    ap.add_argument("--scannet-top", type=int, default=0, metavar="N",
                    help="how many of the most frequent ScanNet raw categories (default 0: all)")
    ap.add_argument("--list", action="store_true",
                    help="print every required name: normalised name, sources, resolving key")
    ap.add_argument("--no-check", action="store_true",
                    help="only list the names (implies --list); do not read the knowledge base")
    ap.add_argument("--self-test", action="store_true",
                    help="check the name normalisation against the kb-format examples and exit")
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    if not os.path.isdir(args.data):
        die("%s: data folder not found" % args.data)
    if args.scannet_top < 0:
        die("--scannet-top: must be >= 0")

    sources = {}  # normalised name -> set of "source:raw name"

    def add(src, raw):
        sources.setdefault(normalise(raw), set()).add("%s:%s" % (src, raw))

    it = ithor_types(args.data)
    pt = procthor_types(args.data)
    pm = procthor_more_types(args.data)
    sn = scannet_top(args.data, args.scannet_top)
    sp = spark_labels(args.data)
    hk = housekeep_names(args.data)
    for t in hk:
        add("housekeep", t)
    for t in it:
        add("ithor", t)
    for t in pt:
        add("procthor", t)
    for t in pm:
        add("procthor_more", t)
    for t in sn:
        add("scannet", t)
    for t in sp:
        add("spark_dsg", t)

    resolve, problems = ({}, []) if args.no_check else check_kb(args.kb)
    names = sorted(sources)
    if args.list or args.no_check:
        for n in names:
            print("%s\t%s\t%s" % (n, ",".join(sorted(sources[n])), resolve.get(n, "-")))
    if args.no_check:
        return 0

    missing = [n for n in names if n not in resolve]
    kb = load_json(args.kb)
    cats = kb.get("categories", {}) if isinstance(kb, dict) else {}
    n_alias = sum(len(e.get("aliases", [])) for e in cats.values() if isinstance(e, dict))
    covered = len(names) - len(missing)
    print("required names: %d (iTHOR %d, ProcTHOR %d, ProcTHOR house lists %d, ScanNet top %d: %d, "
          "Spark-DSG %d, Housekeep %d)" % (len(names), len(it), len(pt), len(pm), args.scannet_top, len(sn),
                                           len(sp), len(hk)),
          file=sys.stderr)
    print("knowledge base: %d categories, %d aliases" % (len(cats), n_alias), file=sys.stderr)
    print("coverage: %d / %d = %.1f %%" % (covered, len(names),
                                            100.0 * covered / len(names) if names else 100.0),
          file=sys.stderr)
    for src, raw in (("ithor", it), ("procthor", pt), ("procthor_more", pm), ("scannet", sn), ("spark_dsg", sp),
                     ("housekeep", hk)):
        ns = sorted({normalise(r) for r in raw})
        hit = sum(1 for n in ns if n in resolve)
        print("  %-14s %4d / %4d = %5.1f %%" % (src, hit, len(ns), 100.0 * hit / len(ns) if ns else 100.0),
              file=sys.stderr)
    for p in problems:
        print("invalid: %s: %s" % (args.kb, p), file=sys.stderr)
    for n in missing:
        print("missing: %s  (%s)" % (n, ", ".join(sorted(sources[n]))), file=sys.stderr)
    return 1 if missing or problems else 0


if __name__ == "__main__":
    sys.exit(main())
