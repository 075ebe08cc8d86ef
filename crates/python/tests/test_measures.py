"""The other measures through Python: scipy's L2 family against scipy itself, the star discrepancy
against a brute force in exact fractions, and every measure against the command line."""

import json
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, seed, settings
from hypothesis import strategies as st

import jaggies
from support import points_text, run_cli, without_time

qmc = pytest.importorskip("scipy.stats.qmc")

SCIPY = {"l2-star": "L2-star", "cd": "CD", "wd": "WD", "md": "MD"}


def degenerate_sets():
    rng = np.random.default_rng(3)
    yield "random 64", rng.random((64, 2))
    yield "random 500", rng.random((500, 2))
    yield "one point", np.array([[0.3, 0.7]])
    yield "corner", np.array([[0.0, 0.0]])
    yield "far corner, duplicated", np.ones((5, 2))
    yield "edges", np.array([[0.0, 0.5], [1.0, 0.5], [0.5, 0.0], [0.5, 1.0], [1.0, 1.0]])
    yield "grid 16", jaggies.sample("grid", 16)
    yield "column", np.column_stack([np.full(9, 0.5), np.linspace(0, 1, 9)])
    yield "duplicates", np.repeat(rng.random((7, 2)), 3, axis=0)
    yield "tiny", np.array([[5e-324, 1e-310], [1e-300, 0.5], [0.5, 5e-324]])


def l2_reference(points, method):
    """scipy's formulas (scipy/stats/_qmc_cy.pyx), every term in floating point but every sum
    exact (math.fsum): an independent reference accurate to about 1e-16."""
    x, y = points[:, 0], points[:, 1]
    n = len(points)
    c = lambda t: np.abs(t - 0.5)  # noqa: E731
    X1, X2 = np.meshgrid(x, x, indexing="ij")
    Y1, Y2 = np.meshgrid(y, y, indexing="ij")
    if method == "cd":
        single = (1 + 0.5 * c(x) - 0.5 * c(x) ** 2) * (1 + 0.5 * c(y) - 0.5 * c(y) ** 2)
        b = lambda s, t: 1 + 0.5 * c(s) + 0.5 * c(t) - 0.5 * np.abs(s - t)  # noqa: E731
        terms = [(13 / 12) ** 2, -2 / n * math.fsum(single)]
    elif method == "wd":
        b = lambda s, t: 1.5 - np.abs(s - t) + np.abs(s - t) ** 2  # noqa: E731
        terms = [-((4 / 3) ** 2)]
    elif method == "md":
        single = (5 / 3 - 0.25 * c(x) - 0.25 * c(x) ** 2) * (5 / 3 - 0.25 * c(y) - 0.25 * c(y) ** 2)
        b = lambda s, t: 15 / 8 - 0.25 * c(s) - 0.25 * c(t) - 0.75 * np.abs(s - t) + 0.5 * np.abs(s - t) ** 2  # noqa: E731
        terms = [(19 / 12) ** 2, -2 / n * math.fsum(single)]
    else:
        single = (1 - x**2) * (1 - y**2)
        b = lambda s, t: 1 - np.maximum(s, t)  # noqa: E731
        terms = [1 / 9, -0.5 / n * math.fsum(single)]
    terms.append(math.fsum((b(X1, X2) * b(Y1, Y2)).ravel()) / n**2)
    q = math.fsum(terms)
    return math.sqrt(max(q, 0.0)) if method == "l2-star" else q


@pytest.mark.parametrize("method", sorted(SCIPY))
def test_the_l2_family_equals_scipy(method):
    for name, points in degenerate_sets():
        ours = jaggies.discrepancy(points, method=method)
        theirs = qmc.discrepancy(points, method=SCIPY[method])
        reference = l2_reference(points, method)
        # Against the exactly summed reference: a few 1e-16.
        assert ours == pytest.approx(reference, rel=1e-12, abs=1e-15), name
        n = len(points)
        # Equal to scipy to 1e-12 relative; where not (scipy sums n² terms plainly), scipy is
        # within its own rounding error of the reference and we are nearer to it: at n = 500,
        # 1.8e-13 against our 1e-18 for cd.
        if ours != pytest.approx(theirs, rel=1e-12, abs=1e-16):
            assert abs(theirs - reference) < 4 * n * 2.2e-16, name
            assert abs(ours - reference) < abs(theirs - reference), name
        # scipy's own names work too.
        assert jaggies.discrepancy(points, method=SCIPY[method]) == ours


def test_which_are_squared_as_scipy_returns_them():
    points = jaggies.sample("random", 32, seed=1)
    for method in SCIPY:
        d = jaggies.measure(points, method=method).to_dict()
        assert d["squared"] == (method != "l2-star") and d["measure"] == method


def star_brute(points):
    """Every box of X × Y in exact fractions."""
    n = len(points)
    xs = sorted({float(x) for x, _ in points} | {1.0})
    ys = sorted({float(y) for _, y in points} | {1.0})
    best = Fraction(0)
    for x in xs:
        for y in ys:
            area = Fraction(x) * Fraction(y)
            open_count = sum(1 for p, q in points if p < x and q < y)
            closed_count = sum(1 for p, q in points if p <= x and q <= y)
            best = max(best, area - Fraction(open_count, n), Fraction(closed_count, n) - area)
    return best


