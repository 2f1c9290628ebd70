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

import math
import numbers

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
)
from . import _csg

__all__ = [
    "Error", "Object", "Room", "Scene", "SceneGraph", "Scorer", "TargetQuery", "Localizer", "Localization",
    "load_scenes", "load_scene", "for_each_scene", "scene_from_json", "save_scene", "save_spark_dsg",
    "build_graph", "graph_json", "evaluate_links", "LinkEvaluation", "search_scene", "cooccurrence_scorer",
    "receptacle_scorer", "share_dirs", "shipped", "SHIPPED_FILES", "INPUT_FORMATS", "__version__",
]

#: Where the shipped files are inside a share folder (the library's list, csg/shipped.hpp):
#: {"model": "models/csg-tl.csgm", "vectors": ..., "categories": ..., "pairs": ..., ...}.
SHIPPED_FILES = dict(_csg.SHIPPED_FILES)
#: The names `format=` takes: "auto" and the library's importer table, in detection order.
INPUT_FORMATS = tuple(_csg.INPUT_FORMATS)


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
    _text(relative, "relative")
    if isinstance(relative, bytes):
        relative = os.fsdecode(relative)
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
    return [shipped(SHIPPED_FILES["categories"]), shipped(SHIPPED_FILES["pairs"])]


# --- scenes ---------------------------------------------------------------------------------------

def _load_args(format, asset_db, ithor_rooms, scannet_labels, unknown_assets, labels, knowledge):
    # Category roles (ProcTHOR Static assets, unknown assets, Spark-DSG labels) come from the
    # knowledge base, as in csg-build; without a shipped one the library's built-in list is used.
    if knowledge is None:
        try:
            knowledge = [shipped(SHIPPED_FILES["categories"])]
        except Error:
            knowledge = []
    return dict(format=_text(format, "format"), asset_db=_opt_path(asset_db, "asset_db"),
                ithor_rooms=_opt_path(ithor_rooms, "ithor_rooms"),
                scannet_labels=_opt_path(scannet_labels, "scannet_labels"),
                unknown_assets=_text(unknown_assets, "unknown_assets"), labels=_opt_path(labels, "labels"),
                knowledge=_path_list(knowledge, "knowledge"))


def _error(message: str, code: int, file: str, field: str, problem: str) -> Error:
    e = Error(message)
    e.code, e.file, e.field, e.problem = code, file, field, problem
    e.kind = {2: "usage", 3: "io", 4: "parse", 5: "invalid", 6: "version", 7: "limit", 8: "verify", 9: "network",
              10: "unsupported"}.get(code, "")
    return e


# --- argument checks: every public function refuses a wrong argument with csg.Error (code 2,
# usage), naming the argument, before anything reaches the C++ layer (docs/python.md).

def _usage(field: str, problem: str) -> Error:
    return _error(f"{field}: {problem}", 2, "", field, problem)


def _type_name(value) -> str:
    return "None" if value is None else type(value).__name__


def _path(value, field: str) -> bytes:
    """A file or folder argument as the bytes the file system uses (a name that is not UTF-8 works)."""
    if isinstance(value, (str, bytes, os.PathLike)):
        try:
            p = os.fsencode(value)
        except (TypeError, ValueError) as e:
            raise _usage(field, f"not a path: {e}") from None
        if b"\0" in p:
            raise _usage(field, "a path cannot hold a NUL character")
        return p
    raise _usage(field, f"expected a path (str or os.PathLike), got {_type_name(value)}")


def _opt_path(value, field: str) -> bytes:
    return b"" if value is None or value == "" else _path(value, field)


def _path_list(value, field: str) -> list[bytes]:
    """One path or a sequence of them (a single "a.json" is one file, not its characters)."""
    if isinstance(value, (str, bytes, os.PathLike)):
        return [_path(value, field)]
    if value is None:
        return []
    try:
        items = list(value)
    except TypeError:
        raise _usage(field, f"expected a path or a list of paths, got {_type_name(value)}") from None
    return [_path(v, f"{field}[{k}]") for k, v in enumerate(items)]


def _ids(value, field: str) -> list:
    """None (none), one string (one id), or a sequence."""
    if value is None:
        return []
    if isinstance(value, (str, bytes)):
        return [value]
    try:
        return list(value)
    except TypeError:
        raise _usage(field, f"expected a list, got {_type_name(value)}") from None


