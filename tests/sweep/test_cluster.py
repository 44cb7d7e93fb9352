"""observa sweep on dask.distributed: the same results in one process, on
a LocalCluster and on a cluster joined by address, a killed worker's
designs computed elsewhere exactly once, and the safe defaults (loopback
only, no dashboard, nothing left running).  One LocalCluster and one
`dask scheduler` with two `dask worker` processes for the whole module,
started side by side."""

from __future__ import annotations

import importlib.util
import os
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import psutil
import pytest
from sweep_specs import SPEC, write_spec
from helpers import run_cli

from observa.analysis.sweep import open_store, read_spec, run_sweep
from observa.cluster import Where, runner
from observa.model import kernels

# one xdist worker runs the module (its clusters start once); dask is imported there only
pytestmark = [pytest.mark.xdist_group("cluster"),
              pytest.mark.skipif(importlib.util.find_spec("distributed") is None, reason="no dask.distributed")]

#: 10 depth grades × 2 gyroscope grades × 2 positions: 40 designs, a few ms each
WIDE = SPEC.replace("values = [0.001, 0.005, 0.02]\ncost = [400, 160, 40]",
                    "values = [0.001, 0.002, 0.003, 0.005, 0.007, 0.01, 0.015, 0.02, 0.03, 0.05]\n"
                    "cost = [400, 300, 250, 160, 120, 90, 70, 40, 30, 20]") + """
[[vary]]
sensor = "d3"
key = "position"
values = [[0.1, -0.2, -0.12], [0.0, -0.3, -0.12]]
cost = [0, 10]
"""


@pytest.fixture(scope="module")
def booting(tmp_path_factory):
    """Real `dask scheduler` and two `dask worker` processes on 127.0.0.1,
    started (not yet waited for), and killed after.  Workers without a
    nanny: each is one process (a nanny is one more, and one that starts a
    new worker when the kill test kills one: 3 s of CPU for nothing)."""
    folder = tmp_path_factory.mktemp("cluster")
    file = folder / "scheduler.json"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    # --no-dashboard still serves HTTP (health, metrics) on every interface: keep it on loopback too
    procs = [subprocess.Popen([*dask, "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--dashboard-address",
                               "127.0.0.1:0", "--scheduler-file", str(file)], **quiet)]  # fmt: skip
    procs += [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file", str(file),
                                "--no-nanny", "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard",
                                "--dashboard-address", "127.0.0.1:0"], **quiet)  # fmt: skip
              for _ in range(2)]
    try:
        yield file, procs
    finally:
        for p in procs:  # nothing of theirs is worth a graceful close: stop them now
            p.kill()
        for p in procs:
            p.wait(timeout=10)
        assert all(p.returncode is not None for p in procs)


@pytest.fixture(scope="module")
def local(booting):
    """A LocalCluster of two single-threaded worker processes (the joined
    cluster's processes boot meanwhile, on the other core)."""
    with runner(Where(workers=2), (kernels.ready,)) as run:
        yield run


@pytest.fixture(scope="module")
def joined(booting):
    """``(address, processes)`` of the running `dask scheduler` and its two workers."""
    from distributed import Client

    file, procs = booting
    deadline = time.monotonic() + 60
    while not file.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    with Client(scheduler_file=str(file), timeout=30, set_as_default=False) as client:
        client.wait_for_workers(2, timeout=60)
        address = client.scheduler.address
    return address, procs


def sweep(spec_path, out, where, progress=None):
    spec = read_spec(str(spec_path))
    return run_sweep(spec, open_store(str(out), spec, resume=False), where, progress=progress)


def test_one_process_a_local_cluster_and_a_joined_one_agree_byte_for_byte(tmp_path, local, joined):
    spec_path = write_spec(tmp_path, WIDE)
    serial = sweep(spec_path, tmp_path / "serial.csv", Where(workers=0))
    on_local = sweep(spec_path, tmp_path / "local.csv", local)
    on_joined = sweep(spec_path, tmp_path / "joined.csv", Where(scheduler=joined[0]))
    assert serial.where == "in this process" and "2 dask worker processes" in on_local.where
    assert "dask cluster at tcp://127.0.0.1:" in on_joined.where
    text = (tmp_path / "serial.csv").read_bytes()
    assert text.count(b"\n") == 41
    assert (tmp_path / "local.csv").read_bytes() == text and (tmp_path / "joined.csv").read_bytes() == text


