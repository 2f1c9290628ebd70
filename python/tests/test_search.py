"""The Python search simulator writes the episode lines csg-search writes."""
import json

import pytest

import csg
from conftest import APARTMENT, ROOT, jsonl, tool

POLICIES = ["csg-os", "frontier", "random"]


def test_same_episodes_as_csg_search(tmp_path, localizer):
    out = tmp_path / "episodes.jsonl"
    tool("csg-search", APARTMENT, "--policies", ",".join(POLICIES), "--model", ROOT / "data/models/csg-tl.csgm",
         "--episodes-per-scene", 3, "--seed", 7, "--out", out, "--quiet")
    expected = out.read_text().splitlines()
    scene = csg.load_scene(APARTMENT)
    lines = csg.search_scene(scene, POLICIES, localizer=localizer, episodes_per_scene=3, seed=7, as_json=True)
    assert lines == expected
    assert len(lines) == 3 * len(POLICIES)
    # Episodes come in order, each run by every policy from the same start.
    docs = [json.loads(s) for s in lines]
    assert [d["policy"] for d in docs] == POLICIES * 3


def test_policy_mapping_and_errors(localizer):
    scene = csg.load_scene(APARTMENT)
    a = csg.search_scene(scene, {"statistical": localizer.scorer, "frontier": None}, episodes_per_scene=1, as_json=True)
    assert [json.loads(s)["policy"] for s in a] == ["statistical", "frontier"]
    with pytest.raises(csg.Error) as e:
        csg.search_scene(scene, {"mine": localizer.scorer})
    assert e.value.code == 2 and e.value.field == "policies"
    with pytest.raises(csg.Error) as e:
        csg.search_scene(scene, ["statistical"])
    assert e.value.code == 2 and e.value.field == "policies"
    with pytest.raises(csg.Error) as e:
        csg.search_scene(scene, ["frontier"], episodes_per_scene=0)
    assert e.value.code == 2
