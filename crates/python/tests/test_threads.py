"""Long calls release the GIL, honour Ctrl-C through the library's cancellation, report progress,
and leak nothing."""

import _thread
import signal
import threading
import time

import numpy as np
import pytest

import jaggies


def test_another_python_thread_runs_during_a_long_call():
    # With the GIL held for the whole call, the counting thread could not run a single bytecode.
    points = jaggies.sample("random", 2048, seed=1)
    ticks, running = [0], [True]

    def count():
        while running[0]:
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        time.sleep(0.01)
        before = ticks[0]
        jaggies.halfplane(points, workers=1)
        during = ticks[0] - before
    finally:
        running[0] = False
        counter.join()
    assert during > 1000


def test_two_threads_compute_at_once_with_the_same_results():
    sets = [jaggies.sample("random", 2048, seed=s) for s in (1, 2)]
    expected = [jaggies.halfplane(p, workers=1).value for p in sets]
    results = [None, None]

    def work(i):
        results[i] = jaggies.halfplane(sets[i], workers=1).value

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == expected


def test_evaluator_releases_the_gil_and_refuses_concurrent_use():
    evaluator = jaggies.Evaluator()
    # Long enough (about half a second) that the other thread is seen holding the evaluator; the
    # test does not assume how long, it tries until it sees it or the other thread is done (a
    # sleep of 50 ms stopped being enough when the sweep got faster).
    big = jaggies.sample("random", 8000, seed=3)
    errors = []

    def use():
        try:
            evaluator(big)
        except RuntimeError as e:
            errors.append(str(e))

    t = threading.Thread(target=use)
    t.start()
    # Give the thread time to take the evaluator first (a tiny call of ours colliding with its
    # start would fail it instead).
    time.sleep(0.05)
    # While the other thread holds the evaluator, a second user gets a clear error, not a data race.
    second = None
    while second is None and t.is_alive():
        try:
            evaluator([[0.5, 0.5]])
        except RuntimeError as e:
            second = str(e)
        time.sleep(0.005)
    t.join()
    assert second is not None and "borrow" in second.lower()
    assert errors == []


def _interrupt_after(seconds):
    timer = threading.Timer(seconds, _thread.interrupt_main)
    timer.start()
    return timer


@pytest.fixture
def ctrl_c_raises_keyboard_interrupt():
    """Python's own SIGINT handler, whatever the test was started from: a shell starts background
    jobs with SIGINT ignored, and then Python installs no handler and Ctrl-C (or
    `_thread.interrupt_main`) does nothing at all."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


@pytest.mark.parametrize(
    "call",
    [
        lambda: jaggies.halfplane(jaggies.sample("random", 40000, seed=1), workers=1),
        lambda: jaggies.halfplane(jaggies.sample("random", 40000, seed=1), workers=2),
        lambda: jaggies.halfplane(jaggies.sample("random", 4000, seed=1), algorithm="arrangement"),
        lambda: jaggies.halfplane(jaggies.sample("random", 20000, seed=1), algorithm="sweep"),
        lambda: jaggies.halfplane(jaggies.sample("random", 3000, seed=1), algorithm="brute"),
        lambda: jaggies.search("jittered", 256, 10**5, workers=1),
        lambda: jaggies.optimize(256, kind="random", evaluations=10**5),
        lambda: jaggies.Evaluator()(jaggies.sample("random", 40000, seed=1)),
    ],
    ids=["angular", "angular-2-workers", "arrangement", "sweep", "brute", "search", "optimize", "evaluator"],
)
def test_ctrl_c_stops_a_long_call(call, ctrl_c_raises_keyboard_interrupt):
    # Each call would take from ten seconds to minutes; Ctrl-C stops it within a fraction of one.
    timer = _interrupt_after(0.3)
    start = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    assert time.perf_counter() - start < 3.0
    # Nothing is left broken: the next call works.
    assert jaggies.discrepancy([[0.5, 0.5]]) == 0.5


def test_an_exception_in_the_progress_callback_stops_the_call():
    calls = []

    def progress(units):
        calls.append(units)
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        jaggies.halfplane(jaggies.sample("random", 40000, seed=1), workers=1, progress=progress)
    assert len(calls) == 1


@pytest.mark.parametrize("n", [16, 5000])
def test_progress_reports_every_unit(n):
    done = []
    points = jaggies.sample("random", n, seed=2)
    r = jaggies.halfplane(points, progress=done.append)
    assert sum(done) == n and r.n == n
    done.clear()
    jaggies.search("jittered", 16, 300, progress=done.append)
    assert sum(done) == 300
    done.clear()
    _, result = jaggies.optimize(9, kind="random", evaluations=250, progress=done.append)
    # The chains' evaluations, then the refinement's (at most 200 more).
    assert sum(done) == result.evaluations and 250 <= result.evaluations <= 450
    done.clear()
    jaggies.optimize(9, kind="random", evaluations=250, refinement=0, progress=done.append)
    assert sum(done) == 250


def test_progress_bar_shows_with_tqdm(capsys):
    pytest.importorskip("tqdm")
    jaggies.halfplane(jaggies.sample("random", 3000, seed=2), progress=True)
    assert "3000/3000" in capsys.readouterr().err


def _rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_a_million_small_calls_keep_memory_flat():
    evaluator = jaggies.Evaluator()
    sets = [jaggies.sample("jittered", 16, seed=s) for s in range(1000)]
    bad = np.array([[0.5, 2.0]])
    for s in sets:  # warm up: buffers reach their size
        evaluator(s)
        jaggies.halfplane(s)
    start = _rss_bytes()
    for _ in range(1000):
        for s in sets:
            evaluator(s)
    for s in sets * 50:
        jaggies.halfplane(s).witness.through
    for _ in range(20000):
        try:
            evaluator(bad)
        except ValueError:
            pass
    grown = _rss_bytes() - start
    assert grown < 4 * 2**20, f"memory grew by {grown / 2**20:.1f} MiB over 1,070,000 calls"
