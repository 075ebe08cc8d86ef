"""Helpers of the tests: running the command line and writing sets as it reads them."""

import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def run_cli(cli, *args, stdin=None):
    """Runs the command line; (exit code, stdout, stderr)."""
    done = subprocess.run([cli, *args], input=stdin, capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr


def points_text(points):
    """A sample set as the command line reads it, every double written to round-trip."""
    return "".join(f"{float(x)!r} {float(y)!r}\n" for x, y in points)


def without_time(d):
    """A result's JSON without its wall time (the only key that may differ between runs)."""
    return {k: v for k, v in d.items() if k != "seconds"}
