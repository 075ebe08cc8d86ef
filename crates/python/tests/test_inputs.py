"""Bad input raises a clear ValueError/TypeError (the command line's message where it has one),
array-likes of every layout give the same value, and a panic never crosses into Python."""

import numpy as np
import pytest

import jaggies
from support import points_text, run_cli

GRID = [[0.25, 0.25], [0.25, 0.75], [0.75, 0.25], [0.75, 0.75]]


@pytest.mark.parametrize(
    "sample, error, message",
    [
        ([], ValueError, "sample: the sample set is empty"),
        (np.zeros((0, 2)), ValueError, "sample: the sample set is empty"),
        ([0.5, 0.5], ValueError, "expected an (n, 2) array of points (x, y), got shape (2,)"),
        ([[0.5, 0.5, 0.5]], ValueError, "got shape (1, 3)"),
        (np.zeros((2, 2, 2)), ValueError, "got shape (2, 2, 2)"),
        ([[0.5, float("nan")]], ValueError, "sample: point 1: y = NaN is not a finite number"),
        ([[0.5, 0.5], [float("inf"), 0.5]], ValueError, "sample: point 2: x = inf is not a finite number"),
        ([[0.5, 1.5]], ValueError, "sample: point 1: y = 1.5 is outside the pixel [0, 1]"),
        ([[-1e-300, 0.5]], ValueError, "x = -1e-300 is outside the pixel [0, 1]"),
        ("points", TypeError, "numpy cannot read as numbers"),
        ([["a", "b"]], TypeError, "numpy cannot read as numbers"),
        ([[0.5, None]], ValueError, "is not a finite number"),
        (None, ValueError, "got shape ()"),
    ],
)
def test_bad_samples_raise_clear_errors(sample, error, message):
    for call in (jaggies.discrepancy, jaggies.halfplane, jaggies.Evaluator(), jaggies.Evaluator().evaluate):
        with pytest.raises(error) as raised:
            call(sample)
        assert message in str(raised.value)


@pytest.mark.parametrize(
    "line, problem",
    [("0.5 1.5", "y = 1.5 is outside the pixel [0, 1]"), ("nan 0.5", "is not a finite number"), ("0.5 -2", "y = -2 is outside the pixel [0, 1]")],
)
def test_messages_say_what_the_command_line_says(cli, line, problem):
    code, _, err = run_cli(cli, "discrepancy", stdin=line + "\n")
    assert code == 2 and problem in err
    x, y = (float(v) for v in line.split())
    with pytest.raises(ValueError) as raised:
        jaggies.discrepancy([[x, y]])
    assert problem in str(raised.value)
    # The same axis is named.
    assert err.split(": ")[-2 if "finite" in problem else -1][0] == str(raised.value).split(": ")[-1][0]


@pytest.mark.parametrize(
    "call, error, message",
    [
        (lambda: jaggies.halfplane(GRID, algorithm="fast"), ValueError, "algorithm: unknown algorithm 'fast' (expected one of: brute, angular, arrangement, sweep)"),
        (lambda: jaggies.discrepancy(GRID, method="spectral"), ValueError, "method: unknown measure 'spectral' (expected one of: halfplane, random-edge, star"),
        (lambda: jaggies.discrepancy(GRID, method=3), TypeError, "method: expected a measure's name"),
        (lambda: jaggies.search("grid", 4, 5, measure="l3"), ValueError, "method: unknown measure 'l3'"),
        (lambda: jaggies.halfplane(GRID, workers=0), ValueError, "workers: 0 is not -1"),
        (lambda: jaggies.halfplane(GRID, workers=-2), ValueError, "workers: -2 is not -1"),
        (lambda: jaggies.halfplane(GRID, workers=10**6), ValueError, "workers: 1000000 is too many"),
        (lambda: jaggies.halfplane(GRID, workers=1.5), TypeError, "workers: expected an integer"),
        (lambda: jaggies.sample("squares", 4), ValueError, "kind: unknown pattern 'squares'"),
        (lambda: jaggies.sample("grid", 0), ValueError, "n"),
        (lambda: jaggies.sample("grid", -3), ValueError, "n: must not be negative"),
        (lambda: jaggies.sample("grid", 2.5), TypeError, "n: expected an integer"),
        (lambda: jaggies.sample("grid", 4, seed=1.5), TypeError, "seed: expected an integer"),
        (lambda: jaggies.sample("grid", 4, seed=1, rng=2), ValueError, "give one of them"),
        (lambda: jaggies.search("grid", 4, 0), ValueError, "candidates: at least one candidate"),
        (lambda: jaggies.optimize(4, kind="grid", evaluations=0), ValueError, "evaluations: at least one evaluation"),
        (lambda: jaggies.optimize(4, evaluations=10), ValueError, "give a start"),
        (lambda: jaggies.optimize(5, start=GRID, evaluations=10), ValueError, "n: the start has 4 points, not 5"),
        (lambda: jaggies.optimize(start=[[2.0, 0.5]], evaluations=10), ValueError, "start: point 1: x = 2 is outside"),
        (lambda: jaggies.halfplane(GRID, progress="yes"), TypeError, "progress: expected True, False or a callable"),
        (lambda: jaggies.strata(0), ValueError, "n"),
    ],
)
def test_bad_arguments_raise_clear_errors(call, error, message):
    with pytest.raises(error) as raised:
        call()
    assert message in str(raised.value)


def test_array_likes_give_the_same_value():
    base = jaggies.sample("jittered", 64, seed=11)
    expected = jaggies.halfplane(base).to_dict()["witness"]
    wide = np.zeros((64, 4))
    wide[:, ::2] = base
    variants = {
        "list": base.tolist(),
        "tuple": tuple(map(tuple, base.tolist())),
        "fortran": np.asfortranarray(base),
        "strided rows": np.repeat(base, 2, axis=0)[::2],
        "strided columns": wide[:, ::2],
        "read-only": np.frombuffer(base.tobytes(), dtype=np.float64).reshape(64, 2),
        "big-endian": base.astype(">f8"),
        "matrix-like subclass": base.view(type("Sub", (np.ndarray,), {})),
    }
    assert not variants["read-only"].flags.writeable
    for name, v in variants.items():
        assert jaggies.halfplane(v).to_dict()["witness"] == expected, name
    # float32 and integers convert as numpy converts them.
    f32 = base.astype(np.float32)
    assert jaggies.discrepancy(f32) == jaggies.discrepancy(f32.astype(np.float64))
    assert jaggies.discrepancy(np.array([[0, 1], [1, 0]])) == jaggies.discrepancy([[0.0, 1.0], [1.0, 0.0]])


def test_input_is_not_modified_and_negative_zero_is_zero():
    points = np.array([[-0.0, 0.5], [0.5, -0.0], [1.0, 1.0]])
    before = points.copy()
    assert jaggies.discrepancy(points) == jaggies.discrepancy(np.abs(points))
    assert jaggies.Evaluator()(points) == jaggies.discrepancy(np.abs(points))
    assert np.array_equal(points.view(np.uint64), before.view(np.uint64))


@pytest.mark.parametrize("watched", [False, True])
def test_a_panic_becomes_an_internal_error(watched):
    with pytest.raises(jaggies.InternalError, match="internal error in the Jaggies library.*deliberate panic"):
        jaggies._jaggies._panic_for_tests(watched)
    # The interpreter and the library still work.
    assert jaggies.discrepancy([[0.5, 0.5]]) == 0.5
    assert issubclass(jaggies.InternalError, RuntimeError)
