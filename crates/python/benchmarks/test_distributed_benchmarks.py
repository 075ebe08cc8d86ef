"""The exact sweep through Dask against the same sweep in this process (pytest-benchmark), side by
side in one run: one random set of 8,192 points on the machine's two cores, as
``jaggies.halfplane(points, workers=2)`` and as ``jaggies.distributed.discrepancy`` on a
LocalCluster of two single-threaded worker processes (the points scattered once per call, eight
tasks, the merge). The difference is Dask's cost: scheduling, the scatter, and the partials'
transfer. Record the results in docs/benchmarks.md.
"""

import pytest

import jaggies

distributed = pytest.importorskip("dask.distributed")

POINTS = jaggies.sample("random", 8192, seed=0)


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


@pytest.mark.benchmark(group="dask-n8192")
def test_in_process_two_threads(benchmark):
    result = benchmark(jaggies.halfplane, POINTS, workers=2)
    assert result.value == jaggies.halfplane(POINTS, algorithm="angular", workers=1).value


@pytest.mark.benchmark(group="dask-n8192")
def test_local_cluster_two_workers(benchmark, client):
    from jaggies import distributed as jd

    result = benchmark(jd.discrepancy, POINTS, client=client, tasks=8)
    local = jaggies.halfplane(POINTS)
    assert result.value == local.value and result.to_dict()["witness"] == local.to_dict()["witness"]
