"""Names every doctest of the package sees (``jaggies``, ``np``), as a reader of the docs would
have them after ``import jaggies`` and ``import numpy as np``."""

import numpy as np
import pytest


@pytest.fixture(autouse=True)
def _doctest_names(doctest_namespace):
    import jaggies

    doctest_namespace["jaggies"] = jaggies
    doctest_namespace["np"] = np
