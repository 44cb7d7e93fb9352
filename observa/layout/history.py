"""A layout file's text at a git ref (what a pull request changed).

git is run with an argument list, never through a shell, in the file's own
folder, and the path is given relative to it (``REF:./name``), so a layout
anywhere in a repository is found without knowing the repository's root.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

from observa.errors import InputError


def _git(folder: Path, *args: str) -> subprocess.CompletedProcess:
    try:
        return subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True, check=False)
    except FileNotFoundError:
        raise InputError("git is not installed (or not on PATH)") from None


def text_at(path: str | Path, ref: str) -> str | None:
    """The text of ``path`` at ``ref``; ``None`` when the file is not in
    that commit (a layout new since).  An :class:`~observa.errors.InputError`
    when ``ref`` is not a commit of the file's repository."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if ref.startswith("-"):  # a ref is never an option of git's
        raise InputError(f"{ref!r} is not a git ref")
    found = _git(folder, "rev-parse", "--verify", "--quiet", f"{ref}^{{commit}}")
    if found.returncode != 0:
        where = _git(folder, "rev-parse", "--show-toplevel")
        if where.returncode != 0:
            raise InputError(f"{path}: not in a git repository, so it has no version at {ref!r}")
        raise InputError(f"{ref!r} is not a commit of the repository at {where.stdout.strip()}")
    shown = _git(folder, "show", f"{found.stdout.strip()}:./{path.name}")
    if shown.returncode != 0:
        return None
    return shown.stdout
