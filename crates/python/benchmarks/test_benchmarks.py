"""Benchmarks (pytest-benchmark): run with a release build of the command line,

    JAGGIES_CLI=target/release/jaggies target/venv/bin/python -m pytest crates/python/benchmarks \\
        --benchmark-columns=min,median,ops --benchmark-sort=name

and record the results in docs/benchmarks.md. ./test.sh runs each once (--benchmark-disable) so
that they keep working. Groups compare like with like, side by side in one run:

- ``overhead-n16``: 1,000 jittered sets of 16 points, the Python ``Evaluator`` called once per set
  against the Rust ``Evaluator`` looping over the same sets (one call for all of them);
- ``n1024``, ``n4096``: one random set, Python against the command line (a process start and a
  text parse included) and, for scale only, ``scipy.stats.qmc.discrepancy`` (a different measure,
  the centred L2 discrepancy);
- ``two-threads``: two sets of 2,048 points with ``workers=1``, one after the other against two
  Python threads at once (the GIL is released);
- ``atlas-n256``: ``jaggies.best(256)`` (find, parse and verify the built-in entry) against the
  exact evaluation of its points alone, and against ``jaggies best -n 256`` (a process).
"""

import subprocess
import threading

import numpy as np
import pytest

import jaggies

SETS16 = [jaggies.sample("jittered", 16, seed=s) for s in range(1000)]


@pytest.mark.benchmark(group="overhead-n16")
def test_python_evaluator_per_call(benchmark):
    evaluator = jaggies.Evaluator()

    def loop():
        return sum(evaluator(s) for s in SETS16)

    total = benchmark(loop)
    assert total == jaggies._jaggies._RustLoop(SETS16).run()


@pytest.mark.benchmark(group="overhead-n16")
def test_rust_evaluator_loop(benchmark):
    rust = jaggies._jaggies._RustLoop(SETS16)
    benchmark(rust.run)


@pytest.fixture(scope="module")
def random_sets(tmp_path_factory):
    sets = {}
    for n in (1024, 4096):
        points = jaggies.sample("random", n, seed=1)
        path = tmp_path_factory.mktemp("sets") / f"random-{n}.txt"
        path.write_text("".join(f"{float(x)!r} {float(y)!r}\n" for x, y in points))
        sets[n] = (points, path)
    return sets


@pytest.mark.parametrize("n", [1024, 4096])
def test_python_halfplane(benchmark, random_sets, n):
    benchmark.group = f"n{n}"
    points, _ = random_sets[n]
    benchmark(jaggies.halfplane, points)


@pytest.mark.parametrize("n", [1024, 4096])
def test_command_line(benchmark, random_sets, cli, n):
    benchmark.group = f"n{n}"
    points, path = random_sets[n]
    out = benchmark(lambda: subprocess.run([cli, "discrepancy", str(path)], capture_output=True, text=True, check=True).stdout)
    assert float(out) == jaggies.discrepancy(points)


@pytest.mark.parametrize("n", [1024, 4096])
def test_scipy_centred_l2_for_scale(benchmark, random_sets, n):
    qmc = pytest.importorskip("scipy.stats.qmc")
    benchmark.group = f"n{n}"
    points, _ = random_sets[n]
    benchmark(qmc.discrepancy, points)


SETS2048 = [jaggies.sample("random", 2048, seed=s) for s in (1, 2)]


@pytest.mark.benchmark(group="two-threads")
def test_two_sets_one_after_the_other(benchmark):
    benchmark(lambda: [jaggies.halfplane(p, workers=1).value for p in SETS2048])


@pytest.mark.benchmark(group="two-threads")
def test_two_sets_in_two_threads(benchmark):
    def both():
        threads = [threading.Thread(target=jaggies.halfplane, args=(p,), kwargs={"workers": 1}) for p in SETS2048]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    benchmark(both)


@pytest.mark.benchmark(group="atlas-n256")
def test_atlas_best_from_the_package(benchmark):
    points, result = benchmark(jaggies.best, 256)
    assert result.value == jaggies.discrepancy(points)


@pytest.mark.benchmark(group="atlas-n256")
def test_atlas_points_evaluated_alone(benchmark):
    points = jaggies.best(256)[0]
    value = benchmark(jaggies.discrepancy, points)
    assert value == jaggies.best(256)[1].value


@pytest.mark.benchmark(group="atlas-n256")
def test_atlas_best_from_the_command_line(benchmark, cli):
    out = benchmark(lambda: subprocess.run([cli, "best", "-n", "256"], capture_output=True, text=True, check=True).stdout)
    points = np.array([[float(v) for v in line.split()] for line in out.splitlines() if not line.startswith("#")])
    assert np.array_equal(points, jaggies.best(256)[0])
