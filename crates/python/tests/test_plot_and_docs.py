"""The figure, the README's Python example, and the type stubs."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import jaggies
from support import ROOT


def _shoelace(polygon):
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def test_plot_shades_the_worst_half_plane(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    from matplotlib.collections import PathCollection
    from matplotlib.patches import Polygon

    points = jaggies.sample("jittered", 16, seed=4)
    result = jaggies.halfplane(points)
    ax = jaggies.plot(points, strata=True)
    shaded = [p for p in ax.patches if isinstance(p, Polygon)]
    assert len(shaded) == 1
    # The shaded region is the witness within the pixel: its area is the witness's.
    assert _shoelace(shaded[0].get_xy()) == pytest.approx(result.witness.area, abs=1e-12)
    dots = [c for c in ax.collections if isinstance(c, PathCollection)]
    assert sum(len(c.get_offsets()) for c in dots) == 16
    inside = dots[0].get_offsets()
    assert len(inside) == result.witness.count and all(result.witness.contains(x, y) for x, y in inside)
    assert f"{result.value:.6g}" in ax.get_title()
    rows, columns = jaggies.strata(16)
    assert sum(len(c.get_segments()) for c in ax.collections if not isinstance(c, PathCollection)) == rows - 1 + columns - 1
    out = tmp_path / "pattern.png"
    ax.figure.savefig(out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="outside the pixel"):
        jaggies.plot([[0.5, 3.0]])


def test_readme_python_example_runs():
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Python", 1)[1]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert blocks, "the README's Python section has an example"
    namespace = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    install = re.findall(r"```sh\n(.*?)```", section, flags=re.S)[0]
    assert "pip install ./crates/python" in install


def test_stubs_match_the_extension():
    pytest.importorskip("mypy")
    done = subprocess.run([sys.executable, "-m", "mypy.stubtest", "jaggies._jaggies", "--ignore-missing-stub"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_typed_use_checks_with_mypy(tmp_path):
    pytest.importorskip("mypy")
    use = tmp_path / "use.py"
    use.write_text(
        "import jaggies\n"
        "import numpy as np\n"
        "points: np.ndarray = jaggies.sample('sobol', 64, seed=1)\n"
        "value: float = jaggies.discrepancy(points)\n"
        "r = jaggies.halfplane(points, algorithm='arrangement')\n"
        "w = r.witness\n"
        "assert isinstance(w, jaggies.Witness)\n"
        "count: int = w.count\n"
        "best, found = jaggies.search('jittered', 16, 10)\n"
        "wrong: str = jaggies.discrepancy(points)\n"
    )
    done = subprocess.run([sys.executable, "-m", "mypy", "--strict", str(use)], capture_output=True, text=True, cwd=tmp_path)
    # The package is typed (py.typed): the one wrong line, and only it, is reported.
    assert "use.py:10: error: Incompatible types in assignment" in done.stdout, done.stdout
    assert done.stdout.count("error:") == 1, done.stdout
