"""The exact half-plane discrepancy on a Dask cluster (``dask.distributed``).

The angular sweep splits by centres (the distinct points): each task sweeps a range of centres
and returns a *partial* (the lines that may attain the maximum), and the merge finishes as one
run would, so the value and the witness are the same bit for bit however the work was split
(``jaggies::discrepancy::partial``). A best-of-K search splits by candidates: each task returns
the best of its range (index and value), and the best of those is the single run's choice
(``jaggies::search::BestOf::best_in``). An optimisation splits by annealing chains, each a task,
and the best of them in chain order is the single run's result (``jaggies::search::Optimize::chain``).
An atlas build splits by sizes and seeds (its restarts): each task is one run of one size as
``jaggies atlas build`` does it (``jaggies::atlas::Budget::search``), and the client takes the runs
in seed order and writes the entries that are strictly better.

>>> from jaggies import distributed          # doctest: +SKIP
>>> distributed.discrepancy(points, tasks=8) # a LocalCluster on this machine  # doctest: +SKIP

Without a ``client`` a ``LocalCluster`` is started on this machine and closed afterwards. From
a shell, ``python -m jaggies.distributed FILE --scheduler tcp://host:8786 --tasks 64`` runs the
same against a running scheduler, and ``python -m jaggies.distributed --atlas DIR --sizes 1..64
--budget 1000000`` an atlas build.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import stat
import statistics
import sys
import tempfile
import time
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple

import numpy as np

from . import Result, _count, _jaggies, _method, _seed

try:
    from dask.distributed import Client, LocalCluster, as_completed
except ImportError as e:  # dask is an optional dependency
    raise ImportError("jaggies.distributed needs dask.distributed: pip install 'dask[distributed]'") from e

__all__ = [
    "atlas_build",
    "atlas_task",
    "centre_ranges",
    "discrepancy",
    "optimize",
    "optimize_task",
    "partial_task",
    "search",
    "search_task",
    "stale_splits",
]


def centre_ranges(centres: int, tasks: int) -> List[Tuple[int, int]]:
    """``tasks`` contiguous ranges covering ``0..centres`` (some empty when tasks > centres)."""
    if tasks < 1:
        raise ValueError(f"tasks: at least one task, got {tasks}")
    bounds = [k * centres // tasks for k in range(tasks + 1)]
    return [(bounds[k], bounds[k + 1]) for k in range(tasks)]


def partial_task(points: np.ndarray, start: int, end: int) -> str:
    """One task: the partial sweep of centres ``start..end`` (JSON text), on one thread: Dask's
    worker threads are the parallelism (``dask worker --nthreads N`` runs N tasks at once)."""
    return _jaggies.partial(points, start, end, 1, None)


def search_task(kind: str, n: int, candidates: int, seed: int, measure: str, start: int, end: int) -> Tuple[int, float]:
    """One task of a split search: the best of candidates ``start..end`` as ``(k, value)``."""
    return _jaggies.search_range(kind, n, candidates, seed, start, end, 1, measure)


@contextlib.contextmanager
def _client(client: Optional[Client]) -> Iterator[Client]:
    if client is not None:
        yield client
        return
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, Client(cluster) as local:
        yield local


def discrepancy(sample: Any, *, client: Optional[Client] = None, tasks: Optional[int] = None, progress: bool = False) -> Result:
    """The exact half-plane discrepancy of ``sample``, one task per range of centres.

    The points are checked here, before anything is submitted (a bad sample raises ``ValueError``
    at once), and scattered to the workers once. ``tasks`` defaults to four per worker. The result
    equals ``jaggies.halfplane(sample)`` bit for bit, value and witness. Interrupting (Ctrl-C)
    cancels the tasks (Dask cannot stop a task already running: it finishes its range, at most
    ``1/tasks`` of the work, and its result is dropped).
    """
    started = time.perf_counter()
    points = np.ascontiguousarray(sample, dtype=np.float64)
    centres = _jaggies.centres(points)  # checks the sample, with the library's message
    with _client(client) as c:
        if tasks is None:
            tasks = 4 * max(1, len(c.scheduler_info().get("workers", {})))
        ranges = centre_ranges(centres, tasks)
        # A fresh key each call (hash=False): with the default, a set scattered again while the last
        # call's copy is being released is lost under the new tasks.
        remote = c.scatter(points, broadcast=True, hash=False)
        futures = [c.submit(partial_task, remote, a, b, pure=False) for a, b in ranges]
        bar = None
        if progress:
            try:
                from tqdm.auto import tqdm

                bar = tqdm(total=len(futures), desc="partial sweeps")
            except ImportError:
                bar = None
        try:
            partials = []
            for future in as_completed(futures):
                partials.append(future.result())
                if bar is not None:
                    bar.update(1)
        except BaseException:
            c.cancel(futures)
            raise
        finally:
            if bar is not None:
                bar.close()
    return _jaggies.merge(points, partials, time.perf_counter() - started)


def search(
    kind: str,
    n: int,
    candidates: int,
    *,
    seed: int = 0,
    measure: str = "halfplane",
    client: Optional[Client] = None,
    tasks: Optional[int] = None,
) -> Tuple[np.ndarray, Result]:
    """The best of ``candidates`` sets of ``kind`` (as :func:`jaggies.search` with an integer
    ``seed``), one task per range of candidates; the same set and result bit for bit.

    The arguments are checked here, before anything is submitted. Interrupting cancels the tasks.
    """
    # One candidate's evaluation checks kind, n, seed and measure with the library's messages.
    if candidates < 1:
        raise ValueError(f"candidates: at least one candidate, got {candidates}")
    _jaggies.search_range(kind, n, candidates, seed, 0, 1, 1, measure)
    with _client(client) as c:
        if tasks is None:
            tasks = 4 * max(1, len(c.scheduler_info().get("workers", {})))
        ranges = [(a, b) for a, b in centre_ranges(candidates, tasks) if b > a]
        futures = [c.submit(search_task, kind, n, candidates, seed, measure, a, b, pure=False) for a, b in ranges]
        try:
            bests = [future.result() for future in as_completed(futures)]
        except BaseException:
            c.cancel(futures)
            raise
    k, _ = min(bests, key=lambda best: (best[1], best[0]))
    return _jaggies.search_candidate(kind, n, candidates, seed, k, measure)


def optimize_task(
    start: np.ndarray, evaluations: int, seed: int, chain: int, measure: str, symmetry: str = "auto"
) -> Tuple[np.ndarray, float, int]:
    """One task of a split optimisation: chain ``chain`` as ``(points, value, evaluations)``."""
    return _jaggies.optimize_chain(start, evaluations, seed, chain, measure, symmetry)


def optimize(
    start: Any,
    evaluations: int,
    *,
    seed: int = 0,
    measure: str = "halfplane",
    symmetry: str = "auto",
    refinement: int = 200,
    client: Optional[Client] = None,
) -> Tuple[np.ndarray, Result]:
    """Improves ``start`` (an ``(n, 2)`` array) as :func:`jaggies.optimize` with an integer
    ``seed`` does, one task per annealing chain (four; one for the smooth measures), then the
    minimax refinement of the best here; the same set and result bit for bit.

    The arguments are checked here, before anything is submitted. Interrupting cancels the tasks.
    """
    started = time.perf_counter()
    points = np.ascontiguousarray(start, dtype=np.float64)
    _jaggies.centres(points)  # checks the set, with the library's message
    measure = _method(measure)
    refinement = _count("refinement", refinement)
    # Checks evaluations, the measure and the symmetry against the start's size.
    chains = _jaggies.optimize_chains(evaluations, seed, measure, symmetry, len(points))
    with _client(client) as c:
        remote = c.scatter(points, broadcast=True, hash=False)
        futures = [c.submit(optimize_task, remote, evaluations, seed, k, measure, symmetry, pure=False) for k in range(chains)]
        try:
            # In chain order: the first of the best wins a tie, as in the local run.
            results = [future.result() for future in futures]
        except BaseException:
            c.cancel(futures)
            raise
    return _jaggies.optimize_best(
        evaluations, seed, results, time.perf_counter() - started, measure, symmetry, refinement
    )


def atlas_task(
    n: int,
    evaluations: int,
    seed: int,
    measure: str,
    symmetry: str,
    refinement: int = 200,
    start: str = "cmj",
    coarse: Optional[str] = None,
) -> str:
    """One task of a split atlas build: the entry text of size ``n``, on one thread."""
    return _jaggies.atlas_search(n, evaluations, seed, measure, symmetry, 1, refinement, start, coarse)


def _read_entry(path: str) -> Optional[str]:
    """The text of the entry file at ``path``, or ``None`` when there is none; a ``ValueError``
    when something is there that is not a readable regular file."""
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            # Reading a FIFO would block, and a device is never an entry.
            raise ValueError(f"{path}: not a regular file")
        with open(path, encoding="utf-8") as f:
            return f.read()
    except FileNotFoundError:
        return None
    except OSError as e:
        raise ValueError(f"{path}: cannot read: {e.strerror}") from None


def _coarse_entry(directory: str, measure: str, m: int) -> Tuple[Optional[str], str]:
    """The ``m``-point entry a split start splits, as the command line finds it: the directory's,
    else the atlas built into the package. Its text (``None`` when neither has it) and its name."""
    path = os.path.join(directory, measure, f"n{m:03d}.txt")
    text = _read_entry(path)
    if text is not None:
        return text, path
    return _jaggies.atlas_text(m, measure), f"the atlas built into the package, {measure}/n{m:03d}.txt"


def _write_atomically(path: str, text: str) -> None:
    """Writes ``text`` to ``path`` as the command line writes its output: through symlinks, into
    a temporary file beside the target, then renamed over it, keeping the target's mode; a
    target that is not a regular file (a device, a FIFO) is refused, never replaced."""
    target = os.path.realpath(path)
    try:
        status: Optional[os.stat_result] = os.stat(target)
    except FileNotFoundError:
        status = None
    if status is not None and not stat.S_ISREG(status.st_mode):
        raise ValueError(f"{path}: not a regular file; refusing to replace it")
    mode = stat.S_IMODE(status.st_mode) if status is not None else None
    directory = os.path.dirname(target)
    os.makedirs(directory, exist_ok=True)
    if mode is None:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, temporary = tempfile.mkstemp(dir=directory, prefix=".jaggies-", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise


def atlas_build(
    directory: str,
    sizes: Sequence[int],
    evaluations: int,
    *,
    seed: int = 0,
    measure: str = "halfplane",
    symmetry: str = "auto",
    refinement: int = 200,
    restarts: int = 1,
    start: str = "cmj",
    client: Optional[Client] = None,
) -> List[Dict[str, Any]]:
    """``jaggies atlas build --dir DIRECTORY --sizes ... --budget EVALUATIONS --restarts K``, one
    task per size and seed.

    Each entry in ``DIRECTORY/MEASURE/nNNN.txt`` is checked exactly first, and every setting for
    every size, before anything is submitted (``ValueError`` naming the file or the setting). The
    runs of a size use the seeds ``seed``, ``seed + 1``, ... (``restarts`` of them, modulo 2**64 as
    the command line wraps them). A run that the entry there already came from is skipped; the
    others are searched on the cluster, all at once, and then taken in seed order: a run replaces
    the entry only when strictly better, so the files (written atomically) are the command
    line's, byte for byte, however many machines ran them. Returns one record per run: ``n``,
    ``seed`` (as the command line prints it), ``path``, ``outcome`` (``"better"``, ``"kept"`` or
    ``"skipped"``), ``found`` (the run's own value), ``value`` (the entry's value after the run)
    and ``previous`` (before the campaign). ``start="split"`` starts from the entry for ``n/4``
    points in ``DIRECTORY/MEASURE/`` (else in the atlas built into the package, as the command
    line falls back on its own), each point split into four (``jaggies atlas build --start split``).
    Interrupting cancels the tasks.
    """
    measure = _method(measure)
    refinement = _count("refinement", refinement)
    if _count("restarts", restarts) == 0:
        raise ValueError("restarts: at least one run per size")
    seeds = [(_seed(seed) + r) % 2**64 for r in range(restarts)]
    plans = []
    for n in sizes:
        path = os.path.join(directory, measure, f"n{int(n):03d}.txt")
        existing = _read_entry(path)
        coarse, coarse_path = None, ""
        if start == "split" and int(n) % 4 == 0:
            coarse, coarse_path = _coarse_entry(directory, measure, int(n) // 4)
        needed = [
            _jaggies.atlas_plan(int(n), evaluations, s, measure, symmetry, path, existing, refinement, start, coarse, coarse_path)
            for s in seeds
        ]
        plans.append((int(n), path, existing, coarse, needed))
    records: List[Dict[str, Any]] = []
    with _client(client) as c:
        futures = {
            (n, s): c.submit(atlas_task, n, evaluations, s, measure, symmetry, refinement, start, coarse, pure=False)
            for n, _, _, coarse, needed in plans
            for s, run in zip(seeds, needed)
            if run
        }
        try:
            found = {key: future.result() for key, future in futures.items()}
        except BaseException:
            c.cancel(list(futures.values()))
            raise
    for n, path, existing, _, needed in plans:
        previous = _jaggies.atlas_value(existing) if existing is not None else None
        current = existing
        for s, run in zip(seeds, needed):
            record: Dict[str, Any] = {"n": n, "seed": s - 2**64 if s >= 2**63 else s, "path": path, "previous": previous}
            text = found[(n, s)] if run else None
            # A run is skipped only for the entry it made: the same budget and seed give the same set.
            made = text if text is not None else existing
            assert made is not None
            record["found"] = _jaggies.atlas_value(made)
            if text is not None and (current is None or _jaggies.atlas_improves(text, current)):
                current = text
                record["outcome"] = "better"
            else:
                record["outcome"] = "kept" if run else "skipped"
            record["value"] = _jaggies.atlas_value(current) if current is not None else None
            records.append(record)
        if current is not None and current is not existing:
            _write_atomically(path, current)
    return records


def stale_splits(directory: str, measure: str = "halfplane", sizes: Optional[List[int]] = None) -> List[Tuple[str, str]]:
    """The split-start entries in ``DIRECTORY/MEASURE/`` whose command no longer reproduces them
    (their ``n/4`` entry, in the directory or else built into the package, has changed or gone
    since), as ``(path, why)``; ``sizes`` limits them to those split from entries of these sizes.
    ``jaggies atlas check`` and ``atlas build`` note the same entries."""
    notes = []
    measure = _method(measure)
    folder = os.path.join(directory, measure)
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        path = os.path.join(folder, name)
        if not name.endswith(".txt"):
            continue
        text = _read_entry(path)
        if text is None:
            continue  # removed since the listing
        try:
            m = _jaggies.atlas_split_from(text)
        except ValueError:
            continue  # not an entry: the check's to report
        if m is None or (sizes is not None and m not in sizes):
            continue
        note = _jaggies.atlas_stale_split(text, _coarse_entry(directory, measure, m)[0])
        if note is not None:
            notes.append((path, note))
    return notes


def _campaign_summary(runs: List[Dict[str, Any]]) -> str:
    """``jaggies atlas build --restarts``'s last line for a size: its runs' median and best, and
    the entry after them with its seed (signed, as ``--seed`` takes it)."""
    reached = sorted(r["found"] for r in runs)
    median = statistics.median(reached)
    path = runs[-1]["path"]
    with open(path, encoding="utf-8") as f:
        seed = next(int(line.split(":", 1)[1]) for line in f if line.startswith("# seed:"))
    seed = seed - 2**64 if seed >= 2**63 else seed
    entry = runs[-1]["value"]
    return f"{path}: {len(reached)} runs, median {median!r}, best {reached[0]!r}; the entry is {entry!r} (seed {seed})"


def _sizes(text: str) -> List[int]:
    """``3,8,12`` and ranges ``1..64`` (inclusive), as ``jaggies atlas build --sizes`` reads them."""
    sizes: List[int] = []
    for part in text.split(","):
        first, dots, last = part.strip().partition("..")
        try:
            sizes.extend(range(int(first), int(last) + 1) if dots else [int(first)])
        except ValueError:
            raise argparse.ArgumentTypeError(f"{part.strip()!r} is not a size or a range a..b") from None
    return sizes


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m jaggies.distributed", description=__doc__.split("\n\n")[0])
    parser.add_argument("file", nargs="?", help="a sample set: one point `x y` per line")
    parser.add_argument("--scheduler", help="the scheduler's address (default: a LocalCluster here)")
    parser.add_argument("--tasks", type=int, default=None, help="tasks (ranges of centres)")
    parser.add_argument("--json", action="store_true", help="print the JSON object `jaggies discrepancy --json` prints")
    atlas = parser.add_argument_group("an atlas build instead (jaggies atlas build, one task per size)")
    atlas.add_argument("--atlas", metavar="DIR", help="the atlas directory to build into")
    atlas.add_argument("--sizes", type=_sizes, help="sizes: a list of n and ranges a..b")
    atlas.add_argument("--budget", type=int, help="exact evaluations of the optimiser per size")
    atlas.add_argument("--seed", type=int, default=0, help="seed of the search (default 0)")
    atlas.add_argument("--measure", default="halfplane", help="the measure (default halfplane)")
    atlas.add_argument("--symmetry", default="auto", help="the optimiser's symmetry (default auto)")
    atlas.add_argument(
        "--refinement", type=int, default=200, help="most evaluations of the minimax refinement (default 200)"
    )
    atlas.add_argument("--restarts", type=int, default=1, help="runs per size, seeds SEED, SEED + 1, ... (default 1)")
    atlas.add_argument("--start", default="cmj", help="cmj (default) or split: the n/4 entry split in fours")
    args = parser.parse_args(argv)
    if (args.file is None) == (args.atlas is None):
        parser.error("give a sample FILE, or --atlas DIR with --sizes and --budget, and not both")
    try:
        with contextlib.ExitStack() as stack:
            client = stack.enter_context(Client(args.scheduler)) if args.scheduler else None
            if args.atlas is not None:
                if args.sizes is None or args.budget is None:
                    parser.error("--atlas needs --sizes and --budget")
                records = atlas_build(
                    args.atlas,
                    args.sizes,
                    args.budget,
                    seed=args.seed,
                    measure=args.measure,
                    symmetry=args.symmetry,
                    refinement=args.refinement,
                    restarts=args.restarts,
                    start=args.start,
                    client=client,
                )
                for r in records:
                    run = f" (seed {r['seed']})" if args.restarts > 1 else ""
                    if r["outcome"] == "better":
                        was = "" if r["previous"] is None else f" (was {r['previous']!r})"
                        print(f"{r['path']}{run}: {r['value']!r}{was}")
                    else:
                        print(f"{r['path']}{run}: {r['value']!r} {r['outcome']}")
                if args.restarts > 1:
                    for n in dict.fromkeys(r["n"] for r in records):
                        print(_campaign_summary([r for r in records if r["n"] == n]))
                for path, note in stale_splits(args.atlas, args.measure, args.sizes):
                    print(f"note: {path}: {note}", file=sys.stderr)
                return 0
            try:
                with open(args.file, encoding="utf-8") as f:
                    points = _jaggies.read_text(f.read(), args.file)
            except OSError as e:
                print(f"jaggies.distributed: {args.file}: cannot read: {e.strerror}", file=sys.stderr)
                return 2
            result = discrepancy(points, client=client, tasks=args.tasks)
    except ValueError as e:
        print(f"jaggies.distributed: {e}", file=sys.stderr)
        return 2
    print(json.dumps(result.to_dict(), indent=2) if args.json else repr(result.value))
    return 0


if __name__ == "__main__":
    sys.exit(main())
