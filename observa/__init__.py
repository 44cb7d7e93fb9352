"""observa: what a sensor layout can and cannot know, before you build it.

The import package and the command are ``observa``; the distribution on an
index is ``observa-sensors`` (the name ``observa`` belongs to an unrelated
project).

Importing observa before numpy pins BLAS to one thread (see
:mod:`observa.threads`) unless the environment already sets a count.

The names scripts and notebooks need most are here, loaded on first use
(so that ``import observa`` stays light):

>>> import observa
>>> lay = observa.layout_from_dict({"sensors": [{"type": "gyroscope", "bias": True},
...                                            {"type": "magnetometer"}]})
>>> observa.analyze(lay, "dynamic").tier["b_gyroscope1_z"]
'any_motion'
"""

import os as _os
import sys as _sys

__version__ = "0.1.0"

#: The thread-count variables the BLAS builds numpy ships with read once, when
#: they load.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

# observa's matrices are tens of rows: a second BLAS thread has nothing to
# do, and on a busy machine its spinning made the suite 3x slower.  Set
# before numpy loads or not at all: afterwards the variables no longer act
# and would only leak into child processes.  A value the user set stays.
if "numpy" not in _sys.modules:
    for _name in BLAS_THREAD_VARIABLES:
        _os.environ.setdefault(_name, "1")


#: ``observa.NAME`` -> the module that holds it (imported on first use).
_API = {
    "load_layout": "observa.layout",
    "layout_from_dict": "observa.layout",
    "Layout": "observa.layout",
    "analyze": "observa.analysis.views",
    "VIEWS": "observa.analysis.views",
    "analyze_deps": "observa.analysis.deps",
    "minimum_for_type": "observa.analysis.minimum",
    "minimum_for_layout": "observa.analysis.minimum",
    "verify": "observa.filter.verify",
    "bound_over_time": "observa.filter.bound",
    "to_json": "observa.cli.commands",
    "schema": "observa.cli.commands",
}


def __getattr__(name: str):
    import importlib

    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    if name == "threads":  # observa.threads.one_blas_thread(), as the README shows
        return importlib.import_module("observa.threads")
    raise AttributeError(f"module 'observa' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_API])
