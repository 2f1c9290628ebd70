#!/usr/bin/env python3
"""Converts Housekeep's human annotations of object-room-receptacle placements into the votes JSON
that `csg-eval orr --votes` reads (docs/eval.md; the public data's housekeep/human/orm_votes_trainval.json).

    scripts/housekeep-orm-votes.py AMT_DATA_DIR OUT.json

AMT_DATA_DIR is yashkant/housekeep's cos_eor/scripts/orm/amt_data/ (@ ff57c791, MIT):
  data.npy        the annotations: ranks[room-receptacle, object, annotator], as Housekeep's
                  data_reader.py reads it (a pickled dict {"ranks", "objects", "room_receptacles"}:
                  needs numpy), or as the readme there describes it (a plain 3-D array, whose
                  orders are objects.txt and room_recep.txt: read without numpy too);
  objects.txt     the objects, one per line;
  room_recep.txt  the "room|receptacle" pairs, one per line ("childs room|bottom cabinet");
  splits.yaml     objects: {train: [...], val: [...], test: [...]}.

Output (json.dumps defaults, no trailing newline, keys in this order): "source", "annotators" (the
third dimension), "meaning", "room_receptacles" (spaces -> underscores, file order), "splits" (train
and val, in splits.yaml's order), "objects": per object of train then val, {"split", "correct"
(annotators with rank > 0), "misplaced" (rank < 0)}, one count per pair. "guitar" is left out, as
Housekeep's evaluate_scores.py removes it from every split. Python 3 standard library, plus numpy for
a pickled data.npy and PyYAML when installed (a small reader of the two YAML list styles otherwise).
"""
import ast
import json
import os
import struct
import sys

SOURCE = ("yashkant/housekeep @ ff57c791, cos_eor/scripts/orm/amt_data/data.npy (+ objects.txt, room_recep.txt, "
          "splits.yaml); derived: train and val object splits only")
MEANING = ("for each object and room|receptacle: correct = annotators who listed the receptacle as a place where the "
           "object belongs in a tidy house (rank > 0 in data.npy); misplaced = annotators who listed it as a place "
           "where it is found untidy (rank < 0); the rest judged it implausible (0)")
SPLITS = ("train", "val")
DROPPED = {"guitar"}


def fail(msg):
    sys.exit(f"housekeep-orm-votes: {msg}")


def read_lines(path):
    with open(path, encoding="utf-8") as f:
        return [line.strip() for line in f if line.strip()]