@seed(20261216)
@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.sampled_from([0.0, 0.25, 0.5, 0.75, 1.0, 1 / 3, 5e-324]) | st.floats(0, 1), st.sampled_from([0.0, 0.5, 1.0, 0.1]) | st.floats(0, 1)), min_size=1, max_size=20))
def test_star_is_the_exact_brute_force(points):
    r = jaggies.measure(np.array(points, dtype=np.float64), method="star")
    exact = star_brute(points)
    assert r.exact == exact
    assert r.value == float(exact)
    w = r.witness
    assert sum(w.contains(x, y) for x, y in points) == w.count


@pytest.mark.parametrize("method", jaggies.measures())
def test_every_measure_equals_the_command_line(cli, tmp_path, method):
    for name, points in degenerate_sets():
        path = tmp_path / "set.txt"
        path.write_text(points_text(points))
        code, out, err = run_cli(cli, "discrepancy", "--measure", method, "--json", str(path))
        assert code == 0, err
        assert without_time(jaggies.measure(points, method=method).to_dict()) == without_time(json.loads(out)), name


def test_gradients_and_their_errors():
    points = jaggies.sample("jittered", 16, seed=2)
    value, g = jaggies.gradient(points, method="random-edge")
    assert value == jaggies.discrepancy(points, method="random-edge") and g.shape == (16, 2)
    with pytest.raises(ValueError, match="star has no gradient"):
        jaggies.gradient(points, method="star")
    with pytest.raises(ValueError, match="method: unknown measure 'l3'"):
        jaggies.discrepancy(points, method="l3")


@pytest.mark.parametrize("method", ["star", "random-edge", "cd"])
def test_search_and_optimize_on_a_measure_equal_the_command_line(cli, method):
    code, out, err = run_cli(cli, "search", "--kind", "jittered", "-n", "16", "--candidates", "30", "--seed", "4", "--measure", method, "--json")
    assert code == 0, err
    _, result = jaggies.search("jittered", 16, 30, seed=4, measure=method)
    theirs, ours = json.loads(out), result.to_dict()
    for key in ["n", "measure", "discrepancy", "evaluations", "points", "halfplane"]:
        assert ours[key] == theirs[key], key
    code, out, err = run_cli(cli, "optimize", "-n", "16", "--kind", "jittered", "--evaluations", "200", "--seed", "4", "--measure", method, "--json")
    assert code == 0, err
    start = jaggies.sample("jittered", 16, seed=4)
    points, result = jaggies.optimize(16, kind="jittered", evaluations=200, seed=4, measure=method)
    theirs = json.loads(out)
    assert result.to_dict()["points"] == theirs["points"]
    assert result.value == theirs["discrepancy"] < jaggies.discrepancy(start, method=method)
    assert result.halfplane == jaggies.discrepancy(points)


def test_the_periodogram_is_the_direct_sum():
    points = jaggies.sample("random", 50, seed=8)
    s = jaggies.spectrum(points, radius=6)
    k = np.arange(-6, 7)
    ky, kx = np.meshgrid(k, k, indexing="ij")
    phase = -2j * np.pi * (kx[..., None] * points[:, 0] + ky[..., None] * points[:, 1])
    direct = np.abs(np.exp(phase).sum(axis=-1)) ** 2 / len(points)
    assert np.allclose(s.power, direct, rtol=1e-10, atol=1e-12)
    # Rings: the mean of the direct values with ρ ≤ |k| < ρ + 1.
    radius = np.sqrt(kx**2 + ky**2)
    for rho in range(1, 6):
        ring = (radius >= rho) & (radius < rho + 1)
        assert s.radial[rho] == pytest.approx(direct[ring].mean(), rel=1e-10)
        assert s.anisotropy[rho] == pytest.approx(direct[ring].var() / direct[ring].mean() ** 2, rel=1e-8, abs=1e-12)


def test_spectra_equal_the_command_line(cli):
    code, out, err = run_cli(cli, "spectrum", "--kind", "poisson", "-n", "64", "--realisations", "3", "--radius", "12", "--seed", "5", "--json")
    assert code == 0, err
    theirs = json.loads(out)
    s = jaggies.spectrum(kind="poisson", n=64, realisations=3, radius=12, seed=5)
    assert s.power.tolist() == theirs["power"]
    assert s.radial.tolist() == theirs["radial"] and s.anisotropy.tolist() == theirs["anisotropy"]
    with pytest.raises(ValueError, match="realisations: at least one"):
        jaggies.spectrum(kind="poisson", n=64, realisations=0)
    with pytest.raises(ValueError, match="radius: 10000 needs"):
        jaggies.spectrum(kind="poisson", n=64, radius=10000)
    with pytest.raises(ValueError, match="give a sample, or kind= and n="):
        jaggies.spectrum()
