"""``scipy.stats.qmc`` engines for every Jaggies pattern and for optimised patterns.

Each engine is a :class:`scipy.stats.qmc.QMCEngine` with ``d = 2``, so ``engine.random(n)`` works
where scipy users already write it, and the points are Jaggies' own (``jaggies.sample``), bit for
bit. Two families:

- *Sequences* (``Random``, ``Halton``, ``HaltonScrambled``, ``Sobol``, ``SobolUnscrambled``,
  ``R2``): consecutive ``random(n)``
  calls continue one sequence, ``fast_forward(n)`` skips ``n`` points and ``reset()`` goes back to
  the start, as scipy's engines do. ``random(a)`` then ``random(b)`` gives the same points as
  ``random(a + b)``.
- *Sets* (every other kind, and :class:`BestOf` and :class:`Optimized`): a pattern of ``n`` points
  is made for ``n`` (a jittered grid, a lattice, an optimised set), so each ``random(n)`` call is a
  fresh, independent ``n``-point set (draw ``k`` uses ``candidate_seed(seed, k)``) and
  ``fast_forward`` raises ``NotImplementedError``; ``reset()`` makes the same draws again.

``seed``/``rng`` take an int or a ``numpy.random.Generator`` (as scipy's engines do); the
default, ``None``, draws fresh entropy as scipy does: pass a seed for reproducible points.

>>> from jaggies import qmc
>>> engine = qmc.Jittered(seed=3)
>>> engine.random(16).shape
(16, 2)
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

try:
    from scipy.stats import qmc as _scipy_qmc
except ImportError as e:  # scipy is an optional dependency
    raise ImportError("jaggies.qmc needs scipy (its engines subclass scipy.stats.qmc.QMCEngine): pip install scipy") from e

from . import _jaggies, _seed

__all__ = [
    "Pattern",
    "Grid",
    "Random",
    "Jittered",
    "NRooks",
    "MultiJitter",
    "Cmj",
    "Hammersley",
    "Halton",
    "HaltonScrambled",
    "Sobol",
    "SobolUnscrambled",
    "Fibonacci",
    "R2",
    "Poisson",
    "BestOf",
    "Optimized",
    "Atlas",
    "SEQUENCES",
]

#: The kinds whose first ``m`` points do not depend on ``n``: true sequences.
SEQUENCES = frozenset({"random", "halton", "halton-scrambled", "sobol", "sobol-unscrambled", "r2"})


class Pattern(_scipy_qmc.QMCEngine):
    """The pattern ``kind`` (one of ``jaggies.kinds()``) as a ``scipy.stats.qmc`` engine.

    Parameters
    ----------
    kind : str
        The pattern.
    d : int
        Must be 2: the patterns are of the pixel.
    seed, rng : int or numpy.random.Generator, optional
        The engine's seed; ``None`` draws one from fresh entropy, as scipy does.

    Examples
    --------
    >>> engine = Pattern("halton")
    >>> a = engine.random(3)
    >>> b = engine.random(2)
    >>> bool(np.array_equal(np.vstack([a, b]), jaggies.sample("halton", 5)))
    True
    """

    def __init__(self, kind: str, d: int = 2, *, seed: Any = None, rng: Any = None) -> None:
        if d != 2:
            raise ValueError(f"d: the Jaggies patterns are two-dimensional, got d = {d}")
        if kind not in self._kinds():
            raise ValueError(f"kind: unknown pattern '{kind}' (expected one of: {', '.join(_jaggies.kinds())})")
        if seed is not None and rng is not None:
            raise ValueError("seed and rng: give one of them, not both")
        given = rng if rng is not None else seed
        if given is None:
            given = np.random.default_rng()
        self.kind = kind
        self.seed_ = _seed(given)
        self._draws = 0
        super().__init__(d=2, rng=np.random.default_rng(self.seed_) if _takes_rng() else None, **_seed_kwargs(self.seed_))

    @staticmethod
    def _kinds() -> list[str]:
        return _jaggies.kinds()

    @property
    def is_sequence(self) -> bool:
        """Whether consecutive draws continue one sequence (else each draw is a fresh set)."""
        return self.kind in SEQUENCES

    def _make(self, n: int, seed: int) -> np.ndarray:
        return _jaggies.sample(self.kind, n, seed)

    def _random(self, n: int = 1, *, workers: int = 1) -> np.ndarray:
        if n == 0:
            return np.empty((0, 2))
        if self.is_sequence:
            return _jaggies.sample(self.kind, self.num_generated + n, self.seed_)[self.num_generated :]
        points = self._make(n, _jaggies.candidate_seed(self.seed_, self._draws))
        self._draws += 1
        return points

    def reset(self) -> "Pattern":
        """Back to the engine's first draw."""
        super().reset()
        self._draws = 0
        return self

    def fast_forward(self, n: int) -> "Pattern":
        """Skips ``n`` points of a sequence; sets have no order to skip in."""
        if not self.is_sequence:
            raise NotImplementedError(
                f"fast_forward: '{self.kind}' makes sets, not a sequence: each random(n) is a fresh "
                f"n-point set, so there are no points to skip"
            )
        self.num_generated += n
        return self

    def __repr__(self) -> str:
        return f"{type(self).__name__}(kind='{self.kind}', seed={self.seed_})"


def _takes_rng() -> bool:
    import inspect

    return "rng" in inspect.signature(_scipy_qmc.QMCEngine.__init__).parameters


def _seed_kwargs(seed: int) -> dict:
    """scipy before 1.15 takes ``seed`` instead of ``rng``."""
    return {} if _takes_rng() else {"seed": np.random.default_rng(seed)}


