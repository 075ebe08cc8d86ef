"""The scipy.stats.qmc engines, under scipy's own engine conventions."""

import numpy as np
import pytest

scipy_qmc = pytest.importorskip("scipy.stats.qmc")

import jaggies  # noqa: E402
from jaggies import qmc  # noqa: E402

ENGINES = {kind: getattr(qmc, name) for kind, name in [
    ("grid", "Grid"), ("random", "Random"), ("jittered", "Jittered"), ("nrooks", "NRooks"),
    ("multijitter", "MultiJitter"), ("cmj", "Cmj"), ("hammersley", "Hammersley"), ("halton", "Halton"),
    ("halton-scrambled", "HaltonScrambled"), ("sobol", "Sobol"), ("sobol-unscrambled", "SobolUnscrambled"),
    ("fibonacci", "Fibonacci"), ("r2", "R2"), ("poisson", "Poisson"),
]}


def test_there_is_an_engine_for_every_kind():
    assert sorted(ENGINES) == sorted(jaggies.kinds())


@pytest.mark.parametrize("kind", sorted(ENGINES))
def test_engines_are_qmc_engines_of_the_library_points(kind):
    engine = ENGINES[kind](seed=42)
    assert isinstance(engine, scipy_qmc.QMCEngine) and engine.d == 2
    first = engine.random(16)
    assert first.shape == (16, 2) and first.dtype == np.float64
    assert ((0 <= first) & (first <= 1)).all()
    assert engine.num_generated == 16
    seed = engine.seed_
    if engine.is_sequence:
        assert np.array_equal(first, jaggies.sample(kind, 16, seed=seed))
    else:
        assert np.array_equal(first, jaggies.sample(kind, 16, seed=jaggies._jaggies.candidate_seed(seed, 0)))
        second = engine.random(16)
        assert np.array_equal(second, jaggies.sample(kind, 16, seed=jaggies._jaggies.candidate_seed(seed, 1)))
    # reset: the same draws again.
    engine.reset()
    assert engine.num_generated == 0
    assert np.array_equal(engine.random(16), first)
    # The same seed, the same points; scipy's own functions take them.
    assert np.array_equal(ENGINES[kind](seed=42).random(16), first)
    assert scipy_qmc.discrepancy(first) >= 0
    assert engine.integers(l_bounds=[0, 0], u_bounds=[4, 4], n=8).shape == (8, 2)


@pytest.mark.parametrize("kind", sorted(qmc.SEQUENCES))
def test_sequences_continue_and_fast_forward(kind):
    for seed in (0, 7, 2**63 + 5):
        engine = ENGINES[kind](seed=seed)
        whole = jaggies.sample(kind, 300, seed=engine.seed_)
        parts = [engine.random(m) for m in (1, 36, 64, 99)]
        assert np.array_equal(np.vstack(parts), whole[:200])
        engine.fast_forward(50)
        assert np.array_equal(engine.random(50), whole[250:300])
        # The claim behind it: the first m points do not depend on n.
        for n, m in [(300, 1), (300, 17), (128, 127), (257, 256)]:
            assert np.array_equal(jaggies.sample(kind, n, seed=seed)[:m], jaggies.sample(kind, m, seed=seed))


@pytest.mark.parametrize("kind", sorted(set(ENGINES) - qmc.SEQUENCES))
def test_sets_refuse_to_fast_forward(kind):
    with pytest.raises(NotImplementedError, match="makes sets, not a sequence"):
        ENGINES[kind](seed=1).fast_forward(4)


def test_seed_and_rng_conventions():
    a = qmc.Jittered(rng=np.random.default_rng(5)).random(9)
    b = qmc.Jittered(rng=np.random.default_rng(5)).random(9)
    assert np.array_equal(a, b)
    assert np.array_equal(qmc.Jittered(seed=5).random(9), qmc.Jittered(rng=5).random(9))
    # None draws fresh entropy, as scipy's engines do.
    assert not np.array_equal(qmc.Random().random(9), qmc.Random().random(9))
    with pytest.raises(ValueError, match="d: the Jaggies patterns are two-dimensional"):
        qmc.Halton(d=3)
    with pytest.raises(ValueError, match="kind: unknown pattern"):
        qmc.Pattern("squares")


def test_best_of_and_optimized_engines():
    best = qmc.BestOf("jittered", candidates=50, seed=3)
    points = best.random(16)
    expected, _ = jaggies.search("jittered", 16, 50, seed=jaggies._jaggies.candidate_seed(best.seed_, 0))
    assert np.array_equal(points, expected)
    optimized = qmc.Optimized("random", evaluations=200, seed=4)
    points = optimized.random(9)
    seed = jaggies._jaggies.candidate_seed(optimized.seed_, 0)
    start = jaggies.sample("random", 9, seed=seed)
    expected, _ = jaggies.optimize(start=start, evaluations=200, seed=seed)
    assert np.array_equal(points, expected)
    assert jaggies.discrepancy(points) < jaggies.discrepancy(start)
    with pytest.raises(NotImplementedError):
        optimized.fast_forward(1)
    # On another measure: the engine's sets are the library's for that measure.
    star = qmc.Optimized("random", evaluations=300, seed=4, measure="star")
    points = star.random(9)
    expected, result = jaggies.optimize(start=start, evaluations=300, seed=seed, measure="star")
    assert np.array_equal(points, expected) and result.measure == "star"
    assert jaggies.discrepancy(points, method="star") < jaggies.discrepancy(start, method="star")
