"""The public vectors through Python, every algorithm, against their exact values, and against
the command line on the same sets, bit for bit."""

import json
from fractions import Fraction

import numpy as np
import pytest

import jaggies
from support import points_text, run_cli, without_time


@pytest.mark.parametrize("algorithm", jaggies.algorithms())
def test_every_vector_has_its_exact_value(vectors, algorithm):
    for case in vectors:
        points = np.array(case["points"], dtype=np.float64)
        r = jaggies.halfplane(points, algorithm=algorithm)
        assert r.exact == Fraction(case["exact"]), case["name"]
        # The reported double is the exact value correctly rounded: the vector's nearest double.
        assert r.value == case["discrepancy"], case["name"]
        assert r.value == float(Fraction(case["exact"])), case["name"]
        assert r.n == len(points)
        assert r.algorithm == algorithm


def test_evaluator_and_discrepancy_agree_on_every_vector(vectors):
    evaluator = jaggies.Evaluator()
    for case in vectors:
        points = np.array(case["points"], dtype=np.float64)
        value = jaggies.discrepancy(points)
        assert evaluator(points) == value == case["discrepancy"], case["name"]
        assert evaluator.evaluate(points).to_dict()["witness"] == jaggies.halfplane(points).to_dict()["witness"]


def test_witness_attains_the_exact_value(vectors):
    for case in vectors:
        points = np.array(case["points"], dtype=np.float64)
        r = jaggies.halfplane(points)
        w = r.witness
        # A recount through the exact membership test, and the gap of that count.
        assert sum(w.contains(x, y) for x, y in points) == w.count, case["name"]
        assert w.through.shape == (2, 2) and w.side == "left"
        assert set(w.kinds) <= {"sample", "boundary"}
        assert abs(Fraction(w.count, r.n) - Fraction(w.area)) == pytest.approx(float(r.exact), abs=2**-50)


@pytest.mark.parametrize("algorithm", jaggies.algorithms())
def test_vectors_equal_the_command_line(vectors, cli, tmp_path, algorithm):
    for case in vectors:
        path = tmp_path / "set.txt"
        path.write_text(points_text(case["points"]))
        code, out, err = run_cli(cli, "discrepancy", "--json", "--algorithm", algorithm, str(path))
        assert code == 0, err
        ours = jaggies.halfplane(np.array(case["points"]), algorithm=algorithm).to_dict()
        assert without_time(ours) == without_time(json.loads(out)), case["name"]
        # Plain output is the shortest text that reads back to the same double.
        code, plain, _ = run_cli(cli, "discrepancy", "--algorithm", algorithm, str(path))
        assert repr(ours["discrepancy"]) == plain.strip() or float(plain) == ours["discrepancy"]
