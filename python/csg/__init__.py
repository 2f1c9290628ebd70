"""libcsg from Python: scenes, commonsense scene graphs (Eq. 1), CSG-TL localization (Eq. 2, 5-7),
link evaluation and the object-search simulator. A thin layer over the C++ library (csg._csg);
see docs/python.md.

    import csg
    scene = csg.load_scene("data/scenes/apartment.json")
    loc = csg.Localizer()                      # the shipped model, knowledge base and vectors
    r = loc.localize(scene, "mug")
    r.goal, r.items[:3], r.likelihoods         # numpy array, one value per graph node
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

from . import _paths
from ._csg import (  # noqa: F401  (re-exported)
    Error,
    Localization as _Localization,
    Object,
    Room,
    Scene,
    SceneGraph,
    Scorer,
    TargetQuery,
    __version__,
    cooccurrence_scorer,
    receptacle_scorer,
    save_scene,
    save_spark_dsg,
    scene_from_json,
)
from . import _csg

__all__ = [
    "Error", "Object", "Room", "Scene", "SceneGraph", "Scorer", "TargetQuery", "Localizer", "Localization",
    "load_scenes", "load_scene", "for_each_scene", "scene_from_json", "save_scene", "save_spark_dsg",
    "build_graph", "graph_json", "evaluate_links", "LinkEvaluation", "search_scene", "cooccurrence_scorer",
    "receptacle_scorer", "share_dirs", "shipped", "__version__",
]


# --- shipped data ---------------------------------------------------------------------------------

def share_dirs() -> list[str]:
    """Folders searched for the shipped data (model, knowledge, vectors), in order, as the tools do:
    $CSG_SHARE_DIR, the source tree's data/ (build tree), share/csg of the install prefix."""
    dirs = []
    if os.environ.get("CSG_SHARE_DIR"):
        dirs.append(os.environ["CSG_SHARE_DIR"])
    if _paths.SOURCE_DATA_DIR:
        dirs.append(_paths.SOURCE_DATA_DIR)
    if _paths.SHARE_RELATIVE:
        dirs.append(str((Path(__file__).resolve().parent / _paths.SHARE_RELATIVE).resolve()))
    return dirs


def shipped(relative: str) -> str:
    """The first existing share_dirs()/relative, e.g. shipped("models/csg-tl.csgm")."""
    for d in share_dirs():
        p = Path(d) / relative
        if p.is_file():
            return str(p)
    problem = f"shipped data file not found in {share_dirs()}; pass its path or set CSG_SHARE_DIR"
    raise _error(f"{relative}: {problem}", 3, relative, "", problem)


def _wordnet_dir(wordnet: str | None) -> str:
    # As the tools' --wordnet: "none" = without WordNet; default $CSG_WORDNET_DIR, else Debian's.
    if wordnet == "none":
        return ""
    if wordnet:
        return wordnet
    for d in (os.environ.get("CSG_WORDNET_DIR"), "/usr/share/wordnet", "/usr/local/share/wordnet"):
        if d and (Path(d) / "index.noun").is_file():
            return d
    return ""


def _default_knowledge(knowledge: Sequence[str] | None) -> list[str]:
    if knowledge:
        return list(knowledge)
    return [shipped("knowledge/categories.json"), shipped("knowledge/pairs.json")]


# --- scenes ---------------------------------------------------------------------------------------

def _load_args(format, asset_db, ithor_rooms, scannet_labels, unknown_assets, labels, knowledge):
    # Category roles (ProcTHOR Static assets, unknown assets, Spark-DSG labels) come from the
    # knowledge base, as in csg-build; without a shipped one the library's built-in list is used.
    if knowledge is None:
        try:
            knowledge = [shipped("knowledge/categories.json")]
        except Error:
            knowledge = []
    return dict(format=format, asset_db=asset_db or "", ithor_rooms=ithor_rooms or "",
                scannet_labels=scannet_labels or "", unknown_assets=unknown_assets, labels=labels or "",
                knowledge=list(knowledge))


def _error(message: str, code: int, file: str, field: str, problem: str) -> Error:
    e = Error(message)
    e.code, e.file, e.field, e.problem = code, file, field, problem
    return e


