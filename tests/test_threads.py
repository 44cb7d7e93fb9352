"""BLAS threads: importing observa pins them to one unless the user chose."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy  # noqa: F401  (threadpoolctl sees a BLAS only once it is loaded)
from threadpoolctl import threadpool_info

from observa import BLAS_THREAD_VARIABLES

REPORT = (
    "import json, os, sys\n"
    "{before}"
    "import observa\n"
    "import numpy\n"
    "from threadpoolctl import threadpool_info\n"
    "blas = [i['num_threads'] for i in threadpool_info() if i['user_api'] == 'blas']\n"
    "print(json.dumps({{'env': {{v: os.environ.get(v) for v in observa.BLAS_THREAD_VARIABLES}}, 'blas': blas}}))\n"
)


def child(set_vars: dict, before: str = "") -> dict:
    """What a fresh interpreter sees after ``import observa``, started with
    the BLAS variables unset except ``set_vars``."""
    env = {k: v for k, v in os.environ.items() if k not in BLAS_THREAD_VARIABLES}
    done = subprocess.run([sys.executable, "-c", REPORT.format(before=before)], capture_output=True, text=True,
                          env={**env, **set_vars}, check=True)  # fmt: skip
    return json.loads(done.stdout)


def test_import_sets_one_thread_when_unset():
    seen = child({})
    assert seen["env"] == {v: "1" for v in BLAS_THREAD_VARIABLES}
    assert seen["blas"] and set(seen["blas"]) == {1}


def test_import_leaves_a_users_count_alone():
    seen = child({"OPENBLAS_NUM_THREADS": "2"})
    assert seen["env"] == {"OPENBLAS_NUM_THREADS": "2", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    assert set(seen["blas"]) == {2}


def test_numpy_imported_first_is_left_to_the_user():
    # the variables would no longer act, only leak into child processes
    seen = child({}, before="import numpy\n")
    assert seen["env"] == {v: None for v in BLAS_THREAD_VARIABLES}


def test_one_blas_thread_limits_and_restores():
    code = (
        "import numpy\n"
        "from threadpoolctl import threadpool_info\n"
        "from observa.threads import one_blas_thread\n"
        "def counts(): return [i['num_threads'] for i in threadpool_info() if i['user_api'] == 'blas']\n"
        "before = counts()\n"
        "with one_blas_thread(): inside = counts()\n"
        "print(before, inside, counts())\n"
    )
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "2"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert done.stdout == "[2] [1] [2]\n"


def test_the_suite_runs_with_one_blas_thread_unless_told_otherwise():
    blas = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    assert blas and set(blas) == {int(os.environ["OPENBLAS_NUM_THREADS"])}
