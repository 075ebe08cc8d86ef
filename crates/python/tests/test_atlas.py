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
    # Each prefix value is the exact discrepancy of the prefix, from the brute force.
    for k in (1, 6, 11):
        assert jaggies.halfplane(ours[:k], algorithm="brute").value == our_values[k - 1]


@pytest.mark.parametrize(
    "references, error, message",
    [
        ([], ValueError, "references: at least one size"),
        ([0.5, -1.0], ValueError, "references: the reference at size 2 is -1"),
        ([[0.5, 0.5]], ValueError, "references: expected one value per size"),
    ],
)
def test_progressive_refuses_bad_references(references, error, message):
    with pytest.raises(error) as raised:
        jaggies.progressive(references, moves=10)
    assert message in str(raised.value)
