"""Benchmarks of every measure (pytest-benchmark), side by side with scipy.stats.qmc.discrepancy on
the same input and the same cores (workers=-1 for both), at n = 256 and 4096, and at 65,536 when
JAGGIES_BENCH_LARGE=1 (minutes; one round each):

    JAGGIES_BENCH_LARGE=1 target/venv/bin/python -m pytest crates/python/benchmarks/test_measures_benchmarks.py \\
        --benchmark-columns=min,median --benchmark-sort=name

Recorded in docs/benchmarks.md.
"""

import os

import pytest

import jaggies

qmc = pytest.importorskip("scipy.stats.qmc")

LARGE = os.environ.get("JAGGIES_BENCH_LARGE") == "1"
SIZES = [256, 4096] + ([65536] if LARGE else [])
SETS = {n: jaggies.sample("random", n, seed=1) for n in SIZES}
SCIPY = {"l2-star": "L2-star", "cd": "CD", "wd": "WD", "md": "MD"}


def _run(benchmark, n, function):
    if n >= 65536:
        return benchmark.pedantic(function, rounds=1, iterations=1)
    return benchmark(function)


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("method", jaggies.measures())
def test_jaggies(benchmark, n, method):
    benchmark.group = f"measures-n{n}"
    points = SETS[n]
    value = _run(benchmark, n, lambda: jaggies.discrepancy(points, method=method, workers=-1))
    if method in SCIPY and n <= 4096:
        assert value == pytest.approx(qmc.discrepancy(points, method=SCIPY[method], workers=-1), rel=1e-9)


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("method", sorted(SCIPY))
def test_scipy(benchmark, n, method):
    benchmark.group = f"measures-n{n}"
    points = SETS[n]
    _run(benchmark, n, lambda: qmc.discrepancy(points, method=SCIPY[method], workers=-1))
