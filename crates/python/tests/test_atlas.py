"""The atlas in numpy: `jaggies atlas export --format npy` loads with numpy.load, and each of its
sets, evaluated by the Python package, has the value the atlas's file claims; a progressive
sequence from Python is the command line's, bit for bit."""

from fractions import Fraction

import numpy as np
import pytest

import jaggies
from support import ROOT, run_cli


def header(text, key):
    prefix = f"# {key}: "
    return next(line[len(prefix):] for line in text.splitlines() if line.startswith(prefix))


def test_the_npy_export_loads_in_numpy_with_the_atlas_values(cli, tmp_path):
    out = tmp_path / "atlas.npy"
    code, _, err = run_cli(cli, "atlas", "export", "--format", "npy", "--out", str(out))
    assert code == 0, err
    table = np.load(out)
    assert table.dtype == np.float64 and table.shape[1] == 3
    sizes = sorted(set(table[:, 0].astype(int)))
    assert sizes == list(range(1, 65)) + [81, 100, 128, 144, 196, 256]
    for n in sizes:
        points = table[table[:, 0] == n, 1:]
        assert points.shape == (n, 2)
        text = (ROOT / "atlas" / "halfplane" / f"n{n:03d}.txt").read_text()
        result = jaggies.halfplane(points)
        assert repr(result.value) == header(text, "value"), n
        assert result.exact == Fraction(header(text, "exact")), n


def test_npy_needs_a_file(cli):
    code, _, err = run_cli(cli, "atlas", "export", "--format", "npy")
    assert code == 2 and "give --out FILE.npy" in err


def _progressive_file(text):
    """The references, prefix values and points of a `jaggies atlas progressive` file."""
    references, values, points = [], [], []
    for line in text.splitlines():
        if line.startswith("# prefix ") and not line.startswith("# prefix k"):
            value, rest = line.split(": ", 1)[1].split(" (", 1)
            values.append(float(value))
            references.append(float(rest.split(", ", 1)[0]))
        elif line and not line.startswith("#"):
            points.append([float(c) for c in line.split()])
    return references, values, points


def test_progressive_equals_the_command_line_bit_for_bit(cli):
    code, out, err = run_cli(cli, "atlas", "progressive", "-n", "11", "--moves", "300", "--seed", "3")
    assert code == 0, err
    references, values, points = _progressive_file(out)
    assert len(references) == len(values) == len(points) == 11
    ours, our_values = jaggies.progressive(references, moves=300, seed=3)
    assert ours.tolist() == points
    assert our_values.tolist() == values
    # The references the command line took are the package's atlas values at 1..11.
    assert references == [jaggies.best(k)[1].value for k in range(1, 12)]
    by_size, by_size_values = jaggies.progressive(11, moves=300, seed=3)
    assert by_size.tolist() == points and by_size_values.tolist() == values
    # Each prefix value is the exact discrepancy of the prefix, from the brute force.
    for k in (1, 6, 11):
        assert jaggies.halfplane(ours[:k], algorithm="brute").value == our_values[k - 1]


@pytest.mark.parametrize(
    "references, error, message",
    [
        ([], ValueError, "references: at least one size"),
        ([0.5, -1.0], ValueError, "references: the reference at size 2 is -1"),
        ([[0.5, 0.5]], ValueError, "references: expected one value per size"),
        (65, ValueError, "references: a progressive sequence is measured against the atlas at every size up to n"),
        (0, ValueError, "references: a sequence has at least one point"),
        (-3, ValueError, "references: must not be negative"),
    ],
)
def test_progressive_refuses_bad_references(references, error, message):
    with pytest.raises(error) as raised:
        jaggies.progressive(references, moves=10)
    assert message in str(raised.value)


# The atlas built into the package: jaggies.best, jaggies.pool and qmc.Atlas against the command
# line's copy and the repository's files.

MEASURES = ["halfplane", "random-edge", "star"]


def _cli_points(text):
    return np.array([[float(v) for v in line.split()] for line in text.splitlines() if line and not line.startswith("#")])


