"""Scale-out on Dask distributed: localizations and search episodes mapped over a
``distributed.Client``. Tasks carry only paths and strings; each worker process loads the
localizer once and reuses it, and every result is the JSON text one process would produce, in
input order — so a cluster run is byte-identical to ``run_local`` (tested).

    from distributed import Client, LocalCluster
    import csg.dask
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1) as cluster, Client(cluster) as client:
        docs = csg.dask.localize(client, [("data/scenes/apartment.json", "mug", None)])
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

import csg

# One localizer per (worker) process and configuration: loading the model, knowledge and vectors
# costs far more than a localization.
_localizers: dict[tuple, csg.Localizer] = {}
_scenes: dict[tuple, list] = {}


def _localizer(config: Mapping[str, Any]) -> csg.Localizer:
    key = tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in config.items()))
    if key not in _localizers:
        _localizers[key] = csg.Localizer(**config)
    return _localizers[key]


def _scenes_of(path: str, load: Mapping[str, Any]) -> list:
    key = (path, tuple(sorted(load.items())))
    if key not in _scenes:
        if len(_scenes) > 64:  # bounded: a worker may see thousands of houses
            _scenes.clear()
        _scenes[key] = csg.load_scenes(path, **load)
    return _scenes[key]


def localize_jobs(jobs: Sequence[tuple], localizer: Mapping[str, Any] | None = None,
                  load: Mapping[str, Any] | None = None, options: Mapping[str, Any] | None = None) -> list[str]:
    """Runs jobs (scene path, target, robot or None) in this process: one csg-localization JSON line
    per (scene of the input, job), in order. The task that run_local and localize() map."""
    loc = _localizer(localizer or {})
    out = []
    for path, target, robot in jobs:
        for scene in _scenes_of(path, load or {}):
            out.append(loc.localize(scene, target, robot=robot, **(options or {})).to_json())
    return out


def search_paths(paths: Sequence[str], policies: Sequence[str], localizer: Mapping[str, Any] | None = None,
                 load: Mapping[str, Any] | None = None, options: Mapping[str, Any] | None = None) -> list[str]:
    """csg-search's episode lines for every scene of `paths` (policy names: csg-os uses the
    localizer's model, frontier and random need none), in order."""
    loc = _localizer(localizer or {}) if "csg-os" in policies else None
    out = []
    for path in paths:
        for scene in _scenes_of(path, load or {}):
            out.extend(csg.search_scene(scene, list(policies), localizer=loc, as_json=True, **(options or {})))
    return out


def _chunks(items: Sequence, size: int) -> list[Sequence]:
    return [items[i:i + size] for i in range(0, len(items), size)]


def _gather(client, func, chunks: Iterable, **kwargs) -> list[str]:
    futures = [client.submit(func, list(c), pure=False, **kwargs) for c in chunks]
    out: list[str] = []
    for part in client.gather(futures):  # in submission order
        out.extend(part)
    return out


def localize(client, jobs: Sequence[tuple], *, chunk: int = 20, localizer: Mapping[str, Any] | None = None,
             load: Mapping[str, Any] | None = None, **options) -> list[str]:
    """localize_jobs over the cluster, `chunk` jobs per task; the same list of JSON lines."""
    jobs = [(str(p), t, None if r is None else (float(r[0]), float(r[1]))) for p, t, r in jobs]
    return _gather(client, localize_jobs, _chunks(jobs, chunk), localizer=localizer, load=load, options=options)


def search(client, paths: Sequence[str], policies: Sequence[str], *, chunk: int = 1,
           localizer: Mapping[str, Any] | None = None, load: Mapping[str, Any] | None = None,
           **options) -> list[str]:
    """search_paths over the cluster, `chunk` scene inputs per task; the same episode lines."""
    return _gather(client, search_paths, _chunks([str(p) for p in paths], chunk), policies=list(policies),
                   localizer=localizer, load=load, options=options)


def run_local(kind: str, *args, **kwargs) -> list[str]:
    """The one-process reference: run_local("localize", jobs, ...) or run_local("search", paths, policies, ...)."""
    if kind == "localize":
        return localize_jobs(*args, **kwargs)
    if kind == "search":
        return search_paths(*args, **kwargs)
    raise ValueError(f"kind must be 'localize' or 'search', got {kind!r}")
