"""A sweep's results on disk: nothing lost, nothing overwritten that is not ours.

While a sweep runs, each completed chunk is appended to a journal beside
the results file (``results.csv.part``): a header line naming the spec's
digest, then one line per chunk, ``{"first": d, "rows": [...]}``, its rows
the consecutive designs from ``d``, written in one ``write`` and synced.
At the end the results file is written in design order, with the
``pareto`` column, to a temporary file in the same folder and renamed
into place; the journal is removed.

A crash leaves at most a torn last line, which ``--resume`` drops; any
other line that does not read back is corruption, and the journal is
refused.  An existing results file is replaced only when it is one of
observa's; a journal of another spec, base layout or observa version is
refused.  Files are created with the user's permissions (``0o666`` less
the umask) and never through a symbolic link.
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from observa.errors import InputError

FORMATS = (".csv", ".json")
JOURNAL = ".part"
MAGIC = "observa sweep journal"
_FLAGS = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)


class StoreError(InputError):
    """A results file or journal that observa will not read or replace."""


@dataclass
class Store:
    """The results file at ``path`` and its journal, for one spec."""

    path: Path
    spec: object
    done: bytearray = field(default_factory=bytearray)  # one byte per design: 1 once its row is kept
    complete: bool = False  # the results file already holds this spec's whole sweep
    notes: list = field(default_factory=list)  # what opening found (a torn line dropped), for the user
    _fd: int | None = None

    @property
    def journal(self) -> Path:
        return self.path.with_name(self.path.name + JOURNAL)

    @property
    def count(self) -> int:
        return int(np.count_nonzero(np.frombuffer(self.done, np.uint8))) if self.done else 0

    def missing_runs(self) -> list:
        """The designs still to compute, as ``(first, stop)`` runs."""
        flags = np.frombuffer(self.done, np.uint8) if self.done else np.zeros(self.spec.designs, np.uint8)
        todo = np.flatnonzero(flags == 0)
        if not todo.size:
            return []
        breaks = np.flatnonzero(np.diff(todo) != 1)
        starts = np.concatenate(([todo[0]], todo[breaks + 1]))
        stops = np.concatenate((todo[breaks] + 1, [todo[-1] + 1]))
        return [(int(a), int(b)) for a, b in zip(starts, stops)]

    # -- writing -------------------------------------------------------------

    def start(self) -> None:
        """Open the journal for appending (a new one: its header first)."""
        if self._fd is not None or self.complete:
            return
        if self.journal.exists():
            self._fd = os.open(self.journal, os.O_WRONLY | os.O_APPEND | getattr(os, "O_NOFOLLOW", 0))
            return
        self._fd = os.open(self.journal, _FLAGS | os.O_APPEND, 0o666)
        header = {"observa": MAGIC, "digest": self.spec.digest, "designs": self.spec.designs,
                  "columns": list(self.spec.columns)}  # fmt: skip
        os.write(self._fd, (json.dumps(header, separators=(",", ":")) + "\n").encode())

    def append(self, first: int, rows: list) -> int:
        """Keep a chunk's rows (designs ``first`` on); designs already kept
        are dropped (a chunk a cluster ran twice).  Returns how many were new."""
        fresh = [r for r in rows if not self.done[r[0]]]
        if not fresh:
            return 0
        if len(fresh) != len(rows):  # keep each line a run of consecutive designs
            for r in fresh:
                self.append(r[0], [r])
            return len(fresh)
        line = json.dumps({"first": first, "rows": rows}, allow_nan=False, separators=(",", ":")) + "\n"
        os.write(self._fd, line.encode())
        os.fsync(self._fd)
        for r in rows:
            self.done[r[0]] = 1
        return len(rows)

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def finish(self) -> tuple:
        """Write the results file from the journal, in design order, with the
        ``pareto`` column; remove the journal.  Returns the front's rows and
        how many designs reach a σ for every target."""
        from observa.analysis.sweep.front import objectives, pareto

        self.close()
        spec = self.spec
        lines = _journal_lines(self.journal, spec)
        k = len(spec.targets)
        width = 1 + len(objectives(_Shape(spec), [1.0] * k))
        points = np.full((spec.designs, width), np.nan)
        offsets = []
        for offset, first, rows in lines:
            offsets.append((first, offset))
            for r in rows:
                sigma, seen = r[-2 * k: -k], r[-k:]
                goal = objectives(spec, sigma) if all(seen) else None
                if goal is not None:
                    points[r[0]] = [r[len(spec.vary) + 1], *goal]
        on_front = pareto(points)
        feasible = int(np.count_nonzero(~np.isnan(points).any(axis=1)))
        del points
        offsets.sort()
        front = []
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        fd = os.open(tmp, _FLAGS, 0o666)
        try:
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as out:
                writer = _Writer(out, self.path.suffix, spec)
                with open(self.journal, "rb") as journal:
                    for _, offset in offsets:
                        journal.seek(offset)
                        for r in json.loads(journal.readline())["rows"]:
                            full = [*r, bool(on_front[r[0]])]
                            writer.row(full)
                            if full[-1]:
                                front.append(full)
                writer.end()
                out.flush()
                os.fsync(out.fileno())
            os.replace(tmp, self.path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        self.journal.unlink()
        return tuple(front), feasible

    def front_of_complete(self) -> tuple:
        """The front rows of a complete results file (``--resume`` on a
        finished sweep), and how many designs reach every target."""
        k = len(self.spec.targets)
        rows = read_results(self.path, self.spec)
        return tuple(r for r in rows if r[-1]), sum(all(r[-1 - k: -1]) and None not in r[-1 - 2 * k: -1 - k]
                                                    for r in rows)


class _Shape:
    """A spec's targets and requirements alone (how many objectives it has)."""

    def __init__(self, spec):
        self.targets, self.max_sigma = spec.targets, spec.max_sigma