def read_npy_plain(path):
    """A .npy file of a numeric dtype as (shape, flat list), without numpy."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:6] != b"\x93NUMPY":
        fail(f"{path}: not a .npy file")
    major = data[6]
    if major == 1:
        (hlen,), start = struct.unpack("<H", data[8:10]), 10
    else:
        (hlen,), start = struct.unpack("<I", data[8:12]), 12
    header = ast.literal_eval(data[start:start + hlen].decode("latin1"))
    descr, fortran, shape = header["descr"], header["fortran_order"], tuple(header["shape"])
    codes = {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I", "i8": "q", "u8": "Q",
             "f4": "f", "f8": "d", "b1": "?"}
    if not isinstance(descr, str) or descr[1:] not in codes:
        fail(f"{path}: dtype {descr!r} needs numpy (pip install numpy)")
    order = ">" if descr[0] == ">" else "<"
    n = 1
    for d in shape:
        n *= d
    body = data[start + hlen:]
    values = list(struct.unpack(f"{order}{n}{codes[descr[1:]]}", body[:n * struct.calcsize(codes[descr[1:]])]))
    if fortran:  # column-major: reorder to row-major
        strides_f = [1]
        for d in shape[:-1]:
            strides_f.append(strides_f[-1] * d)
        out = [None] * n
        for flat in range(n):
            idx, rem = [], flat
            for d in reversed(shape):
                idx.append(rem % d)
                rem //= d
            idx.reverse()
            out[flat] = values[sum(i * s for i, s in zip(idx, strides_f))]
        values = out
    return shape, values


def read_annotations(amt):
    """(room_receptacles, objects, ranks) with ranks[pair][object] = list of annotator ranks."""
    path = os.path.join(amt, "data.npy")
    pairs = read_lines(os.path.join(amt, "room_recep.txt"))
    objects = read_lines(os.path.join(amt, "objects.txt"))
    try:
        import numpy as np
    except ImportError:
        np = None
    if np is not None:
        arr = np.load(path, allow_pickle=True)
        if arr.dtype == object and arr.shape == ():
            d = arr.item()
            ranks = np.asarray(d["ranks"])
            pairs, objects = [str(p) for p in d["room_receptacles"]], [str(o) for o in d["objects"]]
        else:
            ranks = arr
        shape = ranks.shape
        nested = ranks.tolist()
    else:
        shape, flat = read_npy_plain(path)
        if len(shape) != 3:
            fail(f"{path}: expected a 3-D array [room-receptacle, object, annotator], got shape {shape}")
        a, b, c = shape
        nested = [[flat[(i * b + j) * c:(i * b + j + 1) * c] for j in range(b)] for i in range(a)]
    if len(shape) != 3 or shape[0] != len(pairs) or shape[1] != len(objects):
        fail(f"{path}: shape {tuple(shape)} does not match {len(pairs)} room|receptacle pairs x {len(objects)} objects")
    return pairs, objects, nested, shape[2]


def read_splits(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        import yaml
        doc = yaml.safe_load(text)
    except ImportError:
        doc = mini_yaml(text)
    if not isinstance(doc, dict) or not isinstance(doc.get("objects"), dict):
        fail(f"{path}: expected 'objects: {{train: [...], val: [...]}}'")
    return doc["objects"]


def mini_yaml(text):
    """The subset of YAML splits.yaml needs: nested mappings whose leaves are block ('- x') or
    flow ('[x, y]') lists of plain or quoted scalars."""
    def scalar(v):
        return v.strip().strip("'\"")

    root = {}
    stack = [(-1, root)]  # (indent of a key line, the mapping under it)
    pending = None        # (mapping, key) that '- x' lines append to
    for raw in text.splitlines():
        line = raw.rstrip()
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        indent = len(line) - len(line.lstrip())
        item = line.strip()
        if item.startswith("- ") or item == "-":
            if pending is None:
                fail("splits.yaml: a list item outside a key")
            mapping, key = pending
            if not isinstance(mapping[key], list):
                mapping[key] = []
            mapping[key].append(scalar(item[1:]))
            continue
        while stack[-1][0] >= indent:
            stack.pop()
        key, _, value = item.partition(":")
        key, value, mapping = scalar(key), value.strip(), stack[-1][1]
        if value.startswith("["):
            mapping[key] = [scalar(v) for v in value.strip("[]").split(",") if v.strip()]
            pending = None
        elif value:
            mapping[key] = scalar(value)
            pending = None
        else:
            mapping[key] = {}
            stack.append((indent, mapping[key]))
            pending = (mapping, key)
    return root


def main(argv):
    if len(argv) != 3:
        fail("usage: housekeep-orm-votes.py AMT_DATA_DIR OUT.json")
    amt, out = argv[1], argv[2]
    pairs, objects, ranks, annotators = read_annotations(amt)
    splits = read_splits(os.path.join(amt, "splits.yaml"))
    index = {o.replace(" ", "_"): j for j, o in enumerate(objects)}
    doc = {"source": SOURCE, "annotators": int(annotators), "meaning": MEANING,
           "room_receptacles": ["|".join(part.strip().replace(" ", "_") for part in p.split("|")) for p in pairs],
           "splits": {}, "objects": {}}
    for split in SPLITS:
        names = [str(o).replace(" ", "_") for o in (splits.get(split) or []) if str(o) not in DROPPED]
        doc["splits"][split] = names
        for name in names:
            if name not in index:
                fail(f"splits.yaml: object '{name}' of split {split} is not in the annotations")
            if name in doc["objects"]:
                fail(f"splits.yaml: object '{name}' is in two splits")
            j = index[name]
            doc["objects"][name] = {
                "split": split,
                "correct": [sum(1 for r in ranks[i][j] if r > 0) for i in range(len(pairs))],
                "misplaced": [sum(1 for r in ranks[i][j] if r < 0) for i in range(len(pairs))],
            }
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out + ".part", "w", encoding="utf-8") as f:
        f.write(json.dumps(doc))
    os.replace(out + ".part", out)
    print(f"housekeep-orm-votes: {len(doc['objects'])} objects x {len(pairs)} pairs, {annotators} annotators -> {out}",
          file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv)