def load_scenes(path: str | os.PathLike, *, format: str = "auto", asset_db: str | None = None,
                ithor_rooms: str | None = None, scannet_labels: str | None = None, unknown_assets: str = "import",
                labels: str | None = None, knowledge: Sequence[str] | None = None,
                on_line_error: Callable[[Error], None] | None = None) -> list[Scene]:
    """Every scene of one input, read by the loader csg-build uses: csg-scene, AI2-THOR metadata,
    ProcTHOR houses (also .jsonl / .jsonl.gz), rearrangement episodes, ScanNet scans, Spark-DSG.
    Raises csg.Error naming the file and field. A bad line of a JSON Lines input raises too, unless
    `on_line_error` is given: it then receives the line's csg.Error (file `<path>:<line>`) and
    reading goes on, as csg-build does."""
    if on_line_error is None:
        return _csg._load_scenes(os.fspath(path), **_load_args(format, asset_db, ithor_rooms, scannet_labels,
                                                               unknown_assets, labels, knowledge))
    scenes: list[Scene] = []
    for_each_scene(path, lambda s, line: scenes.append(s), format=format, asset_db=asset_db, ithor_rooms=ithor_rooms,
                   scannet_labels=scannet_labels, unknown_assets=unknown_assets, labels=labels, knowledge=knowledge,
                   on_line_error=on_line_error)
    return scenes


def load_scene(path: str | os.PathLike, **options) -> Scene:
    """The one scene of an input (csg.Error if it has several or none)."""
    scenes = load_scenes(path, **options)
    if len(scenes) != 1:
        problem = f"expected one scene, found {len(scenes)}; use load_scenes"
        raise _error(f"{os.fspath(path)}: {problem}", 2, os.fspath(path), "", problem)
    return scenes[0]


def for_each_scene(path: str | os.PathLike, callback: Callable[[Scene, int], None], *, format: str = "auto",
                   asset_db: str | None = None, ithor_rooms: str | None = None, scannet_labels: str | None = None,
                   unknown_assets: str = "import", labels: str | None = None,
                   knowledge: Sequence[str] | None = None, on_line_error: Callable[[Error], None] | None = None) -> None:
    """Streams the scenes of an input to callback(scene, line) — a ProcTHOR-10K .jsonl.gz one house
    at a time (line = its 1-based line; 0 for other inputs). A bad line raises, or with
    `on_line_error` is passed to it as a csg.Error and reading goes on."""
    forward = None if on_line_error is None else (lambda *a: on_line_error(_error(*a)))
    _csg._for_each_scene(os.fspath(path), callback, forward, **_load_args(format, asset_db, ithor_rooms, scannet_labels,
                                                                 unknown_assets, labels, knowledge))


# --- graphs ---------------------------------------------------------------------------------------

def build_graph(scene: Scene, *, d_thre: float = 1.0, metric: str = "center-3d", nearest: bool = True) -> SceneGraph:
    """The commonsense scene graph of paper Eq. 1 over the scene's stationary items."""
    return _csg._build_graph(scene, d_thre, metric, nearest)


def graph_json(scene: Scene, graph: SceneGraph | None = None, *, d_thre: float = 1.0, metric: str = "center-3d",
               nearest: bool = True) -> dict:
    """The csg-graph document csg-build --graph writes (nodes, edges, every movable object's links)."""
    if graph is None:
        graph = build_graph(scene, d_thre=d_thre, metric=metric, nearest=nearest)
    return json.loads(_csg._graph_json(scene, graph, d_thre, metric, nearest, -1))


# --- localization ---------------------------------------------------------------------------------

class Localization:
    """One localization: items (top `top`), regions (Eq. 6-7, lowest cost first), goal, and as numpy
    arrays the likelihood of every graph node and the Eq. 5 map."""

    def __init__(self, raw: _Localization):
        self._raw = raw
        self._doc = json.loads(raw.to_json(-1))

    def to_json(self, indent: int = -1) -> str:
        """The csg-localization document csg-localize prints (same text for the same input)."""
        return self._raw.to_json(indent)

    def as_dict(self) -> dict:
        return self._doc

    @property
    def target(self) -> dict:
        return self._raw.target

    @property
    def likelihoods(self):
        return self._raw.likelihoods

    @property
    def node_ids(self) -> list[str]:
        return self._raw.node_ids

    @property
    def likelihood_map(self):
        return self._raw.likelihood_map

    @property
    def map_origin(self):
        return self._raw.map_origin

    @property
    def map_cell_size(self) -> float:
        return self._raw.map_cell_size

    @property
    def items(self) -> list[dict]:
        return self._doc["items"]

    @property
    def regions(self) -> list[dict]:
        return self._doc["regions"]

    @property
    def goal(self) -> dict | None:
        return self._doc.get("goal")