def open_store(path: str, spec, resume: bool) -> Store:
    """The store for ``-o path``, every refusal made before any work:
    a format observa does not write, a symbolic link, a journal without
    ``--resume`` or of another spec, a file that is not observa's."""
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix == ".parquet":
        raise StoreError(f"{path}: observa writes .csv or .json (parquet would need pyarrow, a dependency of "
                         f"its own); write {out.with_suffix('.csv').name} and convert it: "
                         f"pandas.read_csv('{out.with_suffix('.csv').name}').to_parquet('{out.name}')")  # fmt: skip
    if suffix not in FORMATS:
        raise StoreError(f"{path}: the results are .csv or .json, e.g. -o {out.with_suffix('.csv').name}")
    store = Store(out, spec, bytearray(spec.designs))
    for p in (out, store.journal):
        if p.is_symlink():
            raise StoreError(f"{p}: a symbolic link; observa does not write through one (give the real path)")
    if out.parent and not out.parent.is_dir():
        raise StoreError(f"{path}: no folder {out.parent}")
    if store.journal.exists():
        if not resume:
            kept = sum(len(rows) for _, _, rows in _journal_lines(store.journal, spec, header_only=True))
            raise StoreError(f"{store.journal}: an interrupted sweep is kept there ({kept:,} designs); add --resume "
                             "to finish it, or remove the file to start again")  # fmt: skip
        for _, _, rows in _journal_lines(store.journal, spec, store=store):
            for r in rows:
                store.done[r[0]] = 1
        return store
    if out.exists():
        if resume:
            read_results(out, spec)  # refuses a file that is not this spec's whole sweep
            store.complete = True
            store.done = bytearray(b"\x01" * spec.designs)
            return store
        if not _looks_ours(out):
            raise StoreError(f"{path}: exists and is not an observa sweep's results; not overwritten (remove it or "
                             "choose another -o)")  # fmt: skip
    if resume:
        store.notes.append(f"nothing to resume at {path}: the sweep started afresh")
    return store


def _journal_lines(path: Path, spec, header_only: bool = False, store: Store | None = None):
    """``[(offset, first, rows)]`` of a journal, checked against ``spec``;
    a torn last line is cut off (with a note in ``store``) or, reading
    only, skipped."""
    width = len(spec.columns) - 1
    with open(path, "rb") as f:
        data = f.read()
    end = data.rfind(b"\n") + 1
    if end < len(data):
        if store is not None:
            with open(path, "r+b") as f:
                f.truncate(end)
            store.notes.append(f"{path}: dropped a torn last line (the run was stopped while writing it)")
        data = data[:end]
    first_line = data.find(b"\n")
    try:
        header = json.loads(data[:first_line]) if first_line > 0 else None
    except ValueError:
        header = None
    if not isinstance(header, dict) or header.get("observa") != MAGIC:
        raise StoreError(f"{path}: not an observa sweep journal; not touched (remove it, or choose another -o)")
    if header.get("digest") != spec.digest:
        raise StoreError(f"{path}: a sweep of another spec, base layout or observa version; not resumed (remove it "
                         "to start again)")  # fmt: skip
    out = []
    offset = first_line + 1
    number = 1
    covered = bytearray(spec.designs)
    for line in data[first_line + 1:].splitlines(keepends=True):
        number += 1
        try:
            entry = json.loads(line)
            first, rows = entry["first"], entry["rows"]
            ok = (isinstance(first, int) and isinstance(rows, list) and rows
                  and all(isinstance(r, list) and len(r) == width and r[0] == first + j for j, r in enumerate(rows))
                  and 0 <= first and first + len(rows) <= spec.designs
                  and not any(covered[first: first + len(rows)]))  # fmt: skip
        except (ValueError, KeyError, TypeError):
            ok = False
        if not ok:
            raise StoreError(f"{path}: line {number} is not a chunk of this sweep (corrupt); not resumed, not "
                             "overwritten")  # fmt: skip
        covered[first: first + len(rows)] = b"\x01" * len(rows)
        out.append((offset, first, rows))
        offset += len(line)
    return out