def test_a_killed_worker_loses_no_design_and_repeats_none(tmp_path, joined):
    from distributed import Client

    spec_path = write_spec(tmp_path, WIDE.replace("[[0.1, -0.2, -0.12], [0.0, -0.3, -0.12]]",
                                                  "[[0.1, -0.2, -0.12], [0.0, -0.3, -0.12], [0.1, -0.3, -0.1], "
                                                  "[0.2, -0.2, -0.1], [0.2, -0.3, -0.1]]")
                           .replace("cost = [0, 10]", "cost = [0, 10, 20, 30, 40]"))  # 100 designs
    with Client(joined[0], set_as_default=False, timeout=10) as client:
        pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    seen = []

    def progress(kept, total):  # the first chunk back from the cluster: kill one of its two workers
        seen.append(kept)
        if len(seen) == 4:
            os.kill(victim, signal.SIGKILL)

    report = sweep(spec_path, tmp_path / "r.csv", Where(scheduler=joined[0]), progress=progress)
    assert not psutil.pid_exists(victim) or psutil.Process(victim).status() == psutil.STATUS_ZOMBIE
    assert len(seen) > 4  # the sweep went on after the kill
    lines = (tmp_path / "r.csv").read_text().splitlines()[1:]
    assert [int(line.split(",")[0]) for line in lines] == list(range(100))  # every design exactly once
    sweep(spec_path, tmp_path / "serial.csv", Where(workers=0))
    assert (tmp_path / "r.csv").read_bytes() == (tmp_path / "serial.csv").read_bytes()
    assert report.computed == 100


def test_the_local_cluster_listens_on_loopback_only_and_serves_no_dashboard(local):
    pids = {os.getpid(), *local.client.run(os.getpid).values()}  # the scheduler and nannies here, the workers
    listening = [c.laddr for c in psutil.net_connections("inet")
                 if c.status == psutil.CONN_LISTEN and c.pid in pids]  # fmt: skip
    assert listening and all(a.ip == "127.0.0.1" for a in listening), listening
    # the HTTP servers dask keeps (scheduler and workers) answer no route: no dashboard page, no metrics
    http = [port for sock in local.cluster.scheduler.http_server._sockets.values() for port in [sock.getsockname()[1]]]
    http += list(local.client.run(lambda dask_worker: dask_worker.http_server.port).values())
    assert http
    for port in http:
        for route in ("/status", "/health", "/metrics"):
            with pytest.raises(urllib.error.HTTPError) as caught:
                urllib.request.urlopen(f"http://127.0.0.1:{port}{route}", timeout=5)
            assert caught.value.code == 404


def test_the_local_clusters_workers_fork_with_the_kernels_loaded(local):
    """The forkserver they fork from (started by this process's first
    LocalCluster: the suite starts no other) called ``kernels.ready`` once,
    so no worker spends its own 0.9 s loading them from numba's cache; the
    caller's environment does not keep the list."""
    from observa.cluster import warm

    loaded = local.client.run(lambda: (warm.loaded, warm.by != os.getpid()))  # loaded before the fork
    assert len(loaded) == 2 and all(v == ([["observa.model.kernels", "ready", []]], True) for v in loaded.values()), loaded
    assert warm.VARIABLE not in os.environ
    from functools import partial

    from observa.cluster.ondask import _named
    from observa.filter import loop

    assert _named(partial(loop.ready, "filter")) == ["observa.filter.loop", "ready", ["filter"]]  # sigma sweeps, --runs


def test_an_unreachable_scheduler_is_refused_before_any_work(tmp_path, monkeypatch):
    import socket

    import observa.cluster

    monkeypatch.setattr(observa.cluster, "CONNECT_SECONDS", 0.5)
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spec_path = write_spec(tmp_path)
    r = run_cli("sweep", str(spec_path), "-o", str(tmp_path / "r.csv"), "--scheduler", f"tcp://127.0.0.1:{port}")
    assert r.returncode == 2 and f"scheduler tcp://127.0.0.1:{port}: no dask scheduler answered within 0.5 s" in r.stderr
    assert list(Path(tmp_path).glob("r.csv*")) == []


def test_without_dask_the_workers_are_a_process_pool(tmp_path, monkeypatch):
    import observa.cluster

    monkeypatch.setattr(observa.cluster, "have_dask", lambda: False)
    spec_path = write_spec(tmp_path, WIDE)
    pooled = sweep(spec_path, tmp_path / "pool.csv", Where(workers=2))
    assert pooled.where.startswith("on 2 worker processes (a pool")
    sweep(spec_path, tmp_path / "serial.csv", Where(workers=0))
    assert (tmp_path / "pool.csv").read_bytes() == (tmp_path / "serial.csv").read_bytes()
    r = run_cli("sweep", str(spec_path), "--scheduler", "tcp://127.0.0.1:8786")
    assert r.returncode == 2 and "pip install 'observa-sensors[cluster]'" in r.stderr
