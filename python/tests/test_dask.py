"""Dask distributed: two worker processes on loopback give byte-identical results to one process."""
import pytest

pytest.importorskip("distributed")
from distributed import Client, LocalCluster  # noqa: E402

import csg.dask  # noqa: E402
from conftest import APARTMENT, ROOT  # noqa: E402

TARGETS = ["mug", "towel", "the remote I left in the living room", "book", "apple"]
ROBOTS = [None, (1.0, 1.5), (3.0, 2.0), (5.0, 1.0)]


@pytest.fixture(scope="module")
def client():
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as c:
        yield c


def test_localize_on_two_workers_is_byte_identical(client):
    jobs = [(str(APARTMENT), t, r) for t in TARGETS for r in ROBOTS]
    local = csg.dask.run_local("localize", jobs)
    remote = csg.dask.localize(client, jobs, chunk=3)
    assert len(local) == len(jobs)
    assert "\n".join(remote) == "\n".join(local)
    # Both workers took part (the tasks were spread, not run on one).
    who = client.run(lambda: len(csg.dask._localizers))
    assert sorted(who.values()) == [1, 1]


def test_search_on_two_workers_is_byte_identical(client):
    paths = [str(APARTMENT)] * 2
    opts = dict(episodes_per_scene=2, seed=3)
    local = csg.dask.run_local("search", paths, ["csg-os", "frontier"], options=opts)
    remote = csg.dask.search(client, paths, ["csg-os", "frontier"], **opts)
    assert len(local) == 2 * 2 * 2
    assert "\n".join(remote) == "\n".join(local)
