"""Suite-wide set-up: the shared helpers importable from every test folder,
and Hypothesis profiles that keep any single test within seconds."""

from __future__ import annotations

import os
import sys
from pathlib import Path

# One BLAS thread for the suite, set before anything imports numpy: the
# matrices are small, and extra threads spin when the machine is busy.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

sys.path.insert(0, str(Path(__file__).parent))  # tests/helpers.py from every folder

# Bytecode for the repository's modules even where PYTHONDONTWRITEBYTECODE is set (as on the
# project's machine): the suite starts some twenty interpreters (the subprocess tests, dask's
# scheduler and workers), each of which would compile observa from source again, and a second
# run would rewrite every test module's asserts again (3 s a worker).  numba's cache writes
# __pycache__ folders there in any case; they are ignored by git.
sys.dont_write_bytecode = False
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)

from hypothesis import settings  # noqa: E402

# Derandomized: the same examples every run (a failure reproduces); no
# per-example deadline, as a first call may compile.  Tests that set
# max_examples read OBSERVA_EXAMPLES (400 for a deeper search).
settings.register_profile("observa", derandomize=True, deadline=None)
settings.load_profile("observa")


def pytest_collection_modifyitems(config, items):
    """Tests marked ``long`` (Monte Carlo beyond the suite's 60 s budget) run
    only with ``OBSERVA_LONG=1``; the suite checks the same facts on smaller cases."""
    if os.environ.get("OBSERVA_LONG") == "1":
        return
    import pytest

    skip = pytest.mark.skip(reason="long: run with OBSERVA_LONG=1")
    for item in items:
        if "long" in item.keywords:
            item.add_marker(skip)
