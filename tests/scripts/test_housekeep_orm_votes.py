#!/usr/bin/env python3
"""scripts/housekeep-orm-votes.py on a small synthetic amt_data folder written here (a plain int8
.npy in C and in Fortran order, objects.txt, room_recep.txt with spaces, splits.yaml in both list
styles): the votes JSON must hold the counts worked out below, drop "guitar", and read back through
`csg-eval orr`. Run by ctest (script_housekeep_orm_votes):

    test_housekeep_orm_votes.py SCRIPT [CSG_EVAL]
"""
import ast
import json
import os
import struct
import subprocess
import sys
import tempfile

PAIRS = ["kitchen|counter", "kitchen|fridge", "childs room|bottom cabinet"]
OBJECTS = ["guitar", "milk", "teddy_bear", "towel"]
ANNOTATORS = 10


def rank(pair, obj, a):
    """A deterministic rank of annotator a: > 0 correct, < 0 misplaced, 0 implausible."""
    v = (3 * pair + 5 * obj + 7 * a) % 5
    return {0: 0, 1: 1, 2: -2, 3: 3, 4: -1}[v]


def write_npy(path, fortran):
    shape = (len(PAIRS), len(OBJECTS), ANNOTATORS)
    header = repr({"descr": "|i1", "fortran_order": fortran, "shape": shape}).encode("latin1")
    header += b" " * ((64 - (10 + len(header) + 1) % 64) % 64) + b"\n"
    cells = [(i, j, a) for i in range(shape[0]) for j in range(shape[1]) for a in range(shape[2])]
    if fortran:
        cells = [(i, j, a) for a in range(shape[2]) for j in range(shape[1]) for i in range(shape[0])]
    body = struct.pack(f"{len(cells)}b", *[rank(*c) for c in cells])
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header + body)
    assert ast.literal_eval(header.decode("latin1").strip())["shape"] == shape


def make_amt(folder, fortran, flow):
    os.makedirs(folder)
    write_npy(os.path.join(folder, "data.npy"), fortran)
    with open(os.path.join(folder, "objects.txt"), "w") as f:
        f.write("\n".join(OBJECTS) + "\n")
    with open(os.path.join(folder, "room_recep.txt"), "w") as f:
        f.write("\n".join(PAIRS))  # no final newline, as in Housekeep's file
    with open(os.path.join(folder, "splits.yaml"), "w") as f:
        if flow:
            f.write("objects:\n  train: [guitar, milk, teddy_bear]\n  val: ['towel']\n  test: []\n")
        else:
            f.write("# splits\nobjects:\n  train:\n  - guitar\n  - milk\n  - teddy_bear\n  val:\n    - towel\n"
                    "  test:\n  - lamp\n")


def main():
    script = sys.argv[1]
    csg_eval = sys.argv[2] if len(sys.argv) > 2 else ""
    outputs = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (fortran, flow, no_site) in enumerate([(False, False, False), (True, True, False), (False, False, True)]):
            amt = os.path.join(tmp, f"amt{k}")
            make_amt(amt, fortran, flow)
            out = os.path.join(tmp, f"votes{k}.json")
            # -S: no site-packages, so the script's own YAML reader (and .npy reader) do the work.
            cmd = [sys.executable] + (["-S"] if no_site else []) + [script, amt, out]
            subprocess.run(cmd, check=True)
            with open(out, encoding="utf-8") as f:
                text = f.read()
            outputs.append(text)
            assert not text.endswith("\n")
            doc = json.loads(text)
            assert list(doc) == ["source", "annotators", "meaning", "room_receptacles", "splits", "objects"], list(doc)
            assert doc["annotators"] == ANNOTATORS
            assert doc["room_receptacles"] == ["kitchen|counter", "kitchen|fridge", "childs_room|bottom_cabinet"]
            assert doc["splits"] == {"train": ["milk", "teddy_bear"], "val": ["towel"]}, doc["splits"]
            assert list(doc["objects"]) == ["milk", "teddy_bear", "towel"]  # guitar dropped
            for name, o in doc["objects"].items():
                j = OBJECTS.index(name)
                assert list(o) == ["split", "correct", "misplaced"]
                for i in range(len(PAIRS)):
                    ranks = [rank(i, j, a) for a in range(ANNOTATORS)]
                    assert o["correct"][i] == sum(r > 0 for r in ranks), (name, i)
                    assert o["misplaced"][i] == sum(r < 0 for r in ranks), (name, i)
            assert doc["objects"]["towel"]["split"] == "val"
        assert outputs[0] == outputs[1] == outputs[2]
        # The hand-worked case: milk (object 1) at kitchen|counter (pair 0): ranks (5 + 7a) % 5 over
        # a = 0..9 -> 0, 2, 4, 1, 3, ... -> 0, -2, -1, 1, 3 twice: 4 correct, 4 misplaced.
        milk = json.loads(outputs[0])["objects"]["milk"]
        assert (milk["correct"][0], milk["misplaced"][0]) == (4, 4), milk
        if csg_eval:
            votes = os.path.join(tmp, "votes0.json")
            r = subprocess.run([csg_eval, "orr", "--votes", votes, "--split", "train", "--votes-threshold", "4",
                                "--methods", "statistical"], capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
            assert "| train | random | 2 |" in r.stdout, r.stdout
        # A shape that does not match the text files is refused with a message.
        amt = os.path.join(tmp, "amt0")
        with open(os.path.join(amt, "objects.txt"), "a") as f:
            f.write("lamp\n")
        r = subprocess.run([sys.executable, script, amt, os.path.join(tmp, "bad.json")], capture_output=True, text=True)
        assert r.returncode != 0 and "does not match" in r.stderr, r.stderr
    print("housekeep-orm-votes: ok")


if __name__ == "__main__":
    main()