def _text(value, field: str) -> str | bytes:
    if isinstance(value, (str, bytes)):
        return value
    raise _usage(field, f"expected a string, got {_type_name(value)}")


def _number(value, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _usage(field, f"expected a number, got {_type_name(value)}")
    v = float(value)
    if not math.isfinite(v):
        raise _usage(field, f"expected a finite number, got {value}")
    return v


def _integer(value, field: str, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise _usage(field, f"expected an integer, got {_type_name(value)}")
    v = int(value)
    if not lo <= v <= hi:
        raise _usage(field, f"must be in {lo}..{hi}, got {v}")
    return v


def _scene(value, field: str = "scene") -> Scene:
    if not isinstance(value, Scene):
        raise _usage(field, f"expected a csg.Scene, got {_type_name(value)}")
    return value


def _callable(value, field: str):
    if not callable(value):
        raise _usage(field, f"expected a callable, got {_type_name(value)}")
    return value


def _flag(value, field: str) -> bool:
    if not isinstance(value, bool):
        raise _usage(field, f"expected True or False, got {_type_name(value)}")
    return value


_INT32 = 2**31 - 1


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
        return _csg._load_scenes(_path(path, "path"), **_load_args(format, asset_db, ithor_rooms, scannet_labels,
                                                                   unknown_assets, labels, knowledge))
    _callable(on_line_error, "on_line_error")
    scenes: list[Scene] = []
    for_each_scene(path, lambda s, line: scenes.append(s), format=format, asset_db=asset_db, ithor_rooms=ithor_rooms,
                   scannet_labels=scannet_labels, unknown_assets=unknown_assets, labels=labels, knowledge=knowledge,
                   on_line_error=on_line_error)
    return scenes


def load_scene(path: str | os.PathLike, **options) -> Scene:
    """The one scene of an input (csg.Error if it has several or none)."""
    scenes = load_scenes(path, **options)
    if len(scenes) != 1:
        name = os.fsdecode(_path(path, "path"))
        problem = f"expected one scene, found {len(scenes)}; use load_scenes"
        raise _error(f"{name}: {problem}", 2, name, "", problem)
    return scenes[0]


def for_each_scene(path: str | os.PathLike, callback: Callable[[Scene, int], None], *, format: str = "auto",
                   asset_db: str | None = None, ithor_rooms: str | None = None, scannet_labels: str | None = None,
                   unknown_assets: str = "import", labels: str | None = None,
                   knowledge: Sequence[str] | None = None, on_line_error: Callable[[Error], None] | None = None) -> None:
    """Streams the scenes of an input to callback(scene, line) — a ProcTHOR-10K .jsonl.gz one house
    at a time (line = its 1-based line; 0 for other inputs). A bad line raises, or with
    `on_line_error` is passed to it as a csg.Error and reading goes on."""
    p = _path(path, "path")
    _callable(callback, "callback")
    if on_line_error is not None:
        _callable(on_line_error, "on_line_error")
    forward = None if on_line_error is None else (lambda *a: on_line_error(_error(*a)))
    _csg._for_each_scene(p, callback, forward, **_load_args(format, asset_db, ithor_rooms, scannet_labels,
                                                           unknown_assets, labels, knowledge))


def scene_from_json(text: str | bytes, name: str = "<string>") -> Scene:
    """A scene from csg-scene JSON text (str, or bytes that must be UTF-8)."""
    return _csg.scene_from_json(_text(text, "text"), _text(name, "name"))


def save_scene(scene: Scene, path: str | os.PathLike) -> None:
    """Writes csg-scene JSON (atomically)."""
    _csg._save_scene(_scene(scene), _path(path, "path"))


def save_spark_dsg(scene: Scene, path: str | os.PathLike) -> None:
    """Writes a Spark-DSG JSON graph (atomically)."""
    _csg._save_spark_dsg(_scene(scene), _path(path, "path"))


def cooccurrence_scorer(path: str | os.PathLike, unseen: str = "marginal") -> Scorer:
    """The statistical baseline from a csg-cooccurrence (or receptacles) file, as csg-eval --cooccurrence."""
    return _csg.cooccurrence_scorer(_path(path, "path"), _text(unseen, "unseen"))


def receptacle_scorer(path: str | os.PathLike) -> Scorer:
    """The receptacle prior of ProcTHOR's receptacles.json, as csg-eval --receptacles."""
    return _csg.receptacle_scorer(_path(path, "path"))


# --- graphs ---------------------------------------------------------------------------------------

def build_graph(scene: Scene, *, d_thre: float = 1.0, metric: str = "center-3d", nearest: bool = True) -> SceneGraph:
    """The commonsense scene graph of paper Eq. 1 over the scene's stationary items. The graph belongs to
    this scene object: graph_json and Scorer.score refuse it with any other scene."""
    return _csg._build_graph(_scene(scene), _number(d_thre, "d_thre"), _text(metric, "metric"),
                             _flag(nearest, "nearest"))


def graph_json(scene: Scene, graph: SceneGraph | None = None, *, d_thre: float = 1.0, metric: str = "center-3d",
               nearest: bool = True) -> dict:
    """The csg-graph document csg-build --graph writes (nodes, edges, every movable object's links)."""
    _scene(scene)
    if graph is None:
        graph = build_graph(scene, d_thre=d_thre, metric=metric, nearest=nearest)
    elif not isinstance(graph, SceneGraph):
        raise _usage("graph", f"expected a csg.SceneGraph, got {_type_name(graph)}")
    return json.loads(_csg._graph_json(scene, graph, _number(d_thre, "d_thre"), _text(metric, "metric"),
                                       _flag(nearest, "nearest"), -1))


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
        given = lambda v: v is not None and not (isinstance(v, (str, bytes)) and not v)  # noqa: E731
        self.model_path = (os.fsdecode(_path(model, "model")) if given(model)
                           else shipped(SHIPPED_FILES["model"]))
        self.vectors_path = (os.fsdecode(_path(vectors, "vectors")) if given(vectors)
                             else shipped(SHIPPED_FILES["vectors"]))
        # One path is one file (not its characters); a list is merged in order.
        self.knowledge_paths = [os.fsdecode(p) for p in _path_list(knowledge, "knowledge")] or _default_knowledge(None)
        wn = _wordnet_dir(None if wordnet is None else os.fsdecode(_path(wordnet, "wordnet")))
        self._impl = _csg._Localizer(os.fsencode(self.vectors_path), [os.fsencode(p) for p in self.knowledge_paths],
                                     os.fsencode(self.model_path), os.fsencode(wn), _text(name, "name"))

    @property
    def scorer(self) -> Scorer:
        """The CSG-TL scorer (for evaluate_links and search_scene)."""
        return self._impl.scorer

    def resolve(self, request: str) -> TargetQuery:
        """A category or free-form request ("the remote I left in the living room") -> the target."""
        return self._impl.resolve(_text(request, "request"))

    def localize(self, scene: Scene, target: str | TargetQuery, *, robot: Sequence[float] | None = None,
                 preset: str = "auto", radius: float = 0.75, room_hint_factor: float = 0.25,
                 top: int = 5, known: Sequence[str] | None = None, known_all: bool = False) -> Localization:
        """csg-localize for one (scene, target): the same options and defaults, the same numbers.
        `known` / `known_all` (csg-localize --known / --known-all): movable objects already seen,
        which join the graph as context and are never answers."""
        _scene(scene)
        q = target if isinstance(target, TargetQuery) else self._impl.resolve(_text(target, "target"))
        if not q.described:  # as csg-localize: exit code 5, invalid
            problem = f"'{q.request}' says nothing the knowledge base, WordNet or the word vectors know"
            raise _error(f"{scene.id}: target: {problem}", 5, scene.id, "target", problem)
        if isinstance(top, bool) or not isinstance(top, numbers.Integral) or not 0 <= top <= _INT32:
            problem = f"must be 0 (all) or a positive count up to {_INT32}, got {top!r}"
            raise _error(f"top: {problem}", 2, "", "top", problem)
        r = None
        if robot is not None:
            try:
                x, y = robot
            except (TypeError, ValueError):
                raise _usage("robot", f"expected (x, y) in metres, got {robot!r}") from None
            r = (_number(x, "robot[0]"), _number(y, "robot[1]"))
        ids = [_text(k, f"known[{i}]") for i, k in enumerate(_ids(known, "known"))]
        return Localization(self._impl._localize(scene, q, r, _text(preset, "preset"), _number(radius, "radius"),
                                                 _number(room_hint_factor, "room_hint_factor"), int(top), ids,
                                                 _flag(known_all, "known_all")))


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
                   nearest: bool = True, threshold: float = 0.5, threads: int = 1,
                   known_fractions: Sequence[float] = (), known_seed: int = 1) -> LinkEvaluation:
    """Link-prediction metrics (paper Table I) of each scorer on each named dataset, as csg-eval links.
    With `localizer` the targets go through its resolver (as csg-eval does when a model is given).
    `known_fractions` (csg-eval links --known-fraction): a row per fraction of each target's other
    movable objects known, drawn with `known_seed`."""
    if not isinstance(datasets, Mapping):
        raise _usage("datasets", f"expected a mapping {{name: scenes}}, got {_type_name(datasets)}")
    sets = []
    for name, scenes in datasets.items():
        _text(name, "datasets")
        if isinstance(scenes, (str, bytes)) or not isinstance(scenes, Iterable):
            raise _usage(f"datasets[{name!r}]", f"expected scenes, got {_type_name(scenes)}")
        items = list(scenes)
        for k, s in enumerate(items):
            _scene(s, f"datasets[{name!r}][{k}]")
        sets.append((name, items))
    if isinstance(scorers, (str, bytes)) or not isinstance(scorers, Iterable):
        raise _usage("scorers", f"expected a list of csg.Scorer, got {_type_name(scorers)}")
    scorers = list(scorers)
    for k, s in enumerate(scorers):
        if not isinstance(s, Scorer):
            raise _usage(f"scorers[{k}]", f"expected a csg.Scorer, got {_type_name(s)}")
    if localizer is not None and not isinstance(localizer, Localizer):
        raise _usage("localizer", f"expected a csg.Localizer, got {_type_name(localizer)}")
    text, md = _csg._evaluate_links(sets, scorers, localizer._impl if localizer else None, _number(d_thre, "d_thre"),
                                    _text(metric, "metric"), _flag(nearest, "nearest"),
                                    _number(threshold, "threshold"), _integer(threads, "threads", 0, 1024),
                                    [_number(f, f"known_fractions[{k}]") for k, f in enumerate(_ids(known_fractions, "known_fractions"))],
                                    _integer(known_seed, "known_seed", 0, 2**63))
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
    _scene(scene)
    if localizer is not None and not isinstance(localizer, Localizer):
        raise _usage("localizer", f"expected a csg.Localizer, got {_type_name(localizer)}")
    if isinstance(policies, (str, bytes)) or not isinstance(policies, (Mapping, Iterable)):
        raise _usage("policies", f"expected a list of policy names or a mapping {{name: scorer}}, got "
                                 f"{_type_name(policies)}")
    if not isinstance(policies, Mapping):
        named = {}
        for p in policies:
            _text(p, "policies")
            if p in ("frontier", "random"):
                named[p] = None
            elif p == "csg-os" and localizer is not None:
                named[p] = localizer.scorer
            else:
                problem = f"'{p}' needs a scorer; pass a mapping {{name: scorer}}"
                raise _error(f"policies: {problem}", 2, "", "policies", problem)
        policies = named
    for name, scorer in policies.items():
        _text(name, "policies")
        if scorer is not None and not isinstance(scorer, Scorer):
            raise _usage(f"policies[{name!r}]", f"expected a csg.Scorer or None, got {_type_name(scorer)}")
    lines = _csg._search_scene(scene, list(policies.items()), localizer._impl if localizer else None,
                               _integer(episodes_per_scene, "episodes_per_scene", 1, 100000),
                               _integer(seed, "seed", 0, 2**64 - 1), _integer(max_steps, "max_steps", 1, _INT32),
                               _integer(max_steps_house, "max_steps_house", 1, _INT32), _number(radius, "radius"),
                               _number(miss_prob, "miss_prob"), _number(visibility, "visibility"),
                               _number(cell_size, "cell_size"))
    return lines if as_json else [json.loads(s) for s in lines]
