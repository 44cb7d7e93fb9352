"""numba's cache, apart from the kernels it holds: the compile options,
compiling a command's kernels ahead with one notice, one compile at a time,
and a cache dropped when code it inlined from another file changed.

The compiled modules (:mod:`observa.model.kernels`, the filter's loop in
:mod:`observa.filter.loop`) declare their kernels with :data:`jit` (called
from Python) and :data:`inner` (called from compiled code only: no wrappers
for Python or C to build and optimise), and call :func:`compile_ahead` and
:func:`forget_stale` with their own dispatchers: nothing here imports them.
"""

from __future__ import annotations

import contextlib
import hashlib
import sys
from pathlib import Path

from numba import njit

OPTIONS = dict(cache=True, fastmath={"reassoc", "contract"}, error_model="numpy")
jit = njit(**OPTIONS)
inner = njit(**OPTIONS, no_cpython_wrapper=True, no_cfunc_wrapper=True)

#: The argument types the Python callers pass: C-contiguous float64 arrays.
A1, A2 = "float64[::1]", "float64[:, ::1]"


def compile_ahead(todo, what: str, lock_at) -> None:
    """Compile (or load from numba's cache) each ``(dispatcher, types,
    seconds)`` of ``todo``, and when any is not in the cache, say on stderr
    that this installation compiles ``what`` once (about the sum of their
    ``seconds``), before it does.  Each under :func:`compile_lock` on
    ``lock_at``'s cache directory, taken for one kernel at a time: a process
    that waits for another's long compile (the filter's) gets the lock
    between two, to load what it needs once that is in the cache.  (Loads
    stay under the lock: a load that misses, the entry dropped meanwhile,
    compiles and saves, which is what the lock is for.)  Nothing happens
    under ``NUMBA_DISABLE_JIT`` (no dispatchers)."""
    todo = [(d, tuple(_numba_type(t) for t in types), seconds) for d, types, seconds in todo]
    if not all(hasattr(d, "overloads") for d, _, _ in todo):
        return
    todo = [(d, sig, seconds) for d, sig, seconds in todo if sig not in d.overloads]
    said = False
    for i, (d, sig, _) in enumerate(todo):
        with compile_lock(lock_at):
            if not said and not cached(d, sig):  # the rest's figure, once, as the first is compiled
                cold = sum(s for other, types, s in todo[i:] if not cached(other, types))
                print(f"observa: compiling {what} once for this installation (about {max(1, round(cold))} s)...",
                      file=sys.stderr, flush=True)  # fmt: skip
                said = True
            d.compile(sig)


@contextlib.contextmanager
def compile_lock(dispatcher):
    """Hold an exclusive lock on the numba cache directory of ``dispatcher``.

    Two processes that start on a cold cache at once (parallel test workers,
    two commands after an install) would otherwise both compile, and numba
    gives a new entry the first free data file number without a lock, so
    two different signatures of one function saved at once can leave the
    index naming the other's code.  With the lock the second waits, then
    loads what the first compiled.  No lock where there is no ``fcntl`` or
    the directory is not writable: numba's own behaviour then."""
    try:
        import fcntl

        path = Path(dispatcher._cache._cache_path)
        path.mkdir(parents=True, exist_ok=True)
        handle = open(path / "kernels.compile.lock", "a")  # noqa: SIM115 - closed below
    except (ImportError, AttributeError, OSError):  # no fcntl, NUMBA_DISABLE_JIT or numba's API moved, read-only
        yield
        return
    try:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield
    finally:
        handle.close()  # releases the lock


def _numba_type(name: str):
    from numba import types

    if name.startswith("float64["):
        return types.float64[::1] if name == A1 else types.float64[:, ::1]
    return getattr(types, name)


def cached(dispatcher, sig) -> bool:
    """Whether numba's cache holds ``dispatcher`` compiled for ``sig`` (its
    index file lists the signature for this source and machine).  True when
    it cannot tell: then nothing is said."""
    try:
        cache = dispatcher._cache
        return cache._index_key(sig, dispatcher.targetctx.codegen()) in cache._cache_file._load_index()
    except Exception:  # noqa: BLE001 - numba's private cache API changed, or no cache
        return True


def forget_stale(dispatcher, module: str, sources) -> None:
    """Drop ``module``'s cached compilations when any file of ``sources``
    changed.

    numba keys a cached function by the source of its own file, but a
    compiled function inlines what it calls from other files (the generated
    feature map, the model's kernels): after ``tools/generate.py``, an edit
    or a checkout changes one of those, the caller would go on loading the
    old code from the cache, silently (a new feature group moved ``p_z``,
    and the local view lost it).  A note of the sources' hash beside the
    cache (``dispatcher``'s directory, ``module`` the file's stem) tells;
    when it differs, the module's cache indexes are removed and its kernels
    compile afresh, once."""
    try:
        cache_dir = Path(dispatcher._cache._cache_path)
    except AttributeError:  # NUMBA_DISABLE_JIT, or numba's private cache API changed
        return
    digest = hashlib.sha256(b"".join(Path(s).read_bytes() for s in sources)).hexdigest()
    note = cache_dir / f"{module}.sources.sha256"
    try:
        if note.exists() and note.read_text() == digest:
            return
        for index in cache_dir.glob(f"{module}.*.nbi"):
            index.unlink(missing_ok=True)
        cache_dir.mkdir(parents=True, exist_ok=True)
        note.write_text(digest)
    except OSError:  # a read-only cache: numba then keeps its own elsewhere
        return
