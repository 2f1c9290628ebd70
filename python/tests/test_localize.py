"""The Python localizer gives the numbers csg-localize prints for the same scene and target."""
import json

import numpy as np
import pytest

import csg
from conftest import APARTMENT, tool

REQUESTS = [
    ("mug", []),
    ("the remote I left in the living room", []),
    ("towel", ["--robot", "1.0,1.5", "--top", "0"]),
    ("mug", ["--preset", "real_world", "--radius", "0.5", "--room-hint-factor", "1"]),
]


def python_options(args):
    opts = {}
    it = iter(args)
    for a in it:
        v = next(it)
        if a == "--robot":
            opts["robot"] = tuple(float(x) for x in v.split(","))
        elif a == "--top":
            opts["top"] = int(v)
        elif a == "--preset":
            opts["preset"] = v
        elif a == "--radius":
            opts["radius"] = float(v)
        elif a == "--room-hint-factor":
            opts["room_hint_factor"] = float(v)
    return opts


@pytest.mark.parametrize("target,args", REQUESTS)
def test_same_document_as_csg_localize(localizer, target, args):
    p = tool("csg-localize", APARTMENT, "-t", target, "-q", *args)
    expected = json.loads(p.stdout)
    scene = csg.load_scene(APARTMENT)
    r = localizer.localize(scene, target, **python_options(args))
    # The same text (csg-localize prints one document with indent 2) and so the same numbers.
    assert r.to_json(2) + "\n" == p.stdout
    assert r.as_dict() == expected
    assert r.goal == expected["goal"]
    assert [i["id"] for i in r.items] == [i["id"] for i in expected["items"]]


def test_numpy_views_agree_with_the_document(localizer):
    scene = csg.load_scene(APARTMENT)
    r = localizer.localize(scene, "mug", top=0)
    lk = r.likelihoods
    assert isinstance(lk, np.ndarray) and lk.shape == (len(r.node_ids),)
    assert r.node_ids == csg.build_graph(scene).node_ids
    for item in r.items:  # every item, top=0
        assert lk[r.node_ids.index(item["id"])] == pytest.approx(item["likelihood"], rel=0, abs=0)
    # Items are sorted by likelihood; the array is in node order.
    assert [i["likelihood"] for i in r.items] == sorted(lk.tolist(), reverse=True)
    m = r.likelihood_map
    assert m.ndim == 2 and m.min() >= 0.0 and m.max() > 0.0
    # The goal's square carries likelihood: its weight W is the map summed over the square (Eq. 6).
    g = r.regions[0]
    assert g["weight"] > 0.0


def test_scorer_scores_match_the_localization(localizer):
    scene = csg.load_scene(APARTMENT)
    g = csg.build_graph(scene)
    raw = localizer.scorer.score(scene, g, localizer.resolve("mug"))
    r = localizer.localize(scene, "mug", room_hint_factor=1.0)  # no hint: likelihood = Eq. 2 score
    assert np.array_equal(raw, r.likelihoods)
    assert localizer.resolve("the remote I left in the living room").room_hints == ["living_room"]


def test_unknown_target_is_an_error(localizer):
    with pytest.raises(csg.Error) as e:
        localizer.localize(csg.load_scene(APARTMENT), "xqzzyv")
    # The code csg-localize exits with for the same request.
    assert e.value.code == tool("csg-localize", APARTMENT, "-t", "xqzzyv", "-q", check=False).returncode == 5
    assert e.value.field == "target"
    with pytest.raises(csg.Error) as e:
        localizer.localize(csg.load_scene(APARTMENT), "mug", preset="mars")
    assert e.value.code == 2


def test_known_objects_as_csg_localize_known(localizer):
    """known= is csg-localize --known: the same document, known objects never among the items."""
    scene = csg.load_scene(APARTMENT)
    movable = [o.id for o in scene.objects if o.role == "movable"]
    ids = movable[:3]
    p = tool("csg-localize", APARTMENT, "-t", "mug", "-q", "--top", "0", "--known", ",".join(ids))
    r = localizer.localize(scene, "mug", top=0, known=ids)
    assert r.to_json(2) + "\n" == p.stdout
    assert not set(ids) & {i["id"] for i in r.items}
    assert not any(o.known for o in scene.objects)  # the caller's scene is not changed
    with pytest.raises(csg.Error) as e:
        localizer.localize(scene, "mug", known=["no-such-object"])
    assert e.value.field == "known"


def test_evaluate_links_with_known_fractions(localizer):
    scene = csg.load_scene(APARTMENT)
    ev = csg.evaluate_links({"apartment": [scene]}, [localizer.scorer], localizer=localizer,
                            known_fractions=[0, 0.5])
    rows = [r for r in ev.doc["results"] if r["group"] == "house"] or ev.doc["results"]
    assert sorted({r["known"] for r in rows}) == [0, 0.5]
    assert ev.doc["known_fractions"] == [0, 0.5]


def test_shipped_files_are_the_libraries_list(localizer):
    """One list of the shipped files (include/csg/shipped.hpp): the Python defaults are its paths."""
    assert localizer.model_path.endswith(csg.SHIPPED_FILES["model"])
    assert localizer.vectors_path.endswith(csg.SHIPPED_FILES["vectors"])
    assert [p.endswith(csg.SHIPPED_FILES[k]) for p, k in zip(localizer.knowledge_paths, ("categories", "pairs"))] == [
        True, True]
