"""A round of link evaluation from Python equals csg-eval's JSON, and its top-1 a brute-force count."""
import json

import numpy as np
import pytest

import csg
from conftest import APARTMENT, ROOT, tool

COOC = ROOT / "data/models/cooccurrence.json"
MODEL = ROOT / "data/models/csg-tl.csgm"


def test_same_json_as_csg_eval(tmp_path, localizer):
    out = tmp_path / "links.json"
    tool("csg-eval", "links", "--test", f"apartment={APARTMENT}", "--test-rooms", "all", "--cooccurrence", COOC,
         "--model", MODEL, "--json", out)
    scene = csg.load_scene(APARTMENT)
    ev = csg.evaluate_links({"apartment": [scene]}, [csg.cooccurrence_scorer(str(COOC)), localizer.scorer],
                            localizer=localizer)
    assert ev.to_json() + "\n" == out.read_text()
    assert "csg-tl" in ev.markdown


def test_top1_by_brute_force(localizer):
    # top-1 = the chance that the best-scored item is linked (ties broken uniformly), averaged over
    # the targets with at least one linked item, recomputed here from the Eq. 1 ground truth.
    scene = csg.load_scene(APARTMENT)
    g = csg.build_graph(scene)
    truth = csg.graph_json(scene, g)
    hits, graphs = [], 0
    for t in truth["targets"]:
        graphs += 1
        linked = {link["node"] for link in t["links"]}
        if not linked:
            continue
        obj = next(o for o in scene.objects if o.id == t["id"])
        p = localizer.scorer.score(scene, g, localizer._impl.category_target(obj.category))
        best = np.flatnonzero(p == p.max())
        hits.append(sum(int(i) in linked for i in best) / len(best))
    ev = csg.evaluate_links({"apartment": [scene]}, [localizer.scorer], localizer=localizer)
    rows = [r for r in ev.doc["results"] if r["method"] == "csg-tl"]
    row = next((r for r in rows if r["group"] == "all"), rows[0])
    assert row["graphs"] == graphs > 0
    assert row["top1"] == pytest.approx(sum(hits) / len(hits), rel=1e-12)
