"""All terminal styling in one place: one Console for results on stdout, one
for diagnostics on stderr.  Rich turns colour off when ``NO_COLOR`` is set or
the stream is not a terminal.
"""

from __future__ import annotations

import json
import sys
from functools import lru_cache


@lru_cache(maxsize=None)
def out():
    from rich.console import Console

    return Console(highlight=False, soft_wrap=True)


@lru_cache(maxsize=None)
def err():
    from rich.console import Console

    return Console(stderr=True, highlight=False)


def print_json(data) -> None:
    """Machine output: sorted keys, nothing else on stdout."""
    sys.stdout.write(json.dumps(data, sort_keys=True, indent=2) + "\n")


def error(message: str) -> None:
    """A clean error on stderr (plain text: it may be piped into a CI log)."""
    sys.stderr.write(f"observa: error: {message}\n" if "\n" not in message else f"observa: error:\n{message}\n")
