import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli():
    """The `jaggies` binary: $JAGGIES_CLI (a release build, for real numbers), or the debug build."""
    given = os.environ.get("JAGGIES_CLI")
    if given:
        return given
    subprocess.run(["cargo", "build", "-q", "-p", "jaggies-cli"], cwd=ROOT, check=True)
    return str(ROOT / "target" / "debug" / "jaggies")
