"""A layout file's version at a git ref (what a pull request changed).

git is run with an argument list, never through a shell.  Paths are found
from the file's own folder (``git -C``), so a layout anywhere in a
repository is found without knowing the repository's root; a rename since
the ref is followed (``git diff --name-status -M``), and the files deleted
since it are listed.
"""

from __future__ import annotations

import functools
import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

from observa.errors import InputError


def _git(folder: Path, *args: str) -> subprocess.CompletedProcess:
    try:
        return subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True, check=False)
    except FileNotFoundError:
        raise InputError("git is not installed (or not on PATH)") from None


def _folder(path: Path) -> Path:
    folder = path.parent if str(path.parent) else Path(".")
    while not folder.is_dir() and folder != folder.parent:  # a folder deleted since the ref
        folder = folder.parent
    return folder


@functools.lru_cache(maxsize=64)
def _commit(folder: str, ref: str) -> tuple[str, str]:
    """``(commit, repository root)`` of ``ref`` seen from ``folder``."""
    if ref.startswith("-"):  # a ref is never an option of git's
        raise InputError(f"{ref!r} is not a git ref")
    where = _git(Path(folder), "rev-parse", "--show-toplevel")
    if where.returncode != 0:
        raise InputError(f"{folder}: not in a git repository, so it has no version at {ref!r}")
    found = _git(Path(folder), "rev-parse", "--verify", "--quiet", f"{ref}^{{commit}}")
    if found.returncode != 0:
        raise InputError(f"{ref!r} is not a commit of the repository at {where.stdout.strip()}")
    return found.stdout.strip(), where.stdout.strip()


@functools.lru_cache(maxsize=64)
def _changes(root: str, commit: str) -> tuple[dict, tuple]:
    """``({new path: old path}, (deleted path, ...))`` from ``commit`` to
    the working tree, paths relative to ``root``."""
    done = _git(Path(root), "diff", "--name-status", "-M", "-z", commit, "--")
    if done.returncode != 0:
        raise InputError(f"git diff {commit[:12]}: {done.stderr.strip()}")
    fields = done.stdout.split("\0")
    renamed, deleted, k = {}, [], 0
    while k < len(fields) and fields[k]:
        status = fields[k]
        if status[0] in "RC":
            if status[0] == "R":
                renamed[fields[k + 2]] = fields[k + 1]
            k += 3
            continue
        if status[0] == "D":
            deleted.append(fields[k + 1])
        k += 2
    return renamed, tuple(deleted)


def _show(root: str, commit: str, relative: str) -> str | None:
    shown = _git(Path(root), "show", f"{commit}:{relative}")
    return shown.stdout if shown.returncode == 0 else None


@dataclass(frozen=True)
class Version:
    """A file at a git ref: its path there (as given, or the path it was
    renamed from, relative to the working folder) and its text (None: not
    in that commit)."""

    path: str
    text: str | None
    renamed: bool = False


def _in_root(root: str, path: Path) -> str:
    return Path(os.path.relpath(path.resolve(), Path(root).resolve())).as_posix()


def version_at(path: str | Path, ref: str, follow: bool = True) -> Version:
    """``path`` at ``ref``, following a rename since (``follow``).  An
    :class:`~observa.errors.InputError` when ``ref`` is not a commit of the
    file's repository."""
    path = Path(path)
    commit, root = _commit(str(_folder(path)), ref)
    relative = _in_root(root, path)
    old = _changes(root, commit)[0].get(relative) if follow else None
    if old is not None:
        shown = Path(os.path.relpath(Path(root) / old)).as_posix()
        return Version(shown, _show(root, commit, old), True)
    return Version(path.as_posix(), _show(root, commit, relative))


def text_at(path: str | Path, ref: str) -> str | None:
    """The text of ``path`` at ``ref`` (no rename followed); ``None`` when
    the file is not in that commit."""
    return version_at(path, ref, follow=False).text


def deleted_under(folder: str | Path, ref: str, suffix: str = ".toml") -> tuple:
    """The ``suffix`` files under ``folder`` at ``ref`` that the working
    tree no longer has (renamed ones excluded), relative to the working
    folder, sorted, each with its text at ``ref``: ``((path, text), ...)``."""
    folder = Path(folder)
    commit, root = _commit(str(folder), ref)
    inside = _in_root(root, folder)
    prefix = "" if inside == "." else inside.rstrip("/") + "/"
    out = []
    for relative in _changes(root, commit)[1]:
        if relative.startswith(prefix) and relative.endswith(suffix):
            out.append((Path(os.path.relpath(Path(root) / relative)).as_posix(), _show(root, commit, relative)))
    return tuple(sorted(out))