def _kind_engine(kind: str, name: str) -> type:
    def __init__(self: Pattern, d: int = 2, *, seed: Any = None, rng: Any = None) -> None:
        Pattern.__init__(self, kind, d, seed=seed, rng=rng)

    doc = f"The '{kind}' pattern as a ``scipy.stats.qmc`` engine (see :class:`Pattern`)."
    return type(name, (Pattern,), {"__init__": __init__, "__doc__": doc, "__module__": __name__})


Grid = _kind_engine("grid", "Grid")
Random = _kind_engine("random", "Random")
Jittered = _kind_engine("jittered", "Jittered")
NRooks = _kind_engine("nrooks", "NRooks")
MultiJitter = _kind_engine("multijitter", "MultiJitter")
Cmj = _kind_engine("cmj", "Cmj")
Hammersley = _kind_engine("hammersley", "Hammersley")
Halton = _kind_engine("halton", "Halton")
HaltonScrambled = _kind_engine("halton-scrambled", "HaltonScrambled")
Sobol = _kind_engine("sobol", "Sobol")
SobolUnscrambled = _kind_engine("sobol-unscrambled", "SobolUnscrambled")
Fibonacci = _kind_engine("fibonacci", "Fibonacci")
R2 = _kind_engine("r2", "R2")
Poisson = _kind_engine("poisson", "Poisson")


class _Searched(Pattern):
    """An engine whose draws are made by a search or an optimiser on a ``measure``: always sets."""

    def __init__(self, kind: str, d: int, seed: Any, rng: Any, workers: Optional[int], measure: str) -> None:
        super().__init__(kind, d, seed=seed, rng=rng)
        self.workers, self.measure = workers, measure

    @property
    def is_sequence(self) -> bool:
        return False


class BestOf(_Searched):
    """Each draw is the best of ``candidates`` sets of ``kind``, by exact discrepancy (or another
    ``measure``).

    >>> engine = BestOf("jittered", candidates=64, seed=5)
    >>> points = engine.random(16)
    >>> bool(jaggies.discrepancy(points) <= jaggies.discrepancy(jaggies.sample("jittered", 16, seed=5)))
    True
    """

    def __init__(
        self,
        kind: str = "jittered",
        candidates: int = 256,
        d: int = 2,
        *,
        seed: Any = None,
        rng: Any = None,
        workers: Optional[int] = -1,
        measure: str = "halfplane",
    ) -> None:
        super().__init__(kind, d, seed, rng, workers, measure)
        self.candidates = candidates

    def _make(self, n: int, seed: int) -> np.ndarray:
        return _jaggies.search(self.kind, n, self.candidates, seed, self.workers, None, self.measure)[0]


class Optimized(_Searched):
    """Each draw starts from a set of ``kind`` and is optimised with ``evaluations`` evaluations
    of a ``measure`` (the exact half-plane discrepancy by default; ``jaggies.optimize``).

    >>> engine = Optimized("jittered", evaluations=300, seed=2)
    >>> engine.random(9).shape
    (9, 2)
    """

    def __init__(
        self,
        kind: str = "jittered",
        evaluations: int = 2000,
        d: int = 2,
        *,
        seed: Any = None,
        rng: Any = None,
        workers: Optional[int] = -1,
        measure: str = "halfplane",
    ) -> None:
        super().__init__(kind, d, seed, rng, workers, measure)
        self.evaluations = evaluations

    def _make(self, n: int, seed: int) -> np.ndarray:
        start = _jaggies.sample(self.kind, n, seed)
        return _jaggies.optimize(start, self.evaluations, seed, self.workers, None, self.measure)[0]


class Atlas(Pattern):
    """The atlas's best known sets (``jaggies.best``, ``jaggies.pool``) as an engine: no search,
    no optimiser, the checked sets built into the package.

    With ``pool=True`` (the default) each ``random(n)`` draw is a member of the pool of ``n``
    points, draw ``k`` taking member ``candidate_seed(seed, k) mod len(pool)``: a different
    near-best set for each pixel, as ``jaggies render --per-pixel pool`` gives. Sizes without a
    pool (past 64), and every draw with ``pool=False``, give the atlas entry itself. Sizes the
    atlas lacks raise ``ValueError`` naming the sizes it has (``jaggies.atlas_sizes()``).

    >>> engine = Atlas(pool=False)
    >>> bool(np.array_equal(engine.random(16), jaggies.best(16)[0]))
    True
    """

    def __init__(
        self, d: int = 2, *, pool: bool = True, measure: str = "halfplane", seed: Any = None, rng: Any = None
    ) -> None:
        self.measure = measure
        self.pool = bool(pool)
        self._sets: dict[int, np.ndarray] = {}
        super().__init__("atlas", d, seed=seed, rng=rng)
        # The measure is checked now, not at the first draw.
        if not _jaggies.atlas_sizes(measure, False):
            raise ValueError(f"measure: the atlas has no entries of the {measure} measure")

    @staticmethod
    def _kinds() -> list[str]:
        return ["atlas"]

    @property
    def is_sequence(self) -> bool:
        return False

    def _make(self, n: int, seed: int) -> np.ndarray:
        if n not in self._sets:
            has_pool = self.pool and n in _jaggies.atlas_sizes(self.measure, True)
            self._sets[n] = _jaggies.pool(n, self.measure) if has_pool else _jaggies.best(n, self.measure)[0][None]
        sets = self._sets[n]
        return sets[seed % len(sets)].copy()

    def __repr__(self) -> str:
        return f"Atlas(pool={self.pool}, measure='{self.measure}', seed={self.seed_})"
