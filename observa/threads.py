"""BLAS threads: one for observa's small matrices.

``import observa`` sets ``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` and
``MKL_NUM_THREADS`` to ``1`` when they are unset and numpy is not imported
yet (the command line, a script that imports observa first).  A count the
user set is left alone.  The variables are process-wide: programs started
from this process inherit them, and numpy imported later in the same
session gets one BLAS thread too.

When numpy was imported first (a notebook), the variables no longer act
and observa does not change the session's thread pools behind its back:
the user decides, for observa's calls only, with :func:`one_blas_thread`.

>>> from observa.threads import one_blas_thread
>>> with one_blas_thread():
...     pass
"""

from __future__ import annotations

from contextlib import contextmanager


@contextmanager
def one_blas_thread():
    """BLAS limited to one thread inside the block (threadpoolctl), restored
    after it.

    For a session that imported numpy before observa::

        with one_blas_thread():
            report = analyze(layout, "dynamic")
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        yield
