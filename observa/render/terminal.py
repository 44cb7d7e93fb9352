"""All terminal styling in one place: one Console for results on stdout, one
for diagnostics on stderr.  Rich turns colour off when ``NO_COLOR`` is set or
the stream is not a terminal.
"""

from __future__ import annotations

import json
import math
import sys
from functools import lru_cache


@lru_cache(maxsize=None)
def out():
    from rich.console import Console

    return Console(highlight=False)  # prose wraps at words to the terminal's width


@lru_cache(maxsize=None)
def err():
    from rich.console import Console

    return Console(stderr=True, highlight=False)


def print_json(data) -> None:
    """Machine output: sorted keys, nothing else on stdout; a non-finite
    number (a diverged filter's sigma) is ``null``, as strict JSON has no
    NaN or Infinity."""
    sys.stdout.write(json.dumps(_finite(data), sort_keys=True, indent=2, allow_nan=False) + "\n")


def _finite(value):
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def error(message: str) -> None:
    """A clean error on stderr (plain text: it may be piped into a CI log)."""
    sys.stderr.write(f"observa: error: {message}\n" if "\n" not in message else f"observa: error:\n{message}\n")
