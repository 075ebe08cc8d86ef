"""Jaggies: the exact half-plane discrepancy of supersampling patterns.

The pixel is the unit square; a sample is an ``(n, 2)`` array of points in ``[0, 1]``, as in
``scipy.stats.qmc``. :func:`discrepancy` gives the half-plane discrepancy: over every straight
edge through the pixel, the largest gap between the area its half-plane covers and the fraction
of samples it holds. The value is exact, correctly rounded to the nearest double, and equal bit
for bit to what the ``jaggies`` command line prints.

>>> import jaggies
>>> points = jaggies.sample("hammersley", 16)
>>> jaggies.discrepancy(points)
0.185546875
>>> jaggies.halfplane(points).exact
Fraction(95, 512)

The compiled core is the Rust library ``jaggies``; this package converts arguments (``seed`` and
``rng``, ``workers``, ``progress``) and calls it. :mod:`jaggies.qmc` has ``scipy.stats.qmc``
engines for every pattern; :func:`plot` draws a pattern with its worst half-plane.
"""

from __future__ import annotations

import json
import numbers
import sys
from typing import Any, Callable, Optional, Tuple, Union

import numpy as np

from . import _jaggies
from ._jaggies import Evaluator, InternalError, Result, Spectrum, StarWitness, Witness, __version__

__all__ = [
    "Evaluator",
    "InternalError",
    "Result",
    "Witness",
    "__version__",
    "algorithms",
    "atlas_sizes",
    "best",
    "Spectrum",
    "StarWitness",
    "discrepancy",
    "gradient",
    "halfplane",
    "measure",
    "merge",
    "partial",
    "centres",
    "kinds",
    "measures",
    "optimize",
    "progressive",
    "plot",
    "pool",
    "sample",
    "search",
    "spectrum",
    "strata",
]

#: A seed: an integer (any, negative ones too: -1 is 2**64 - 1, as on the command line), or a
#: ``numpy.random.Generator`` a seed is drawn from.
SeedLike = Union[int, np.integer, np.random.Generator]
#: ``True`` for a progress bar (tqdm when installed), or a callable receiving units done.
ProgressLike = Union[bool, Callable[[int], Any], None]

#: scipy.stats.qmc.discrepancy's method names, which are accepted too.
_SCIPY_NAMES = {"CD": "cd", "WD": "wd", "MD": "md", "L2-star": "l2-star"}


def measures() -> list[str]:
    """The measures :func:`discrepancy` and :func:`measure` compute, by the names ``method`` takes
    (scipy's ``"CD"``, ``"WD"``, ``"MD"`` and ``"L2-star"`` are accepted too).

    ``halfplane`` and ``star`` are exact (correctly rounded, with a witness); ``random-edge`` is
    the RMS error over random edges, and ``l2-star``, ``cd``, ``wd``, ``md`` are exactly
    ``scipy.stats.qmc.discrepancy``'s, ``cd``, ``wd`` and ``md`` squared as scipy returns them.

    >>> jaggies.measures()
    ['halfplane', 'random-edge', 'star', 'l2-star', 'cd', 'wd', 'md']
    """
    return _jaggies.measures()


def _method(method: str, name: str = "method") -> str:
    if not isinstance(method, str):
        raise TypeError(f"{name}: expected a measure's name, got {type(method).__name__}")
    return _SCIPY_NAMES.get(method, method)


def kinds() -> list[str]:
    """The pattern generators, by the names :func:`sample` and the command line take.

    >>> "jittered" in jaggies.kinds()
    True
    """
    return _jaggies.kinds()


def algorithms() -> list[str]:
    """The exact algorithms of :func:`halfplane`; all give the same result, bit for bit.

    >>> jaggies.algorithms()
    ['brute', 'angular', 'arrangement', 'sweep']
    """
    return _jaggies.algorithms()


def strata(n: int) -> Tuple[int, int]:
    """The ``(rows, columns)`` the stratified patterns lay ``n`` points out in: the most square.

    >>> jaggies.strata(12)
    (3, 4)
    """
    return _jaggies.strata(_count("n", n))