class _Writer:
    """Rows out as CSV (a header line, then one line per design) or JSON
    (the spec's description, then ``"rows"``, one object per line)."""

    def __init__(self, out, suffix: str, spec):
        self.out, self.spec, self.json = out, spec, suffix.lower() == ".json"
        self.columns = spec.columns
        self.first = True
        if self.json:
            head = {"command": "sweep", "spec": spec.source, "base": spec.base_source, "designs": spec.designs,
                    "digest": spec.digest, "columns": list(self.columns), "targets": list(spec.targets),
                    "max_sigma": dict(spec.max_sigma)}  # fmt: skip
            text = json.dumps(head, separators=(", ", ": "))
            out.write(text[:-1] + ', "rows": [\n')
        else:
            self.csv = csv.writer(out, lineterminator="\n")
            self.csv.writerow(self.columns)

    def row(self, r: list) -> None:
        if self.json:
            text = json.dumps(dict(zip(self.columns, r)), allow_nan=False, separators=(", ", ": "))
            self.out.write(("" if self.first else ",\n") + text)
        else:
            self.csv.writerow([cell(v) for v in r])
        self.first = False

    def end(self) -> None:
        if self.json:
            self.out.write("\n]}\n")


def cell(value) -> str:
    """One CSV cell: numbers as Python writes them back exactly, booleans
    ``true``/``false``, lists as JSON, nothing for no σ.

    >>> [cell(v) for v in (3, 1e-07, True, None, [0.5, 0.0, -0.1], "x")]
    ['3', '1e-07', 'true', '', '[0.5, 0.0, -0.1]', 'x']
    """
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, (list, tuple)):
        return json.dumps(list(value))
    return str(value)


def _looks_ours(path: Path) -> bool:
    """The first line of an observa sweep's results (CSV or JSON)."""
    try:
        with open(path, "rb") as f:
            head = f.readline(65536).decode("utf-8")
    except (OSError, UnicodeDecodeError):
        return False
    if path.suffix.lower() == ".json":
        return head.startswith('{"command": "sweep"')
    return head.startswith("design,") and head.rstrip("\r\n").endswith(",pareto")


def read_results(path: Path, spec) -> list:
    """Every row of a finished results file of ``spec``, as written;
    :class:`StoreError` unless it is exactly this spec's whole sweep."""
    path = Path(path)
    columns = list(spec.columns)
    refuse = StoreError(f"{path}: not the whole results of this spec (another sweep's, or damaged); nothing to "
                        "resume from it, and it is not overwritten: remove it or choose another -o")  # fmt: skip
    rows = []
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(path.read_text(encoding="utf-8"))
            if data.get("digest") != spec.digest or data.get("columns") != columns:
                raise refuse
            rows = [[r[c] for c in columns] for r in data["rows"]]
            expected = [[cell(v) for v in r[: 1 + len(spec.vary)]] for r in rows]
        else:
            with open(path, encoding="utf-8", newline="") as f:
                reader = csv.reader(f)
                if next(reader) != columns:
                    raise refuse
                text = list(reader)
            expected = [r[: 1 + len(spec.vary)] for r in text]
            rows = [_parsed(r, spec) for r in text]
    except StoreError:
        raise
    except (OSError, ValueError, KeyError, TypeError, IndexError, StopIteration):
        raise refuse from None
    if len(rows) != spec.designs:
        raise refuse
    n = len(spec.vary)
    for d, got in enumerate(expected):
        values = _plain_values(spec, d)
        if got != [str(d)] + [cell(v) for v in values]:
            raise refuse
        rows[d][1: 1 + n] = values  # the values as the spec gives them (a CSV holds their text)
    return rows


def _plain_values(spec, d):
    from observa.analysis.sweep.designs import _plain

    return [_plain(v) for v in spec.values(d)]


def _parsed(r: list, spec) -> list:
    """A CSV row back as values (σ and booleans; the varied values as text)."""
    k, n = len(spec.targets), len(spec.vary)
    out = [int(r[0]), *r[1: 1 + n], float(r[1 + n])]
    out += [float(v) if v else None for v in r[2 + n: 2 + n + k]]
    out += [v == "true" for v in r[2 + n + k:]]
    if len(out) != len(spec.columns):
        raise ValueError("row length")
    return out


__all__ = ["FORMATS", "Store", "StoreError", "cell", "open_store", "read_results"]
