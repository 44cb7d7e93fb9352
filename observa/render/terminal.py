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


#: How to get matplotlib for ``--plot`` (not a core dependency).
PLOT_HINT = "needs matplotlib: pip install matplotlib (or, in a clone of observa, pip install '.[plot]')"


def wrapped(text: str) -> str:
    """``text`` wrapped at the terminal's width when stderr is a terminal,
    continuations indented; piped into a log or a script, each problem stays
    one line (``file: key: message``), to be read by grep and CI annotators."""
    import shutil
    import textwrap

    if not sys.stderr.isatty():
        return text
    width = shutil.get_terminal_size((80, 24)).columns
    out = []
    for line in text.split("\n"):
        out.extend(textwrap.wrap(line, width, subsequent_indent="  ", break_long_words=False,
                                 break_on_hyphens=False) or [""])  # fmt: skip
    return "\n".join(out)


def error(message: str) -> None:
    """A clean error on stderr (plain text: it may be piped into a CI log)."""
    text = f"observa: error: {message}" if "\n" not in message else f"observa: error:\n{message}"
    sys.stderr.write(wrapped(text) + "\n")
