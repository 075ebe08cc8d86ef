"""Property tests (hypothesis, fixed seed): Python's results equal the command line's on the same
sets, bit for bit, for every algorithm, generator, search and optimisation."""

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, seed
from hypothesis import strategies as st

import jaggies
from support import points_text, run_cli, without_time

# Coordinates where exactness is hard: the pixel's edges and centre, dyadics, tiny and subnormal
# values, values a few ulps apart, and anything in between.
special = st.sampled_from(
    [0.0, 1.0, 0.5, 0.25, 0.75, 1 / 3, 2 / 3, 5e-324, 2.2250738585072014e-308, 1e-300, 1 - 2**-53, 2**-60, 0.1, 0.6]
)
coordinate = st.one_of(special, st.floats(0.0, 1.0, allow_nan=False, allow_infinity=False))
point = st.tuples(coordinate, coordinate)
point_sets = st.lists(point, min_size=1, max_size=24).flatmap(
    # Duplicates: repeat some of the points.
    lambda ps: st.lists(st.sampled_from(ps), max_size=4).map(lambda extra: ps + extra)
)

PROFILE = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)


@seed(20261216)
@PROFILE
@given(points=point_sets, algorithm=st.sampled_from(["brute", "angular", "arrangement", "sweep"]))
def test_python_equals_the_command_line(cli, tmp_path_factory, points, algorithm):
    path = tmp_path_factory.mktemp("p") / "set.txt"
    path.write_text(points_text(points))
    code, out, err = run_cli(cli, "discrepancy", "--json", "--algorithm", algorithm, str(path))
    assert code == 0, err
    ours = jaggies.halfplane(np.array(points, dtype=np.float64), algorithm=algorithm).to_dict()
    assert without_time(ours) == without_time(json.loads(out))


@seed(20261216)
@PROFILE
@given(points=point_sets)
def test_every_path_gives_the_same_result(points):
    array = np.array(points, dtype=np.float64)
    results = [jaggies.halfplane(array, algorithm=a).to_dict() for a in jaggies.algorithms()]
    results.append(jaggies.Evaluator().evaluate(array).to_dict())
    results.append(jaggies.halfplane(array, workers=1).to_dict())
    first = without_time(results[0])
    for r in results[1:]:
        r = without_time(r)
        r["algorithm"] = first["algorithm"]
        assert r == first


def test_the_arrangement_past_its_memory_limit_sweeps_with_the_same_result():
    # 3,000 lines need about 300 MB of DCEL; with 1 KB allowed, the levels come from the sweep.
    sample = jaggies.sample("random", 3000, seed=1)
    limited = without_time(jaggies.halfplane(sample, algorithm="arrangement", memory_limit=1000).to_dict())
    angular = without_time(jaggies.halfplane(sample).to_dict())
    assert limited["algorithm"] == "arrangement"
    limited["algorithm"] = angular["algorithm"]
    assert limited == angular


@seed(20261216)
@settings(max_examples=30, deadline=None, derandomize=True)
@given(kind=st.sampled_from(jaggies.kinds()), n=st.integers(1, 80), s=st.integers(-(2**63), 2**64 - 1))
def test_generators_equal_the_command_line(cli, kind, n, s):
    code, out, err = run_cli(cli, "sample", kind, "-n", str(n), "--seed", str(s))
    assert code == 0, err
    theirs = np.array([[float(v) for v in line.replace(",", " ").split()] for line in out.splitlines() if line and not line.startswith("#")])
    ours = jaggies.sample(kind, n, seed=s)
    assert ours.shape == (n, 2)
    # Bit for bit: the text is shortest round-trip, so reading it back gives the same doubles.
    assert np.array_equal(ours.view(np.uint64), theirs.view(np.uint64))


def test_search_equals_the_command_line(cli):
    for kind, n, candidates, s in [("jittered", 16, 60, 3), ("random", 9, 40, -1), ("sobol", 32, 20, 7)]:
        code, out, err = run_cli(cli, "search", "--kind", kind, "-n", str(n), "--candidates", str(candidates), "--seed", str(s), "--json")
        assert code == 0, err
        theirs = json.loads(out)
        points, result = jaggies.search(kind, n, candidates, seed=s, workers=1)
        ours = result.to_dict()
        assert np.array_equal(points, np.array(theirs["points"]))
        for key in ["n", "discrepancy", "exact", "evaluations", "points", "witness"]:
            assert ours[key] == theirs[key], key


def test_optimize_equals_the_command_line(cli, tmp_path):
    code, out, err = run_cli(cli, "optimize", "-n", "12", "--kind", "random", "--evaluations", "300", "--seed", "5", "--json")
    assert code == 0, err
    theirs = json.loads(out)
    points, result = jaggies.optimize(12, kind="random", evaluations=300, seed=5)
    ours = result.to_dict()
    for key in ["n", "discrepancy", "exact", "evaluations", "points", "witness"]:
        assert ours[key] == theirs[key], key
    # From a start file, the same as from a start array.
    start = jaggies.sample("jittered", 10, seed=2)
    path = tmp_path / "start.txt"
    path.write_text(points_text(start))
    code, out, err = run_cli(cli, "optimize", "--start", str(path), "--evaluations", "200", "--seed", "9", "--json")
    assert code == 0, err
    _, result = jaggies.optimize(start=start, evaluations=200, seed=9)
    assert result.to_dict()["points"] == json.loads(out)["points"]
    # Every symmetry, the same through both front ends; a refused one is a ValueError and exit 2.
    for symmetry in ["none", "half-turn", "quarter-turn"]:
        code, out, err = run_cli(
            cli, "optimize", "-n", "12", "--kind", "cmj", "--evaluations", "300", "--seed", "5", "--symmetry", symmetry, "--json"
        )
        assert code == 0, err
        _, result = jaggies.optimize(12, kind="cmj", evaluations=300, seed=5, symmetry=symmetry)
        assert result.to_dict()["points"] == json.loads(out)["points"], symmetry
    # The minimax refinement, the same through both front ends.
    for refinement in ["0", "40"]:
        code, out, err = run_cli(
            cli, "optimize", "-n", "20", "--kind", "cmj", "--evaluations", "500", "--seed", "3", "--refinement", refinement, "--json"
        )
        assert code == 0, err
        _, result = jaggies.optimize(20, kind="cmj", evaluations=500, seed=3, refinement=int(refinement))
        assert result.to_dict()["points"] == json.loads(out)["points"], refinement
        assert result.evaluations == json.loads(out)["evaluations"]
    with pytest.raises(ValueError, match="refinement"):
        jaggies.optimize(12, kind="cmj", evaluations=30, refinement=-1)
    code, _, err = run_cli(cli, "optimize", "-n", "10", "--kind", "cmj", "--evaluations", "30", "--symmetry", "quarter-turn")
    assert code == 2 and "n mod 4" in err
    with pytest.raises(ValueError, match="n mod 4"):
        jaggies.optimize(10, kind="cmj", evaluations=30, symmetry="quarter-turn")


def test_results_do_not_depend_on_workers():
    points = jaggies.sample("random", 700, seed=4)
    one = without_time(jaggies.halfplane(points, workers=1).to_dict())
    assert without_time(jaggies.halfplane(points, workers=2).to_dict()) == one
    assert without_time(jaggies.halfplane(points, workers=-1).to_dict()) == one
    assert jaggies.search("cmj", 16, 50, seed=2, workers=1)[1].to_dict()["points"] == jaggies.search("cmj", 16, 50, seed=2, workers=2)[1].to_dict()["points"]
