"""Shared fixtures: the repository, the public vectors, and the command line to compare with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
VECTORS = ROOT / "crates" / "jaggies" / "tests" / "data" / "halfplane-public.json"


@pytest.fixture(scope="session")
def vectors():
    """The public vectors (copied from the shared folder; see tests/data/README.md)."""
    return json.loads(VECTORS.read_text())["cases"]


@pytest.fixture(scope="session")
def cli():
    """The `jaggies` binary: $JAGGIES_CLI, or built here with cargo (the debug build the Rust
    tests use)."""
    given = os.environ.get("JAGGIES_CLI")
    if given:
        return given
    subprocess.run(["cargo", "build", "-q", "-p", "jaggies-cli"], cwd=ROOT, check=True)
    return str(ROOT / "target" / "debug" / "jaggies")