def _seed(seed: Optional[SeedLike], rng: Optional[SeedLike] = None, default: int = 0) -> int:
    """A 64-bit seed from a ``seed``/``rng`` argument (an int or a numpy Generator)."""
    if seed is not None and rng is not None:
        raise ValueError("seed and rng: give one of them, not both")
    value = rng if rng is not None else seed
    if value is None:
        return default
    if isinstance(value, np.random.Generator):
        return int(value.integers(0, 2**64, dtype=np.uint64))
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"seed: expected an integer or a numpy.random.Generator, got {type(value).__name__}")
    return int(value) % 2**64


def _count(name: str, value: Any) -> int:
    """A non-negative integer argument, or a clear error."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: expected an integer, got {type(value).__name__}")
    if value < 0:
        raise ValueError(f"{name}: must not be negative, got {value}")
    return int(value)


def _workers(workers: Optional[int]) -> Optional[int]:
    if workers is None:
        return None
    if isinstance(workers, (bool, np.bool_)) or not isinstance(workers, numbers.Integral):
        raise TypeError(f"workers: expected an integer, got {type(workers).__name__}")
    return int(workers)


def _progress(progress: ProgressLike, total: int, what: str) -> Tuple[Optional[Callable[[int], Any]], Callable[[], None]]:
    """A callable receiving units done, and one closing the bar."""
    if progress is None or progress is False:
        return None, lambda: None
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            return _TextBar(total, what), lambda: print(file=sys.stderr)
        bar = tqdm(total=total, desc=what, unit="")
        return bar.update, bar.close
    if callable(progress):
        return progress, lambda: None
    raise TypeError(f"progress: expected True, False or a callable, got {type(progress).__name__}")


class _TextBar:
    """A progress line on stderr, for when tqdm is not installed."""

    def __init__(self, total: int, what: str) -> None:
        self.total, self.done, self.what = max(total, 1), 0, what

    def __call__(self, units: int) -> None:
        self.done += units
        print(f"\r{self.what}: {100 * self.done // self.total}%", end="", file=sys.stderr, flush=True)


def halfplane(
    sample: Any,
    *,
    algorithm: str = "angular",
    workers: Optional[int] = -1,
    memory_limit: Optional[int] = None,
    progress: ProgressLike = False,
) -> Result:
    """The exact half-plane discrepancy of a sample, with a half-plane attaining it.

    Parameters
    ----------
    sample : array_like, shape (n, 2)
        The points, every coordinate in ``[0, 1]``; duplicates count with multiplicity.
    algorithm : {"angular", "arrangement", "sweep", "brute"}
        ``angular`` (O(n² log n) time, O(n) memory, on all workers), ``arrangement`` (O(n²) time
        and memory; past ``memory_limit`` its levels come from the sweep), ``sweep`` (a
        topological sweep of the same arrangement: O(n²) time, O(n) memory, one thread) or
        ``brute`` (O(n³), the oracle). All give the same result, bit for bit.
    workers : int, optional
        Threads: -1 (the default) for all cores. The result never depends on it.
    memory_limit : int, optional
        Bytes the arrangement's DCEL may use (default 4 GiB, and no more than is free); past it,
        ``arrangement`` sweeps instead.
    progress : bool or callable, optional
        ``True`` shows a progress bar (tqdm if installed); a callable receives units done.

    Returns
    -------
    Result
        ``.value`` (the exact value, correctly rounded), ``.exact`` (a ``Fraction``), ``.n``,
        ``.algorithm``, ``.seconds`` and ``.witness``; ``.to_dict()`` gives the command line's
        JSON keys.

    Raises
    ------
    ValueError
        A sample that is not an ``(n, 2)`` array of finite numbers in ``[0, 1]``, or empty; an
        unknown algorithm.

    Examples
    --------
    The 2 × 2 grid: the first worst half-plane (in the documented order) is the closed one
    below its anti-diagonal, holding 3 of the 4 points in half the pixel.

    >>> r = jaggies.halfplane([[0.25, 0.25], [0.25, 0.75], [0.75, 0.25], [0.75, 0.75]])
    >>> r.value, r.exact, r.witness.count, r.witness.closed
    (0.25, Fraction(1, 4), 3, True)
    >>> r.witness.through
    array([[0.25, 0.75],
           [0.75, 0.25]])
    """
    bar, close = _progress(progress, _rows(sample), f"{algorithm}")
    try:
        return _jaggies.halfplane(sample, algorithm, _workers(workers), memory_limit, bar)
    finally:
        close()


def _rows(sample: Any) -> int:
    shape = getattr(sample, "shape", None)
    if shape:
        return int(shape[0])
    try:
        return len(sample)
    except TypeError:
        return 0


def measure(
    sample: Any, *, method: str = "halfplane", workers: Optional[int] = -1, progress: ProgressLike = False
) -> Result:
    """A measure of a sample, as a :class:`Result` (see :func:`measures` for the names).

    The result's ``.value`` is the number; for ``halfplane`` and ``star`` ``.exact`` is the exact
    ``Fraction`` and ``.witness`` what attains it (a half-plane, a box); ``.to_dict()`` is
    ``jaggies discrepancy --measure METHOD --json``.

    Examples
    --------
    >>> r = jaggies.measure(jaggies.sample("grid", 16), method="star")
    >>> r.exact, r.witness.corner, r.witness.closed
    (Fraction(15, 64), (0.875, 0.875), True)
    """
    method = _method(method)
    bar, close = _progress(progress, _rows(sample), method)
    try:
        return _jaggies.measure(sample, method, _workers(workers), bar)
    finally:
        close()


def discrepancy(sample: Any, *, method: str = "halfplane", workers: Optional[int] = -1) -> float:
    """A discrepancy of a sample, by the name of the measure (see :func:`measures`).

    Parameters
    ----------
    sample : array_like, shape (n, 2)
        The points, every coordinate in ``[0, 1]``.
    method : str
        ``"halfplane"`` (the default: the exact half-plane discrepancy, correctly rounded),
        ``"random-edge"``, ``"star"`` (exact), or scipy's ``"l2-star"``, ``"cd"``, ``"wd"``,
        ``"md"`` (also as ``"L2-star"``, ``"CD"``, ...), equal to ``scipy.stats.qmc.discrepancy``.
    workers : int, optional
        Threads: -1 (the default) for all cores. The value never depends on it.

    Examples
    --------
    >>> jaggies.discrepancy([[0.1, 0.6], [0.8, 0.6]])
    0.6
    >>> points = jaggies.sample("hammersley", 16)
    >>> from scipy.stats import qmc
    >>> jaggies.discrepancy(points, method="CD") == qmc.discrepancy(points, method="CD")
    True
    """
    method = _method(method)
    if method == "halfplane":
        return halfplane(sample, workers=workers).value
    return measure(sample, method=method, workers=workers).value


def gradient(sample: Any, *, method: str = "random-edge", workers: Optional[int] = -1) -> Tuple[float, np.ndarray]:
    """A smooth measure's value and its gradient with respect to every point, an ``(n, 2)`` array
    (``random-edge``, ``l2-star``, ``cd``, ``wd``, ``md``): for optimisers of one's own.

    >>> value, g = jaggies.gradient([[0.3, 0.4], [0.7, 0.6]], method="cd")
    >>> g.shape
    (2, 2)
    """
    return _jaggies.gradient(sample, _method(method), _workers(workers))


def sample(kind: str, n: int, *, seed: Optional[SeedLike] = None, rng: Optional[SeedLike] = None) -> np.ndarray:
    """``n`` points of a pattern, as an ``(n, 2)`` float64 array; the same as ``jaggies sample``.

    Parameters
    ----------
    kind : str
        One of :func:`kinds`.
    n : int
        Number of points.
    seed, rng : int or numpy.random.Generator, optional
        The seed (default 0, as on the command line); the deterministic kinds ignore it.

    Examples
    --------
    >>> jaggies.sample("grid", 4)
    array([[0.25, 0.25],
           [0.75, 0.25],
           [0.25, 0.75],
           [0.75, 0.75]])
    """
    return _jaggies.sample(kind, _count("n", n), _seed(seed, rng))


def search(
    kind: str,
    n: int,
    candidates: int,
    *,
    seed: Optional[SeedLike] = None,
    rng: Optional[SeedLike] = None,
    workers: Optional[int] = -1,
    progress: ProgressLike = False,
    measure: str = "halfplane",
) -> Tuple[np.ndarray, Result]:
    """The best of ``candidates`` sets of ``kind``, by exact discrepancy (or another ``measure``);
    as ``jaggies search``.

    Returns ``(points, result)``; ``result.evaluations`` is ``candidates``. The same seed gives
    the same set whatever ``workers`` is.

    Examples
    --------
    >>> points, result = jaggies.search("jittered", 16, 100, seed=1)
    >>> points.shape, result.evaluations
    ((16, 2), 100)
    >>> result.value < jaggies.discrepancy(jaggies.sample("jittered", 16, seed=1))
    True
    """
    candidates = _count("candidates", candidates)
    bar, close = _progress(progress, candidates, f"best of {candidates}")
    try:
        return _jaggies.search(kind, _count("n", n), candidates, _seed(seed, rng), _workers(workers), bar, _method(measure))
    finally:
        close()


def optimize(
    n: Optional[int] = None,
    *,
    start: Any = None,
    kind: Optional[str] = None,
    evaluations: int,
    seed: Optional[SeedLike] = None,
    rng: Optional[SeedLike] = None,
    workers: Optional[int] = -1,
    progress: ProgressLike = False,
    measure: str = "halfplane",
    symmetry: str = "auto",
    refinement: int = 200,
) -> Tuple[np.ndarray, Result]:
    """Improves a set on a measure; as ``jaggies optimize``: simulated annealing for the exact
    ones (``halfplane``, ``star``), gradient descent for the smooth ones.

    Start from ``start`` (an ``(n, 2)`` array) or from ``sample(kind, n, seed=seed)``; spend
    ``evaluations`` evaluations. Returns ``(points, result)``. ``symmetry`` is the rotation the
    half-plane annealing keeps: ``"auto"`` (a portfolio of quarter-turn, half-turn and free
    chains, the strongest), ``"none"`` (the plain annealing), ``"half-turn"``,
    ``"quarter-turn"``. ``refinement`` is the most evaluations, after the annealing and on top
    of ``evaluations``, of the minimax refinement of the best half-plane set (0 for none).

    Examples
    --------
    >>> points, result = jaggies.optimize(12, kind="random", evaluations=400, seed=7)
    >>> result.value < jaggies.discrepancy(jaggies.sample("random", 12, seed=7))
    True
    """
    seed = _seed(seed, rng)
    if (start is None) == (kind is None):
        raise ValueError("start, kind: give a start, start=POINTS or kind=KIND (and n), and not both")
    if start is None:
        if n is None:
            raise ValueError("n: the number of points is needed with kind")
        start = _jaggies.sample(kind, _count("n", n), seed)
    elif n is not None and _rows(start) != n:
        raise ValueError(f"n: the start has {_rows(start)} points, not {n}")
    evaluations = _count("evaluations", evaluations)
    refinement = _count("refinement", refinement)
    measure = _method(measure)
    most = evaluations + (refinement if measure == "halfplane" else 0)
    bar, close = _progress(progress, most, f"optimising ({evaluations} evaluations)")
    try:
        return _jaggies.optimize(
            start, evaluations, seed, _workers(workers), bar, measure, symmetry, refinement
        )
    finally:
        close()


def atlas_sizes(measure: str = "halfplane", *, pools: bool = False) -> list[int]:
    """The sizes the atlas built into the package has an entry (with ``pools=True``: a pool)
    for under ``measure`` (``"halfplane"``, ``"random-edge"``, ``"star"``), ascending.

    Examples
    --------
    >>> jaggies.atlas_sizes()[-7:]
    [64, 81, 100, 128, 144, 196, 256]
    >>> jaggies.atlas_sizes(pools=True)[-1]
    64
    """
    return list(_jaggies.atlas_sizes(_method(measure, "measure"), bool(pools)))


def best(n: int, *, measure: str = "halfplane") -> Tuple[np.ndarray, Result]:
    """The best known set of ``n`` points under ``measure``, from the atlas built into the
    package (``jaggies best -n N``): ``(points, result)``.

    The points are the entry's, bit for bit, as the command line prints them; the result is a
    fresh exact evaluation of them, which must equal the value the entry claims (a mismatch
    raises ``InternalError``). :func:`atlas_sizes` lists the sizes; any other raises
    ``ValueError``.

    Examples
    --------
    >>> points, result = jaggies.best(16)
    >>> points.shape, result.value == jaggies.discrepancy(points)
    ((16, 2), True)
    """
    points, result = _jaggies.best(_count("n", n), _method(measure, "measure"))
    return points, result


def pool(n: int, *, measure: str = "halfplane") -> np.ndarray:
    """The atlas's pool of ``n`` points under ``measure``: a ``(k, n, 2)`` array of ``k``
    distinct sets, each within 5% of :func:`best`'s value, to give each pixel a different set
    (``jaggies render --per-pixel pool``). The half-plane pools cover ``n`` up to 64, with at
    least 16 sets each; other sizes raise ``ValueError``.

    Examples
    --------
    >>> sets = jaggies.pool(16)
    >>> sets.shape[1:], sets.shape[0] >= 16
    ((16, 2), True)
    """
    return _jaggies.pool(_count("n", n), _method(measure, "measure"))


def progressive(
    references: Any,
    *,
    candidates: int = 32,
    moves: int = 20000,
    seed: Optional[SeedLike] = None,
    rng: Optional[SeedLike] = None,
    progress: ProgressLike = False,
) -> Tuple[np.ndarray, np.ndarray]:
    """A progressive sequence; as ``jaggies atlas progressive``: one ordering of
    ``len(references)`` points whose every prefix of ``k`` points has a low half-plane
    discrepancy, measured against ``references[k - 1]``. An integer ``N`` takes the atlas's
    values at sizes 1 to ``N`` (``jaggies.best(k)``), as ``jaggies atlas progressive -n N`` does.

    Grown one point at a time (the best of ``candidates`` uniform points, polished), then
    ``moves`` single-point moves anneal the worst prefix's ratio to its reference. Returns
    ``(points, prefix_values)``: the ``(n, 2)`` points in order and the exact discrepancy of
    each prefix, correctly rounded. The same seed gives the command line's sequence, bit for bit.

    Examples
    --------
    >>> points, values = jaggies.progressive([0.5, 0.5, 0.34, 0.25], moves=200, seed=1)
    >>> points.shape, bool(values[3] == jaggies.discrepancy(points))
    ((4, 2), True)
    >>> atlas = [jaggies.best(k)[1].value for k in range(1, 5)]
    >>> bool(np.array_equal(jaggies.progressive(4, seed=1)[0], jaggies.progressive(atlas, seed=1)[0]))
    True
    """
    seed = _seed(seed, rng)
    if isinstance(references, numbers.Integral) and not isinstance(references, (bool, np.bool_)):
        references = _jaggies.progressive_references(_count("references", references))
    refs = np.asarray(references, dtype=np.float64)
    if refs.ndim != 1:
        raise ValueError(f"references: expected one value per size, got an array of shape {refs.shape}")
    candidates = _count("candidates", candidates)
    moves = _count("moves", moves)
    bar, close = _progress(progress, len(refs) + moves, f"a progressive sequence of {len(refs)} points")
    try:
        points, values = _jaggies.progressive([float(r) for r in refs], candidates, moves, seed, bar)
    finally:
        close()
    return points, np.asarray(values, dtype=np.float64)


def spectrum(
    sample: Any = None,
    *,
    kind: Optional[str] = None,
    n: Optional[int] = None,
    realisations: int = 1,
    radius: Optional[int] = None,
    seed: Optional[SeedLike] = None,
    rng: Optional[SeedLike] = None,
    progress: ProgressLike = False,
) -> Spectrum:
    """The power spectrum of a sample, or of ``realisations`` sets of ``kind`` averaged; as
    ``jaggies spectrum``.

    ``P(k) = |Σ_j exp(−2πi k·p_j)|² / n`` on the integer frequencies ``|k_x|, |k_y| ≤ radius``
    (default ``4⌈√n⌉``, at least 16); ``.power`` is the ``(2R + 1, 2R + 1)`` periodogram (row
    ``k_y + R``, column ``k_x + R``), ``.radial`` its average over the rings ``ρ ≤ |k| < ρ + 1``
    and ``.anisotropy`` their variance over the squared mean. Realisation ``r`` of a kind is drawn
    with the seed of search candidate ``r``.

    Examples
    --------
    >>> s = jaggies.spectrum(kind="jittered", n=64, realisations=8, radius=16, seed=1)
    >>> s.power.shape, s.radial.shape
    ((33, 33), (16,))
    >>> bool(s.radial[1] < 0.5 < s.radial[15])   # blue noise: little power at low frequencies
    True
    """
    if realisations != 1 or kind is not None:
        realisations = _count("realisations", realisations)
    bar, close = _progress(progress, realisations, "spectrum")
    try:
        return _jaggies.spectrum(
            sample,
            kind,
            None if n is None else _count("n", n),
            realisations,
            None if radius is None else _count("radius", radius),
            _seed(seed, rng),
            bar,
        )
    finally:
        close()


def partial(sample: Any, start: int, end: int, *, workers: Optional[int] = -1) -> dict:
    """The angular sweep of centres ``start..end`` only (the distinct points in lexicographic
    order; :func:`centres` counts them): a dict, the JSON of ``jaggies discrepancy --centres
    start..end --partial``. :func:`merge` combines partials into the exact result.

    >>> points = jaggies.sample("random", 100, seed=1)
    >>> parts = [jaggies.partial(points, 0, 40), jaggies.partial(points, 40, jaggies.centres(points))]
    >>> jaggies.merge(points, parts).value == jaggies.discrepancy(points)
    True
    """
    return json.loads(_jaggies.partial(sample, _count("start", start), _count("end", end), _workers(workers), None))


def centres(sample: Any) -> int:
    """The number of centres of ``sample`` (its distinct points), the range :func:`partial` splits."""
    return _jaggies.centres(sample)


def merge(sample: Any, partials: Any) -> Result:
    """The exact half-plane discrepancy from partials covering every centre once, in any order:
    the same result, bit for bit, as :func:`halfplane`. Partials of another set, overlapping or
    missing ranges are refused (``ValueError``)."""
    texts = [p if isinstance(p, str) else json.dumps(p) for p in partials]
    return _jaggies.merge(sample, texts)


def plot(sample: Any, ax: Any = None, *, witness: bool = True, strata: bool = False) -> Any:
    """Draws a pattern in the pixel with its worst half-plane shaded (needs matplotlib).

    Parameters
    ----------
    sample : array_like, shape (n, 2)
        The points.
    ax : matplotlib Axes, optional
        Where to draw; a new figure's axes by default.
    witness : bool
        Shade the half-plane attaining the discrepancy and give the value in the title.
    strata : bool
        Draw the strata of the stratified patterns (:func:`strata`).

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ._plot import plot as _plot

    return _plot(sample, ax, witness=witness, strata=strata)
