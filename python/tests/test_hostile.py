"""Hostile arguments never crash the interpreter: every public function of csg refuses None, the
wrong type, empty values and objects of another scene with csg.Error (a code, the argument named),
never with a segfault, a use-after-free, a bare RuntimeError or a UnicodeDecodeError
(docs/reliability.md, "Python")."""
import os

import pytest

import csg
from conftest import APARTMENT, ROOT

SMALL = ROOT / "tests/data/bad/localize/unknown-target.json"  # a good three-object kitchen


@pytest.fixture(scope="module")
def scenes():
    return csg.load_scene(APARTMENT), csg.load_scene(SMALL)


def refused(code, fn, *args, **kwargs):
    with pytest.raises(csg.Error) as e:
        fn(*args, **kwargs)
    assert e.value.code == code, (e.value.code, str(e.value))
    assert str(e.value)
    return e.value


# --- the cases of issue 25 ---------------------------------------------------------------------

def test_localize_none_scene_is_an_error_not_a_segfault(localizer):
    e = refused(2, localizer.localize, None, "mug")
    assert e.field == "scene"


def test_evaluate_links_with_a_none_scene_is_an_error(localizer):
    e = refused(2, csg.evaluate_links, {"a": [None]}, [localizer.scorer])
    assert "datasets['a'][0]" in e.field
    refused(2, csg.evaluate_links, {"a": []}, [None])


def test_a_graph_is_used_only_with_its_own_scene(scenes, localizer):
    a, b = scenes
    g = csg.build_graph(b)
    e = refused(2, csg.graph_json, a, g)
    assert "'unknown-target'" in e.problem and "'apartment'" in e.problem
    q = localizer.resolve("mug")
    refused(2, localizer.scorer.score, a, g, q)
    # With its own scene it works, and the graph keeps that scene alive.
    assert csg.graph_json(b, g)["nodes"]
    g2 = csg.build_graph(csg.load_scene(SMALL))  # the scene object is gone from Python
    assert g2.scene_id == "unknown-target" and g2.num_nodes == 2
    assert len(localizer.scorer.score(a, csg.build_graph(a), q)) == csg.build_graph(a).num_nodes


def test_non_utf8_text_and_names_raise_csg_error_with_the_code(tmp_path, scenes, localizer):
    a, _ = scenes
    e = refused(4, localizer.localize, a, b"mu\xffg")  # as csg-localize: 4, parse
    assert "UTF-8" in e.problem
    refused(4, localizer.resolve, b"\xfe")
    refused(4, csg.scene_from_json, b'{"header": {"format": "csg-scene", "version": 1}, "objects": ["\xff"]}')
    # A file name that is no UTF-8: the message arrives, escaped, with its code.
    e = refused(3, csg.load_scene, os.fsdecode(b"/nonexistent/\xff.json"))
    assert "\\xff" in str(e)
    bad = tmp_path / os.fsdecode(b"caf\xe9.jsonl")
    bad.write_text(APARTMENT.read_text().replace("\n", " ") + "\n")
    s = csg.load_scenes(bad)
    assert len(s) == 1 and s[0].id == "apartment"  # its own id: the file name is not needed
    bad.write_text('{"rooms": [], "objects": [{"id": 5}]}\n')
    seen = []
    assert csg.load_scenes(bad, on_line_error=seen.append, asset_db=ROOT / "tests/data/jsonl/asset-database.json") == []
    assert len(seen) == 1 and seen[0].code == 4 and "\\xe9" in seen[0].file


def test_on_line_error_gets_every_bad_line_and_reading_goes_on():
    seen = []
    scenes = csg.load_scenes(ROOT / "tests/data/bad/jsonl/bad-line.jsonl", on_line_error=seen.append)
    assert len(scenes) == 1 and len(seen) == 1
    assert seen[0].code == 4 and seen[0].file.endswith("bad-line.jsonl:2") and seen[0].kind == "parse"


def test_for_each_scene_without_a_callback_is_an_error():
    e = refused(2, csg.for_each_scene, APARTMENT, None)
    assert e.field == "callback"
    refused(2, csg.for_each_scene, APARTMENT, print, on_line_error=3)
    refused(2, csg.load_scenes, APARTMENT, on_line_error="print")


def test_localizer_takes_one_knowledge_file_as_one_file(tmp_path):
    kb = ROOT / "data/knowledge/categories.json"
    for one in (str(kb), kb):
        loc = csg.Localizer(knowledge=one)
        assert loc.knowledge_paths == [str(kb)]
    e = refused(2, csg.Localizer, knowledge=[kb, 3])
    assert e.field == "knowledge[1]"


# --- None, wrong types and empty values for every public function ------------------------------

