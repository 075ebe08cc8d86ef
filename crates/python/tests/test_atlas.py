"""The atlas in numpy: `jaggies atlas export --format npy` loads with numpy.load, and each of its
sets, evaluated by the Python package, has the value the atlas's file claims."""

from fractions import Fraction

import numpy as np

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
