"""A fuzz loop over the public entry points of the csg module: every call gets arguments drawn at
random from pools of hostile values — None, wrong types, empty and huge values, NaN, bytes that
are no UTF-8, files of random or damaged content (truncated, bit-flipped, gzip members cut or
padded with garbage), folders, and objects of another scene. A call may succeed or raise
csg.Error with a documented code (2-10); any other exception fails the test, and a crash kills
it (docs/reliability.md, "Python").

Seeded and repeatable: CSG_PY_FUZZ_SEED (default 25) and CSG_PY_FUZZ_ITERATIONS (default 3000, about 2 s).
"""
import gzip
import math
import os
import random
import traceback

import pytest

import csg
from conftest import APARTMENT, ROOT

SEED = int(os.environ.get("CSG_PY_FUZZ_SEED", "25"))
ITERATIONS = int(os.environ.get("CSG_PY_FUZZ_ITERATIONS", "3000"))
CODES = {2, 3, 4, 5, 6, 7, 8, 9, 10}


class Pools:
    """The values arguments are drawn from; files are written under `tmp`."""

    def __init__(self, rnd, tmp, localizer):
        self.rnd, self.tmp, self.loc = rnd, tmp, localizer
        self.apartment_text = APARTMENT.read_text()
        self.scenes = [csg.load_scene(APARTMENT), csg.load_scene(ROOT / "tests/data/bad/localize/unknown-target.json"),
                       csg.load_scene(ROOT / "tests/data/spark_dsg/office_dsg.json")]
        self.graphs = [csg.build_graph(s) for s in self.scenes]
        self.queries = [localizer.resolve(t) for t in ("mug", "the remote in the living room", "zorblax")]
        self.scorers = [localizer.scorer, csg.cooccurrence_scorer(ROOT / "data/models/cooccurrence.json")]
        self.files = 0

    def pick(self, seq):
        return seq[self.rnd.randrange(len(seq))]

    def junk(self):
        r = self.rnd
        return self.pick([None, 0, -1, 1.5, math.nan, math.inf, 2**64, True, "", b"", [], {}, (), object(), print,
                          "x" * r.randrange(1, 200), b"\xff\xfe", [None], {"a": None}, self.scenes[0].objects[0]])

    def text(self):
        r = self.rnd
        return self.pick(["", "mug", "  ", "the mug I left in the kitchen", "a" * 70000, "\x1b[31mred\n", "mu\x00g",
                          "\u00e9\u4e2d\U0001f600", b"mu\xffg", b"mug", "".join(chr(r.randrange(1, 0x2FFF))
                                                                             for _ in range(r.randrange(0, 30)))])

    def number(self):
        return self.pick([0, 1, -1, 0.5, 1e-9, 1e300, -1e300, math.nan, math.inf, -0.0, 100, 2**31, 2**63, "1", None])

    def content(self):
        """Bytes of a damaged scene file."""
        r = self.rnd
        base = bytearray(self.apartment_text.encode())
        kind = r.randrange(8)
        if kind == 0:
            return bytes(base[: r.randrange(len(base))])
        if kind == 1:
            for _ in range(r.randrange(1, 20)):
                base[r.randrange(len(base))] = r.randrange(256)
            return bytes(base)
        if kind == 2:
            return bytes(r.randrange(256) for _ in range(r.randrange(0, 2000)))
        if kind == 3:
            return b""
        if kind == 4:
            return ("[" * r.randrange(1, 3000)).encode()
        if kind == 5:
            at = r.randrange(len(base))
            return bytes(base[:at]) + self.pick([b"1e400", b"\xff", b"{}", b'"', b"\n"]) + bytes(base[at:])
        if kind == 6:
            return self.apartment_text.replace('"id": "', '"id": "\\u001b', r.randrange(1, 5)).encode()
        return self.apartment_text.replace("\n", " ").encode() + b"\n{}\n" + bytes(base[:100]) + b"\n"

    def path(self):
        r = self.rnd
        self.files += 1
        kind = r.randrange(9)
        name = self.pick(["s.json", "s.jsonl", "s.json.gz", "s.jsonl.gz", "labels.csv", "labels.yaml", "s.JSON",
                          os.fsdecode(b"caf\xe9.json"), "x.tsv"])
        p = self.tmp / f"{self.files}-{name}"
        if kind == 0:
            return self.pick([APARTMENT, ROOT / "tests/data/jsonl/houses.jsonl", ROOT / "tests/data/scannet/scene0999_00",
                              ROOT / "tests/data/spark_dsg/office_dsg.json", ROOT / "data/knowledge/categories.json"])
        if kind == 1:
            return self.pick([self.tmp, "/dev/zero", "/nonexistent/x.json", "", "/", str(p) + "/child.json"])
        data = self.content()
        if name.endswith(".gz"):
            members = gzip.compress(data) + self.pick([b"", gzip.compress(data), b"garbage", b"\0" * 8])
            data = members[: r.randrange(1, len(members) + 1)] if r.random() < 0.3 else members
        p.write_bytes(data)
        return self.pick([p, str(p), os.fsencode(p)])

    def out_path(self):
        return self.pick([self.tmp / f"out{self.rnd.randrange(5)}.json", self.tmp, "/dev/null", "", None,
                          APARTMENT.with_name("never-written.json") if False else self.tmp / "o" / "x.json"])

    def scene(self):
        return self.pick(self.scenes + [None, "scene", self.graphs[0], self.scenes[0].objects[0]])

    def graph(self):
        return self.pick(self.graphs + [None, self.scenes[0], []])

    def target(self):
        return self.pick(self.queries + [self.text(), None, 3])

    def scorer(self):
        return self.pick([self.loc.scorer, None, "csg-tl", self.loc])


