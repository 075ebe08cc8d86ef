"""Partial sweeps and their merge, and the Dask front end on a LocalCluster of two worker
processes: the same result as one local run, bit for bit, for several task counts, after a worker
is killed mid-job, and bad input refused before anything is submitted."""

import os
import threading
import time

import numpy as np
import pytest

import jaggies
from support import run_cli, without_time

distributed = pytest.importorskip("dask.distributed")


@pytest.mark.parametrize("kind, n", [("random", 500), ("grid", 256), ("hammersley", 64), ("jittered", 3)])
def test_partials_merge_to_the_single_run(kind, n):
    points = jaggies.sample(kind, n, seed=5)
    whole = without_time(jaggies.halfplane(points).to_dict())
    m = jaggies.centres(points)
    for parts in (1, 2, 5, m):
        bounds = [k * m // parts for k in range(parts + 1)]
        partials = [jaggies.partial(points, a, b) for a, b in zip(bounds, bounds[1:])]
        assert without_time(jaggies.merge(points, partials[::-1]).to_dict()) == whole


def test_partials_equal_the_command_line_and_bad_ones_are_refused(cli, tmp_path):
    points = jaggies.sample("random", 200, seed=3)
    path = tmp_path / "set.txt"
    path.write_text("".join(f"{float(x)!r} {float(y)!r}\n" for x, y in points))
    out = tmp_path / "p.json"
    code, _, err = run_cli(cli, "discrepancy", "--centres", "0..80", "--partial", str(out), str(path))
    assert code == 0, err
    ours = jaggies.partial(points, 0, 80)
    import json

    assert json.loads(out.read_text()) == ours
    rest = jaggies.partial(points, 80, jaggies.centres(points))
    with pytest.raises(ValueError, match="are in no partial"):
        jaggies.merge(points, [ours])
    with pytest.raises(ValueError, match="of another set"):
        jaggies.merge(jaggies.sample("random", 200, seed=4), [ours, rest])
    with pytest.raises(ValueError, match="not a partial"):
        jaggies.merge(points, ["{"])
    with pytest.raises(ValueError, match="not within 0..200"):
        jaggies.partial(points, 0, 500)


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def settled_keys(client):
    """The keys the cluster holds once the earlier tests' keys are gone: they are released
    asynchronously (a fresh clone's run once counted 15 of them going away during a test)."""
    deadline = time.monotonic() + 30
    while client.who_has() and time.monotonic() < deadline:
        time.sleep(0.05)
    return len(client.who_has())


def test_a_cluster_gives_the_local_result_bit_for_bit(client):
    from jaggies import distributed as jd

    points = jaggies.sample("random", 1500, seed=11)
    local = without_time(jaggies.halfplane(points).to_dict())
    for tasks in (1, 3, 8, 2000):
        assert without_time(jd.discrepancy(points, client=client, tasks=tasks).to_dict()) == local, tasks


def test_a_killed_worker_does_not_change_the_result(client):
    from jaggies import distributed as jd

    points = jaggies.sample("random", 16000, seed=12)
    local = jaggies.halfplane(points).to_dict()
    workers = list(client.scheduler_info()["workers"])

    killed = []

    def kill_one():
        # Not after a fixed time (a faster sweep once finished the job first): once the worker to
        # kill holds a task of the job, which is then certainly in the middle.
        deadline = time.monotonic() + 60
        while not client.processing(workers=[workers[0]]).get(workers[0]):
            if time.monotonic() > deadline:
                return
            time.sleep(0.005)
        # The worker process exits at once (the call itself then fails: its worker is gone); its
        # nanny restarts it and the scheduler reruns the tasks it held.
        try:
            client.run(os._exit, 1, workers=[workers[0]])
        except Exception:
            pass
        killed.append(True)

    killer = threading.Thread(target=kill_one)
    killer.start()
    result = jd.discrepancy(points, client=client, tasks=16)
    killer.join()
    assert killed, "the worker never held a task of the job"
    assert without_time(result.to_dict()) == without_time(local)
    # The killed worker came back as a new process, at a new address.
    client.wait_for_workers(2, timeout=60)
    assert workers[0] not in client.scheduler_info()["workers"]


def test_bad_input_is_refused_before_anything_is_submitted(client):
    from jaggies import distributed as jd

    before = settled_keys(client)
    with pytest.raises(ValueError, match="sample: point 2: y = 3 is outside the pixel"):
        jd.discrepancy([[0.5, 0.5], [0.5, 3.0]], client=client)
    with pytest.raises(ValueError, match="tasks: at least one task"):
        jd.discrepancy([[0.5, 0.5]], client=client, tasks=0)
    assert len(client.who_has()) == before


def test_ctrl_c_cancels_the_tasks(client):
    import _thread
    import signal

    from jaggies import distributed as jd

    points = jaggies.sample("random", 60000, seed=13)  # about 10 s of work on two single-threaded workers
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(1.0, _thread.interrupt_main)
    timer.start()
    start = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            jd.discrepancy(points, client=client, tasks=8)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert time.perf_counter() - start < 10.0
    # The tasks were cancelled: the scheduler forgets them (a task already running finishes its
    # range, at most 1/tasks of the work, and its result is dropped), and the cluster answers the
    # next job.
    deadline = time.time() + 30
    while client.processing() and any(client.processing().values()) and time.time() < deadline:
        time.sleep(0.2)
    assert not any(client.processing().values())
    small = jaggies.sample("random", 300, seed=1)
    assert jd.discrepancy(small, client=client).value == jaggies.discrepancy(small)


def test_the_shell_entry_point_reads_the_text_format_and_reports_bad_files(cli, tmp_path):
    import subprocess
    import sys

    good = tmp_path / "set.txt"
    good.write_text("x y\n# a header and a comment, as the command line allows\n0.25 0.25\n0.75,0.75\n0.3\t0.6\n")
    done = subprocess.run([sys.executable, "-m", "jaggies.distributed", str(good), "--tasks", "2"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    code, out, _ = run_cli(cli, "discrepancy", str(good))
    assert float(done.stdout) == float(out)
    bad = tmp_path / "bad.txt"
    bad.write_text("0.5 0.5\n0.5 7\n")
    done = subprocess.run([sys.executable, "-m", "jaggies.distributed", str(bad)], capture_output=True, text=True)
    code, _, err = run_cli(cli, "discrepancy", str(bad))
    assert done.returncode == 2 == code
    # The same message, naming the file and the line.
    assert done.stderr.strip().removeprefix("jaggies.distributed: ") == err.strip().removeprefix("jaggies: ")


@pytest.mark.parametrize("tasks", [1, 3, 7])
def test_a_search_split_over_the_cluster_is_the_single_search(client, tasks):
    from jaggies import distributed as jd

    for kind, n, candidates, seed, measure in [("jittered", 16, 200, 3, "halfplane"), ("cmj", 9, 61, 8, "star")]:
        points, result = jd.search(kind, n, candidates, seed=seed, measure=measure, client=client, tasks=tasks)
        local_points, local = jaggies.search(kind, n, candidates, seed=seed, measure=measure)
        assert np.array_equal(points, local_points)
        assert result.value == local.value and result.evaluations == candidates
        assert result.to_dict()["witness"] == local.to_dict()["witness"]


def test_a_bad_search_is_refused_before_anything_is_submitted(client):
    from jaggies import distributed as jd

    with pytest.raises(ValueError, match="unknown pattern 'grdi'"):
        jd.search("grdi", 16, 10, client=client)
    with pytest.raises(ValueError, match="candidates: at least one candidate"):
        jd.search("jittered", 16, 0, client=client)


@pytest.mark.parametrize(
    "measure, evaluations, symmetry, refinement",
    [
        ("halfplane", 203, "auto", 200),
        ("halfplane", 203, "auto", 0),
        ("halfplane", 203, "none", 30),
        ("halfplane", 150, "quarter-turn", 200),
        ("star", 90, "auto", 200),
        ("l2-star", 40, "auto", 200),
    ],
)
def test_an_optimisation_split_over_the_cluster_is_the_local_one(client, measure, evaluations, symmetry, refinement):
    from jaggies import distributed as jd

    start = jaggies.sample("random", 12, seed=4)
    points, result = jd.optimize(
        start, evaluations, seed=9, measure=measure, symmetry=symmetry, refinement=refinement, client=client
    )
    local_points, local = jaggies.optimize(
        start=start, evaluations=evaluations, seed=9, measure=measure, symmetry=symmetry, refinement=refinement
    )
    assert np.array_equal(points, local_points)
    assert result.value == local.value and result.evaluations == local.evaluations
    # The refinement spends at most its own evaluations, after the chains', on the half-plane only.
    most = evaluations + (refinement if measure == "halfplane" else 0)
    assert evaluations <= result.evaluations <= most
    assert without_time(result.to_dict()) == without_time(local.to_dict())


def test_a_bad_optimisation_is_refused_before_anything_is_submitted(client):
    from jaggies import distributed as jd

    before = settled_keys(client)
    with pytest.raises(ValueError, match="evaluations: at least one evaluation"):
        jd.optimize(jaggies.sample("random", 8, seed=1), 0, client=client)
    with pytest.raises(ValueError, match="nope"):
        jd.optimize(jaggies.sample("random", 8, seed=1), 10, measure="nope", client=client)
    with pytest.raises(ValueError, match="y = 2 is outside the pixel"):
        jd.optimize(np.array([[0.5, 2.0]]), 10, client=client)
    with pytest.raises(ValueError, match="n mod 4"):
        jd.optimize(jaggies.sample("random", 10, seed=1), 10, symmetry="quarter-turn", client=client)
    with pytest.raises(ValueError, match="unknown symmetry"):
        jd.optimize(jaggies.sample("random", 8, seed=1), 10, symmetry="mirror", client=client)
    with pytest.raises(ValueError, match="rotations"):
        jd.optimize(jaggies.sample("random", 8, seed=1), 10, measure="star", symmetry="half-turn", client=client)
    with pytest.raises(ValueError, match="refinement: must not be negative"):
        jd.optimize(jaggies.sample("random", 8, seed=1), 10, refinement=-1, client=client)
    assert len(client.who_has()) == before


def test_an_atlas_build_on_the_cluster_writes_the_command_line_entries(client, cli, tmp_path):
    from jaggies import distributed as jd

    ours, theirs = tmp_path / "ours", tmp_path / "theirs"
    sizes = [3, 8, 12]
    records = jd.atlas_build(str(ours), sizes, 1500, seed=1, client=client)
    assert [(r["n"], r["outcome"]) for r in records] == [(3, "better"), (8, "better"), (12, "better")]
    code, _, err = run_cli(cli, "atlas", "build", "--dir", str(theirs), "--sizes", "3,8,12", "--budget", "1500", "--seed", "1")
    assert code == 0, err
    for n in sizes:
        name = f"halfplane/n{n:03d}.txt"
        assert (ours / name).read_text() == (theirs / name).read_text(), name
    # The command line's exact check accepts what the cluster wrote.
    code, _, err = run_cli(cli, "atlas", "check", "--dir", str(ours))
    assert code == 0, err
    # The same build again is skipped: nothing is submitted.
    again = jd.atlas_build(str(ours), sizes, 1500, seed=1, client=client)
    assert [r["outcome"] for r in again] == ["skipped"] * 3
    assert [r["value"] for r in again] == [r["value"] for r in records]
    # Without the refinement, the same as the command line's --refinement 0.
    plain, plain_cli = tmp_path / "plain", tmp_path / "plain-cli"
    jd.atlas_build(str(plain), [8], 1500, seed=1, refinement=0, client=client)
    code, _, err = run_cli(
        cli, "atlas", "build", "--dir", str(plain_cli), "--sizes", "8", "--budget", "1500", "--seed", "1", "--refinement", "0"
    )
    assert code == 0, err
    assert (plain / "halfplane/n008.txt").read_text() == (plain_cli / "halfplane/n008.txt").read_text()
    assert "--refinement 0" in (plain / "halfplane/n008.txt").read_text()


def test_restarts_on_the_cluster_write_the_command_lines_campaign(client, cli, tmp_path):
    from jaggies import distributed as jd

    ours, theirs = tmp_path / "ours", tmp_path / "theirs"
    # An entry from seed 0 first: the campaign's run with that seed is skipped, on both sides.
    jd.atlas_build(str(ours), [10], 200, seed=0, client=client)
    code, _, err = run_cli(cli, "atlas", "build", "--dir", str(theirs), "--sizes", "10", "--budget", "200", "--seed", "0")
    assert code == 0, err
    records = jd.atlas_build(str(ours), [7, 10], 200, seed=-1, restarts=3, client=client)
    assert [(r["n"], r["seed"]) for r in records] == [(7, -1), (7, 0), (7, 1), (10, -1), (10, 0), (10, 1)]
    assert records[4]["outcome"] == "skipped"
    code, out, err = run_cli(
        cli, "atlas", "build", "--dir", str(theirs), "--sizes", "7,10", "--budget", "200", "--seed", "-1", "--restarts", "3"
    )
    assert code == 0, err
    assert "n010.txt (seed 0): " in out and "already built" in out, out
    for n in (7, 10):
        name = f"halfplane/n{n:03d}.txt"
        assert (ours / name).read_text() == (theirs / name).read_text(), name
        # Each record's value is the entry's after its run, so the last is the file's.
        last = [r for r in records if r["n"] == n][-1]
        assert last["value"] == jaggies._jaggies.atlas_value((ours / name).read_text())
    with pytest.raises(ValueError, match="restarts: at least one run"):
        jd.atlas_build(str(ours), [7], 200, restarts=0, client=client)
    # From a shell: the command line's summary of each size's runs, word for word.
    import subprocess
    import sys

    shell = tmp_path / "shell"
    done = subprocess.run(
        [sys.executable, "-m", "jaggies.distributed", "--atlas", str(shell), "--sizes", "7,10", "--budget", "200"]
        + ["--seed", "-1", "--restarts", "3", "--scheduler", client.scheduler.address],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    campaign = ["--sizes", "7,10", "--budget", "200", "--seed", "-1", "--restarts", "3"]
    code, out, err = run_cli(cli, "atlas", "build", "--dir", str(tmp_path / "cli"), *campaign)
    assert code == 0, err

    def summaries(text):
        return [line.split(".txt: ", 1)[1] for line in text.splitlines() if " runs, median " in line]

    assert summaries(done.stdout) == summaries(out) and len(summaries(out)) == 2, (done.stdout, out)


def test_a_split_start_on_the_cluster_is_the_command_lines(client, cli, tmp_path):
    from jaggies import distributed as jd

    ours, theirs = tmp_path / "ours", tmp_path / "theirs"
    jd.atlas_build(str(ours), [3], 300, seed=1, client=client)
    records = jd.atlas_build(str(ours), [12], 400, seed=2, start="split", client=client)
    assert [r["outcome"] for r in records] == ["better"]
    coarse, split = ["--sizes", "3", "--budget", "300", "--seed", "1"], ["--sizes", "12", "--budget", "400", "--seed", "2"]
    for args in (coarse, [*split, "--start", "split"]):
        code, _, err = run_cli(cli, "atlas", "build", "--dir", str(theirs), *args)
        assert code == 0, err
    name = "halfplane/n012.txt"
    assert (ours / name).read_text() == (theirs / name).read_text()
    assert "--start split" in (ours / name).read_text()
    # Without the n/4 entry in the directory both fall back on the atlas built into them (the
    # package's and the binary's, made from the same files): the same entry again.
    jd.atlas_build(str(tmp_path / "ours-empty"), [16], 60, seed=4, start="split", client=client)
    args = ["--sizes", "16", "--budget", "60", "--seed", "4", "--start", "split"]
    code, _, err = run_cli(cli, "atlas", "build", "--dir", str(tmp_path / "theirs-empty"), *args)
    assert code == 0, err
    name = "halfplane/n016.txt"
    assert (tmp_path / "ours-empty" / name).read_text() == (tmp_path / "theirs-empty" / name).read_text()
    assert "the 4-point entry" in (tmp_path / "ours-empty" / name).read_text()
    # An n/4 the atlas has nowhere, and n not divisible by 4, are refused up front.
    with pytest.raises(ValueError, match="needs the halfplane entry for 65 points"):
        jd.atlas_build(str(tmp_path / "empty"), [260], 50, start="split", client=client)
    with pytest.raises(ValueError, match="divisible by 4"):
        jd.atlas_build(str(ours), [10], 50, start="split", client=client)
    with pytest.raises(ValueError, match="unknown start"):
        jd.atlas_build(str(ours), [12], 50, start="nope", client=client)


def test_a_split_entry_whose_coarse_entry_changed_is_noted_as_the_command_line_notes_it(client, cli, tmp_path):
    import subprocess
    import sys

    from jaggies import distributed as jd

    atlas = tmp_path / "atlas"
    jd.atlas_build(str(atlas), [3], 1, refinement=0, client=client)
    jd.atlas_build(str(atlas), [12], 400, seed=2, start="split", client=client)
    assert jd.stale_splits(str(atlas)) == []
    # A better 3-point entry from the shell: it notes the 12-point entry split from the old one.
    done = subprocess.run(
        [sys.executable, "-m", "jaggies.distributed", "--atlas", str(atlas), "--sizes", "3", "--budget", "20000"]
        + ["--refinement", "0", "--scheduler", client.scheduler.address],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "(was 0.5)" in done.stdout, done.stdout
    notes = [line for line in done.stderr.splitlines() if line.startswith("note: ")]
    code, _, err = run_cli(cli, "atlas", "check", "--dir", str(atlas))
    assert code == 0, err
    assert notes == [line for line in err.splitlines() if line.startswith("note: ")] and len(notes) == 1, (notes, err)
    assert "the 3-point entry of value 0.5, and that entry is now" in notes[0]
    assert jd.stale_splits(str(atlas), sizes=[5]) == []


def test_an_atlas_build_replaces_through_a_symlink_keeping_the_mode(client, tmp_path):
    from jaggies import distributed as jd

    atlas = tmp_path / "atlas"
    weak = jd.atlas_build(str(atlas), [12], 20, seed=1, client=client)[0]
    # The entry becomes a symlink to a file of mode 0640 elsewhere.
    elsewhere = tmp_path / "elsewhere.txt"
    entry = atlas / "halfplane" / "n012.txt"
    elsewhere.write_text(entry.read_text())
    os.chmod(elsewhere, 0o640)
    entry.unlink()
    entry.symlink_to(elsewhere)
    strong = jd.atlas_build(str(atlas), [12], 3000, seed=1, client=client)[0]
    assert strong["outcome"] == "better" and strong["previous"] == weak["value"] and strong["value"] < weak["value"]
    assert entry.is_symlink() and os.stat(elsewhere).st_mode & 0o777 == 0o640
    assert jaggies.discrepancy(np.loadtxt(elsewhere)) == strong["value"]
    assert not [p for p in (atlas / "halfplane").iterdir() if p.name.startswith(".jaggies-")]
    # A worse or equal search keeps the entry: never replaced by anything but a strictly better one.
    kept = jd.atlas_build(str(atlas), [12], 20, seed=1, client=client)[0]
    assert kept["outcome"] == "kept" and kept["value"] == strong["value"]


def test_a_bad_atlas_build_is_refused_before_anything_is_submitted(client, tmp_path):
    from jaggies import distributed as jd

    atlas = tmp_path / "atlas"
    (atlas / "halfplane").mkdir(parents=True)
    entry = atlas / "halfplane" / "n005.txt"
    jd.atlas_build(str(atlas), [5], 30, seed=1, client=client)
    edited = entry.read_text().replace("# value: 0.", "# value: 0.0", 1)
    entry.write_text(edited)
    before = settled_keys(client)
    with pytest.raises(ValueError, match="n005.txt"):
        jd.atlas_build(str(atlas), [5], 30, seed=2, client=client)
    with pytest.raises(ValueError, match="n mod 4"):
        jd.atlas_build(str(atlas), [6], 30, symmetry="quarter-turn", client=client)
    with pytest.raises(ValueError, match="at least one"):
        jd.atlas_build(str(atlas), [0], 30, client=client)
    with pytest.raises(ValueError, match="evaluations"):
        jd.atlas_build(str(atlas), [7], 0, client=client)
    with pytest.raises(ValueError, match="refinement: must not be negative"):
        jd.atlas_build(str(atlas), [7], 30, refinement=-1, client=client)
    fifo = atlas / "halfplane" / "n009.txt"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):
        jd.atlas_build(str(atlas), [9], 30, client=client)
    assert len(client.who_has()) == before


def test_the_shell_entry_point_builds_an_atlas_on_a_running_scheduler(client, cli, tmp_path):
    import subprocess
    import sys

    ours, theirs = tmp_path / "ours", tmp_path / "theirs"
    shell = [sys.executable, "-m", "jaggies.distributed", "--atlas", str(ours), "--sizes", "2,5..6", "--budget", "400"]
    done = subprocess.run([*shell, "--seed", "3", "--scheduler", client.scheduler.address], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    code, out, err = run_cli(cli, "atlas", "build", "--dir", str(theirs), "--sizes", "2,5..6", "--budget", "400", "--seed", "3")
    assert code == 0, err
    for n in (2, 5, 6):
        name = f"halfplane/n{n:03d}.txt"
        assert (ours / name).read_text() == (theirs / name).read_text(), name
    assert len(done.stdout.splitlines()) == 3
    # Bad settings are exit 2 with the library's message; a file and --atlas together are refused.
    done = subprocess.run([*shell[:-2], "--budget", "0", "--scheduler", client.scheduler.address], capture_output=True, text=True)
    assert done.returncode == 2 and "evaluations" in done.stderr, done.stderr
    done = subprocess.run([*shell, str(tmp_path / "set.txt")], capture_output=True, text=True)
    assert done.returncode == 2 and "not both" in done.stderr
    done = subprocess.run([*shell[:5], "--sizes", "3..x", "--budget", "5"], capture_output=True, text=True)
    assert done.returncode == 2 and "'3..x'" in done.stderr, done.stderr
