"""Every scene format through the Python loader gives what csg-build writes for the same input."""
import json

import numpy as np
import pytest

import csg
from conftest import APARTMENT, ROOT, need_data, tool


def csg_build_scenes(tmp_path, path, *args):
    """The csg-scene documents csg-build writes for `path`, by scene id (a bad line of a JSON Lines
    input fails only that house: exit 1)."""
    out = tmp_path / "out"
    p = tool("csg-build", path, "-o", out, "--summary", "none", *args, check=False)
    assert p.returncode in (0, 1), p.stderr
    return {d["scene"]["id"]: d for d in (json.loads(f.read_text()) for f in sorted(out.glob("*.json")))}


CASES = [
    ("csg-scene", lambda: APARTMENT, {}, []),
    ("procthor-jsonl", lambda: ROOT / "tests/data/jsonl/houses.jsonl",
     {"asset_db": str(ROOT / "tests/data/jsonl/asset-database.json")},
     ["--asset-db", ROOT / "tests/data/jsonl/asset-database.json"]),
    ("scannet", lambda: ROOT / "tests/data/scannet/scene0999_00",
     {"scannet_labels": str(ROOT / "tests/data/scannet/scannetv2-labels.fixture.tsv")},
     ["--scannet-labels", ROOT / "tests/data/scannet/scannetv2-labels.fixture.tsv"]),
    ("spark-dsg", lambda: ROOT / "tests/data/spark_dsg/office_dsg.json", {}, []),
    ("housekeep", lambda: ROOT / "tests/data/housekeep/val_Tiny_0_int.json", {}, []),
    ("ithor", lambda: need_data("ithor", "rooms", "FloorPlan1_physics.json"), {}, []),
    ("procthor-10k", lambda: need_data("procthor_more", "roseh-ai2-tiny", "tiny-train.jsonl.gz"), {}, []),
]


@pytest.mark.parametrize("name,path,options,args", CASES, ids=[c[0] for c in CASES])
def test_load_matches_csg_build(tmp_path, name, path, options, args):
    p = path()
    expected = csg_build_scenes(tmp_path, p, *args)
    bad = []
    scenes = csg.load_scenes(p, on_line_error=bad.append, **options)
    assert len(scenes) == len(expected) > 0
    if name == "procthor-jsonl":  # the fixture's third line is bad on purpose
        assert [(e.code, e.file, e.field) for e in bad] == [(4, f"{p}:3", "objects[0].position.x")]
        with pytest.raises(csg.Error):
            csg.load_scenes(p, **options)  # strict by default
    else:
        assert bad == []
    for s in scenes:
        assert json.loads(s.to_json()) == expected[s.id], s.id


def test_scene_fields_and_graph_match_csg_build(tmp_path):
    s = csg.load_scene(APARTMENT)
    doc = json.loads(APARTMENT.read_text())
    assert [o.id for o in s.objects] == [o["id"] for o in doc["objects"]]
    roles = {o["id"]: o["role"] for o in doc["objects"]}
    assert {o.id: o.role for o in s.objects} == roles
    mug = next(o for o in s.objects if o.id == "mug_1")
    assert (mug.category, mug.role) == ("Mug", "movable")
    g = csg.build_graph(s)
    # Nodes are the stationary items, in scene order.
    assert g.node_ids == [o.id for o in s.objects if o.role == "stationary"]
    tool("csg-build", APARTMENT, "--graph", tmp_path / "g.json", "--summary", "none")
    expected = json.loads((tmp_path / "g.json").read_text())
    assert csg.graph_json(s, g) == expected
    # Both directions of every pair written once in the csg-graph document.
    assert g.num_edges == 2 * len(expected["edges"])
    ei = g.edge_index
    assert ei.shape == (2, g.num_edges)
    pairs = {(int(a), int(b)) for a, b in ei.T}
    assert all((b, a) in pairs for a, b in pairs)
    assert np.all(g.edge_distance >= 0)


def test_stream_and_write_roundtrip(tmp_path):
    seen = []
    errors = []
    csg.for_each_scene(ROOT / "tests/data/jsonl/houses.jsonl", lambda s, line: seen.append((s.id, line)),
                       asset_db=str(ROOT / "tests/data/jsonl/asset-database.json"), on_line_error=errors.append)
    # Line 2 is blank, line 3 bad (reported), line 4 a house: lines keep their numbers.
    assert [line for _, line in seen] == [1, 4] and [e.file.rsplit(":", 1)[1] for e in errors] == ["3"]
    s = csg.load_scene(APARTMENT)
    csg.save_scene(s, str(tmp_path / "a.json"))
    assert csg.load_scene(tmp_path / "a.json").to_json() == s.to_json()
    assert csg.scene_from_json(s.to_json()).to_json() == s.to_json()


def test_errors_name_file_and_field(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "csg-scene", "version": 1, "objects": [')
    with pytest.raises(csg.Error) as e:
        csg.load_scenes(bad)
    assert e.value.code == 4 and e.value.file == str(bad)
    with pytest.raises(csg.Error) as e:
        csg.load_scenes(tmp_path / "missing.json")
    assert e.value.code == 3
    with pytest.raises(csg.Error) as e:
        csg.load_scenes(APARTMENT, unknown_assets="sometimes")
    assert e.value.code == 2 and e.value.field == "unknown_assets"
    with pytest.raises(csg.Error):
        csg.build_graph(csg.load_scene(APARTMENT), metric="manhattan")


def test_input_formats_follow_the_importer_table():
    # The same list as the tools' --format help (both read the library's importer table).
    help_text = tool("csg-build", "--help").stdout
    line = next(ln for ln in help_text.splitlines() if "--format" in ln)
    for name in csg.INPUT_FORMATS:
        assert name in line, (name, line)
    assert csg.INPUT_FORMATS[0] == "auto" and "procthor" in csg.INPUT_FORMATS
    # Every name is accepted (the apartment forced as a csg-scene loads; forced as others it is refused
    # for its content, not for the name); an unknown name is refused by name.
    assert csg.load_scenes(APARTMENT, format="csg-scene")[0].id == csg.load_scene(APARTMENT).id
    for name in csg.INPUT_FORMATS:
        try:
            csg.load_scenes(APARTMENT, format=name)
        except csg.Error as e:
            assert "unknown format" not in str(e), (name, e)
    with pytest.raises(csg.Error, match="unknown format 'pins'"):
        csg.load_scenes(APARTMENT, format="pins")