def test_every_function_refuses_none_and_wrong_types(scenes, localizer, tmp_path):
    a, b = scenes
    g = csg.build_graph(a)
    calls = [
        (csg.load_scenes, (None,), {}), (csg.load_scenes, (3,), {}), (csg.load_scenes, (APARTMENT,), {"format": None}),
        (csg.load_scene, (None,), {}), (csg.load_scene, ([APARTMENT],), {}),
        (csg.for_each_scene, (None, print), {}), (csg.for_each_scene, (APARTMENT, 7), {}),
        (csg.scene_from_json, (None,), {}), (csg.scene_from_json, (3,), {}),
        (csg.save_scene, (None, tmp_path / "x.json"), {}), (csg.save_scene, (a, None), {}),
        (csg.save_spark_dsg, ("scene", tmp_path / "x.json"), {}), (csg.save_spark_dsg, (a, 5), {}),
        (csg.build_graph, (None,), {}), (csg.build_graph, (a,), {"d_thre": "1"}), (csg.build_graph, (a,), {"nearest": 1}),
        (csg.build_graph, (a,), {"d_thre": float("nan")}),
        (csg.graph_json, (None,), {}), (csg.graph_json, (a, "graph"), {}), (csg.graph_json, (a, g), {"metric": None}),
        (csg.cooccurrence_scorer, (None,), {}), (csg.cooccurrence_scorer, (APARTMENT,), {"unseen": 3}),
        (csg.receptacle_scorer, (None,), {}),
        (csg.shipped, (None,), {}),
        (csg.Localizer, (), {"model": 3}), (csg.Localizer, (), {"vectors": ["a"]}), (csg.Localizer, (), {"wordnet": 1}),
        (localizer.resolve, (None,), {}), (localizer.resolve, (["mug"],), {}),
        (localizer.localize, ("scene", "mug"), {}), (localizer.localize, (a, None), {}), (localizer.localize, (a, 3), {}),
        (localizer.localize, (a, "mug"), {"robot": "1,2"}), (localizer.localize, (a, "mug"), {"robot": (1, None)}),
        (localizer.localize, (a, "mug"), {"robot": (float("inf"), 0)}), (localizer.localize, (a, "mug"), {"top": None}),
        (localizer.localize, (a, "mug"), {"top": -1}), (localizer.localize, (a, "mug"), {"radius": None}),
        (localizer.localize, (a, "mug"), {"preset": None}), (localizer.localize, (a, "mug"), {"preset": "moon"}),
        (localizer.scorer.score, (None, g, localizer.resolve("mug")), {}),
        (localizer.scorer.score, (a, None, localizer.resolve("mug")), {}),
        (localizer.scorer.score, (a, a, localizer.resolve("mug")), {}),
        (csg.evaluate_links, (None, []), {}), (csg.evaluate_links, ({"a": a}, []), {}),
        (csg.evaluate_links, ({"a": [a]}, None), {}), (csg.evaluate_links, ({"a": [a]}, [localizer]), {}),
        (csg.evaluate_links, ({"a": [a]}, []), {"localizer": "loc"}), (csg.evaluate_links, ({3: [a]}, []), {}),
        (csg.evaluate_links, ({"a": [a]}, []), {"threads": -1}), (csg.evaluate_links, ({"a": [a]}, []), {"threshold": 2}),
        (csg.search_scene, (None, ["frontier"]), {}), (csg.search_scene, (a, None), {}), (csg.search_scene, (a, "frontier"), {}),
        (csg.search_scene, (a, [None]), {}), (csg.search_scene, (a, {"csg-os": "scorer"}), {}),
        (csg.search_scene, (a, ["frontier"]), {"seed": -1}), (csg.search_scene, (a, ["frontier"]), {"seed": 2**64}),
        (csg.search_scene, (a, ["frontier"]), {"seed": 1.5}), (csg.search_scene, (a, ["frontier"]), {"localizer": 1}),
        (csg.search_scene, (a, ["frontier"]), {"episodes_per_scene": 0}), (csg.search_scene, (a, []), {}),
        (csg.search_scene, (a, ["csg-os"]), {}), (csg.search_scene, (a, {"csg-os": None}), {"episodes_per_scene": 1}),
        (csg.search_scene, (a, ["frontier", "moonwalk"]), {}),
    ]
    for fn, args, kwargs in calls:
        with pytest.raises(csg.Error) as e:
            fn(*args, **kwargs)
        assert e.value.code in (2, 3, 4, 5, 6, 7, 10), (fn, args, kwargs, e.value.code, str(e.value))


def test_empty_values_are_refused_by_name(scenes, localizer):
    a, _ = scenes
    refused(3, csg.load_scenes, "")
    refused(4, csg.scene_from_json, "")
    refused(5, localizer.localize, a, "")
    empty = csg.scene_from_json('{"header": {"format": "csg-scene", "version": 1}, "objects": []}')
    assert empty.objects == [] and csg.build_graph(empty).num_nodes == 0
    e = refused(5, localizer.localize, empty, "mug")
    assert e.field in ("objects", "rooms")
    refused(2, csg.search_scene, a, {})
    refused(2, csg.evaluate_links, {}, [])
    assert csg.evaluate_links({"a": []}, [localizer.scorer]).doc  # nothing to count is not an error


def test_a_folder_given_as_a_file_is_an_io_error(tmp_path):
    e = refused(3, csg.load_scene, tmp_path)
    assert e.code == 3
    refused(3, csg.cooccurrence_scorer, tmp_path)
    refused(3, csg.load_scene, ROOT / "tests/data/spark_dsg/office_dsg.json", labels=tmp_path)
    refused(3, csg.Localizer, model=tmp_path)


def test_a_corrupt_gzip_member_after_some_houses_goes_to_on_line_error(tmp_path):
    import gzip
    line = APARTMENT.read_text().replace("\n", " ")
    good = gzip.compress((line + "\n").encode())
    bad = bytearray(gzip.compress((line.replace("apartment", "second") + "\n").encode()))
    bad[len(bad) // 2] ^= 0x55
    p = tmp_path / "houses.jsonl.gz"
    p.write_bytes(good + bytes(bad))
    seen = []
    scenes = csg.load_scenes(p, on_line_error=seen.append)
    assert [s.id for s in scenes] == ["apartment"]
    # The damaged member's bytes before its check fails may come as a bad line first.
    assert seen and seen[-1].code == 4 and "member 2" in seen[-1].problem
    with pytest.raises(csg.Error) as e:  # without on_line_error the whole file raises
        csg.load_scenes(p)
    assert e.value.code == 4