@pytest.mark.parametrize("measure", MEASURES)
def test_best_is_the_command_lines_entry_at_every_size_with_its_claimed_value(cli, measure):
    sizes = jaggies.atlas_sizes(measure)
    assert sizes == list(range(1, 65)) + [81, 100, 128, 144, 196, 256]
    for n in sizes:
        code, text, err = run_cli(cli, "best", "-n", str(n), "--measure", measure)
        assert code == 0, err
        points, result = jaggies.best(n, measure=measure)
        # Bit for bit: the command line prints the shortest text that reads back as each double.
        assert points.shape == (n, 2) and np.array_equal(points, _cli_points(text)), n
        assert repr(result.value) == header(text, "value"), (measure, n)
        if measure != "random-edge":
            assert result.exact == Fraction(header(text, "exact")), (measure, n)


def test_best_half_plane_values_agree_with_the_brute_force_oracle():
    for n in [1, 2, 5, 16, 17, 33]:
        points, result = jaggies.best(n)
        assert jaggies.halfplane(points, algorithm="brute").exact == result.exact, n


def test_the_pools_are_the_repository_files_distinct_and_near_the_best():
    import json

    sizes = jaggies.atlas_sizes(pools=True)
    assert sizes == list(range(1, 65))
    for n in sizes:
        sets = jaggies.pool(n)
        stored = json.loads((ROOT / "atlas" / "pools" / "halfplane" / f"n{n:03d}.json").read_text())
        assert np.array_equal(sets, np.array([m["points"] for m in stored["members"]])), n
        assert sets.shape[0] >= 16 and sets.shape[1:] == (n, 2), n
        shapes = {tuple(sorted(map(tuple, np.round(s * 2**32).astype(np.int64).tolist()))) for s in sets}
        assert len(shapes) == len(sets), f"{n}: repeated sets"
    for n in [4, 16, 31, 64]:
        best = jaggies.best(n)[1].value
        values = [jaggies.discrepancy(s) for s in jaggies.pool(n)]
        assert min(values) >= best and max(values) <= best * 1.05, n


def test_atlas_sizes_and_pools_refuse_what_the_atlas_lacks():
    with pytest.raises(ValueError, match=r"n: the atlas has no halfplane entry of 65 points \(it has 1 to 64, 81, 100"):
        jaggies.best(65)
    with pytest.raises(ValueError, match="no halfplane pool of 81 points"):
        jaggies.pool(81)
    with pytest.raises(ValueError, match="measure: the atlas has no entry of the cd measure"):
        jaggies.best(16, measure="CD")
    with pytest.raises(ValueError, match="measure: unknown measure 'nope'"):
        jaggies.atlas_sizes("nope")
    with pytest.raises(TypeError, match="n: expected an integer"):
        jaggies.best("16")


def test_the_atlas_engine_draws_pool_members_by_seed_and_the_entry_past_the_pools():
    from jaggies import qmc

    engine = qmc.Atlas(seed=7)
    sets = jaggies.pool(16)
    draws = [engine.random(16) for _ in range(5)]
    for k, points in enumerate(draws):
        assert np.array_equal(points, sets[jaggies._jaggies.candidate_seed(7, k) % len(sets)]), k
    engine.reset()
    assert np.array_equal(engine.random(16), draws[0])
    assert np.array_equal(qmc.Atlas(pool=False, seed=7).random(16), jaggies.best(16)[0])
    assert np.array_equal(qmc.Atlas(seed=7).random(100), jaggies.best(100)[0])
    assert np.array_equal(qmc.Atlas(measure="star", pool=False).random(9), jaggies.best(9, measure="star")[0])
    with pytest.raises(ValueError, match="no halfplane entry of 65 points"):
        qmc.Atlas(seed=1).random(65)
    with pytest.raises(ValueError, match="d: the Jaggies patterns are two-dimensional"):
        qmc.Atlas(3)
    with pytest.raises(ValueError, match="measure: unknown measure"):
        qmc.Atlas(measure="nope")
    with pytest.raises(ValueError, match="measure: the atlas has no entries of the cd measure"):
        qmc.Atlas(measure="cd")
    with pytest.raises(NotImplementedError):
        qmc.Atlas(seed=1).fast_forward(3)