class Localizer:
    """CSG-TL with its knowledge base and word vectors, loaded once (by default the shipped files the
    tools use). localize() releases the GIL and may be called from several threads."""

    def __init__(self, model: str | None = None, *, vectors: str | None = None,
                 knowledge: Sequence[str] | None = None, wordnet: str | None = None, name: str = "csg-tl"):
        self.model_path = model or shipped("models/csg-tl.csgm")
        self.vectors_path = vectors or shipped("vectors/glove-wink-100d-q8.csgv")
        self.knowledge_paths = _default_knowledge(knowledge)
        self._impl = _csg._Localizer(self.vectors_path, self.knowledge_paths, self.model_path,
                                     _wordnet_dir(wordnet), name)

    @property
    def scorer(self) -> Scorer:
        """The CSG-TL scorer (for evaluate_links and search_scene)."""
        return self._impl.scorer

    def resolve(self, request: str) -> TargetQuery:
        """A category or free-form request ("the remote I left in the living room") -> the target."""
        return self._impl.resolve(request)

    def localize(self, scene: Scene, target: str | TargetQuery, *, robot: Sequence[float] | None = None,
                 preset: str = "auto", radius: float = 0.75, room_hint_factor: float = 0.25,
                 top: int = 5) -> Localization:
        """csg-localize for one (scene, target): the same options and defaults, the same numbers."""
        q = target if isinstance(target, TargetQuery) else self._impl.resolve(target)
        if not q.described:  # as csg-localize: exit code 5, invalid
            problem = f"'{q.request}' says nothing the knowledge base, WordNet or the word vectors know"
            raise _error(f"{scene.id}: target: {problem}", 5, scene.id, "target", problem)
        if top < 0:
            problem = f"must be 0 (all) or a positive count, got {top}"
            raise _error(f"top: {problem}", 2, "", "top", problem)
        r = None if robot is None else (float(robot[0]), float(robot[1]))
        return Localization(self._impl._localize(scene, q, r, preset, radius, room_hint_factor, top))


# --- link evaluation (csg-eval links) ---------------------------------------------------------------

class LinkEvaluation:
    """The csg-eval-links result: to_json() is the text csg-eval --json writes; results is parsed."""

    def __init__(self, text: str, markdown: str):
        self._text = text
        self.markdown = markdown
        self.doc = json.loads(text)

    def to_json(self) -> str:
        return self._text


def evaluate_links(datasets: Mapping[str, Iterable[Scene]], scorers: Sequence[Scorer], *,
                   localizer: Localizer | None = None, d_thre: float = 1.0, metric: str = "center-3d",
                   nearest: bool = True, threshold: float = 0.5, threads: int = 1) -> LinkEvaluation:
    """Link-prediction metrics (paper Table I) of each scorer on each named dataset, as csg-eval links.
    With `localizer` the targets go through its resolver (as csg-eval does when a model is given)."""
    sets = [(name, list(scenes)) for name, scenes in datasets.items()]
    text, md = _csg._evaluate_links(sets, list(scorers), localizer._impl if localizer else None, d_thre, metric,
                                    nearest, threshold, threads)
    return LinkEvaluation(text, md)


# --- search (csg-search) --------------------------------------------------------------------------

def search_scene(scene: Scene, policies: Mapping[str, Scorer | None] | Sequence[str], *,
                 localizer: Localizer | None = None, episodes_per_scene: int = 20, seed: int = 1,
                 max_steps: int = 100, max_steps_house: int = 500, radius: float = 0.75, miss_prob: float = 0.0,
                 visibility: float = 1.5, cell_size: float = 0.05, as_json: bool = False) -> list:
    """The search episodes of one scene for each policy, as csg-search runs them: one dict per
    (episode, policy) — or with as_json the exact JSON line csg-search --out writes. `policies` maps
    csg-search's policy names to their scorers ("csg-os", "csg-os-nocs" and "statistical" rank with
    one; "frontier" and "random" need none); a list of names takes "csg-os" from `localizer`."""
    if not isinstance(policies, Mapping):
        named = {}
        for p in policies:
            if p in ("frontier", "random"):
                named[p] = None
            elif p == "csg-os" and localizer is not None:
                named[p] = localizer.scorer
            else:
                problem = f"'{p}' needs a scorer; pass a mapping {{name: scorer}}"
                raise _error(f"policies: {problem}", 2, "", "policies", problem)
        policies = named
    lines = _csg._search_scene(scene, list(policies.items()), localizer._impl if localizer else None,
                               episodes_per_scene, seed, max_steps, max_steps_house, radius, miss_prob, visibility,
                               cell_size)
    return lines if as_json else [json.loads(s) for s in lines]
