"""The pattern figure: the points in the pixel, the worst half-plane shaded (as ``jaggies plot``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _jaggies


def plot(sample: Any, ax: Any = None, *, witness: bool = True, strata: bool = False) -> Any:
    try:
        import matplotlib.pyplot as plt
        from matplotlib.patches import Polygon, Rectangle
    except ImportError as e:  # matplotlib is an optional dependency
        raise ImportError("jaggies.plot needs matplotlib: pip install matplotlib") from e
    points = np.asarray(sample, dtype=np.float64)
    # The same checks and messages as every other call (ValueError for a bad sample).
    result = _jaggies.halfplane(points, "angular", None, None, None)
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 5.4))
    n = result.n
    ax.add_patch(Rectangle((0, 0), 1, 1, facecolor="#fafafa", edgecolor="none", zorder=0))
    if strata:
        rows, columns = _jaggies.strata(n)
        ax.vlines(np.arange(1, columns) / columns, 0, 1, colors="#c8c8c8", linewidth=0.8, zorder=1)
        ax.hlines(np.arange(1, rows) / rows, 0, 1, colors="#c8c8c8", linewidth=0.8, zorder=1)
    inside = np.ones(n, dtype=bool)
    if witness:
        w = result.witness
        excess = w.count / n > w.area
        colour = "#d95f02" if excess else "#1b9e77"
        ax.add_patch(Polygon(w.polygon(), closed=True, facecolor=colour, alpha=0.28, edgecolor="none", zorder=2))
        chord = w.chord()
        if chord is not None:
            ax.plot(chord[:, 0], chord[:, 1], color=colour, linewidth=1.5, linestyle="--", zorder=3)
        inside = np.array([w.contains(x, y) for x, y in points])
        kind = "closed" if w.closed else "open"
        ax.set_title(
            f"half-plane discrepancy {result.value:.6g}\n"
            f"worst {kind} half-plane: {w.count} of {n} points, area {w.area:.5g}",
            fontsize=10,
        )
    radius = float(np.clip(4.5 * (16 / n) ** 0.25, 1.0, 4.5))
    size = (2 * radius) ** 2
    ax.scatter(points[inside, 0], points[inside, 1], s=size, color="#2b2b2b", zorder=4, linewidths=0)
    ax.scatter(points[~inside, 0], points[~inside, 1], s=size, color="#3a6fb0", zorder=4, linewidths=0)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    for spine in ax.spines.values():
        spine.set_color("#3c3c3c")
    return ax
