"""Suite-wide set-up: the shared helpers importable from every test folder,
and Hypothesis profiles that keep any single test within seconds."""

from __future__ import annotations

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # tests/helpers.py from every folder

from hypothesis import settings  # noqa: E402

# Derandomized: the same examples every run (a failure reproduces); no
# per-example deadline, as a first call may compile.  Tests that set
# max_examples read OBSERVA_EXAMPLES (400 for a deeper search).
settings.register_profile("observa", derandomize=True, deadline=None)
settings.load_profile("observa")