def calls(p: Pools):
    """(name, callable) pairs, each drawing its own arguments."""
    loc, r = p.loc, p.rnd
    kw = lambda **k: {n: v for n, v in k.items() if r.random() < 0.5}  # noqa: E731
    return [
        ("load_scenes", lambda: csg.load_scenes(p.path(), **kw(format=p.pick(["auto", "csg-scene", "x", None]),
                                                               labels=p.path(), knowledge=p.pick([None, [], p.path()]),
                                                               unknown_assets=p.pick(["import", "skip", "", 3]),
                                                               on_line_error=p.pick([None, lambda e: None, 5])))),
        ("load_scene", lambda: csg.load_scene(p.path())),
        ("for_each_scene", lambda: csg.for_each_scene(p.path(), p.pick([lambda s, n: None, None, 1]),
                                                      on_line_error=p.pick([None, lambda e: None, "x"]))),
        ("scene_from_json", lambda: csg.scene_from_json(p.pick([p.content(), p.content().decode("latin-1"), p.junk()]),
                                                        p.pick(["<s>", None, b"\xff"]))),
        ("save_scene", lambda: csg.save_scene(p.scene(), p.out_path())),
        ("save_spark_dsg", lambda: csg.save_spark_dsg(p.scene(), p.out_path())),
        ("build_graph", lambda: csg.build_graph(p.scene(), **kw(d_thre=p.number(), metric=p.text(),
                                                                 nearest=p.pick([True, False, None, 1])))),
        ("graph_json", lambda: csg.graph_json(p.scene(), p.graph(), **kw(d_thre=p.number()))),
        ("cooccurrence_scorer", lambda: csg.cooccurrence_scorer(p.path(), p.pick(["marginal", "zero", "x", None]))),
        ("receptacle_scorer", lambda: csg.receptacle_scorer(p.path())),
        ("shipped", lambda: csg.shipped(p.pick(["models/csg-tl.csgm", "nope", None, "", "../../etc/passwd", 3]))),
        ("resolve", lambda: loc.resolve(p.target())),
        ("localize", lambda: loc.localize(p.scene(), p.target(), **kw(
            robot=p.pick([None, (1, 1), (p.number(), p.number()), "1,2", [1], (1, 2, 3)]),
            preset=p.pick(["auto", "ai2thor", "moon", None]), radius=p.number(), room_hint_factor=p.number(),
            top=p.pick([0, 5, -1, 2**70, None, 1.5])))),
        ("score", lambda: p.pick(p.scorers).score(p.pick([p.scene(), p.scenes[0]]), p.graph(), p.target())),
        ("evaluate_links", lambda: csg.evaluate_links(
            p.pick([{"a": [p.scene()]}, {"a": p.scenes[:2]}, {}, None, {"b": "scenes"}, [p.scenes[0]]]),
            p.pick([[p.scorer()], [], None, p.scorer()]),
            **kw(localizer=p.pick([None, loc, "loc"]), threshold=p.number(), threads=p.pick([1, 2, 0, -1, 2000])))),
        ("search_scene", lambda: csg.search_scene(
            p.scene(), p.pick([["frontier"], ["random", "frontier"], {"csg-os": p.scorer()}, [], ["csg-os"], "frontier",
                               None, ["x"]]),
            **kw(localizer=p.pick([None, loc, 1]), episodes_per_scene=p.pick([1, 2, 0, -1, None, 10**6]),
                 seed=p.pick([0, 1, -1, 2**64, 2**64 - 1, 1.5]), max_steps=p.pick([1, 20, 0, -5, None]),
                 radius=p.number(), miss_prob=p.number(), visibility=p.number(),
                 cell_size=p.pick([0.05, 0.1, 0, math.nan, 1])))),
    ]


def test_public_entry_points_survive_random_hostile_arguments(tmp_path, localizer):
    rnd = random.Random(SEED)
    pools = Pools(rnd, tmp_path, localizer)
    table = calls(pools)
    outcomes = {}
    for i in range(ITERATIONS):
        name, call = table[rnd.randrange(len(table))]
        try:
            call()
            outcomes[name, "ok"] = outcomes.get((name, "ok"), 0) + 1
        except csg.Error as e:
            assert isinstance(e.code, int) and e.code in CODES, (i, name, e.code, str(e))
            assert str(e), (i, name)
            outcomes[name, e.code] = outcomes.get((name, e.code), 0) + 1
        except Exception:  # noqa: BLE001 - what the loop is looking for
            pytest.fail(f"iteration {i}, {name}: not a csg.Error\n{traceback.format_exc()}")
    # Every entry point was reached, and both outcomes occurred somewhere.
    assert {n for n, _ in outcomes} == {n for n, _ in table}
    assert any(o == "ok" for _, o in outcomes) and any(o != "ok" for _, o in outcomes)
    print(f"{ITERATIONS} calls, seed {SEED}:", dict(sorted((f"{n}:{o}", c) for (n, o), c in outcomes.items())))
