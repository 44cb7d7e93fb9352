"""The benchmarks' figures for two trees in one run: after / before ratios.

Run from the repository root (FilterPy for the verify group, benchmark only):

    OPENBLAS_NUM_THREADS=1 python bench/compare.py --before /path/to/old/checkout \
        [--after PATH] [--groups process,core,why,verify,cold,sympy,rss] [--json OUT]

Each measurement runs in child processes with ``PYTHONPATH`` set to one tree
and that tree as the working directory, the two trees alternating (the order
flipped every round) so that both see the same load; every figure is the
median over rounds.  Nothing is re-implemented: the in-process figures call
the functions of each tree's own ``bench/bench_core.py``, ``bench_why.py`` and
``bench_verify.py`` (which differ between the trees only in their import
paths, e.g. ``observa.rank`` before the redesign and ``observa.analysis.rank``
after), and the whole-process figures time the same commands the scripts
time (the console script beside this interpreter, or ``python -m observa``
for ``verify``), against the same baselines run in the same rounds.

Groups:

- ``process``: ``observa rank robosub``, ``--help``, ``--version``, ``rank
  --view dynamic``, ``rank`` of a symbolic layout, ``minimum depth`` (whole
  process, against ``python -c "import numpy, sympy"`` / ``"import sympy"``);
- ``core``: bench_core's in-process figures (robosub, 200 accelerometers with
  and without bias, one 600x621 SVD);
- ``why``: bench_why's generic ranks and ``deps`` against the naive loop;
- ``verify``: bench_verify's steps/s (observa, FilterPy, numpy loop), the
  first ``dynamic`` view in process, and ``observa verify robosub`` warm;
- ``cold``: ``observa verify robosub`` with an empty ``NUMBA_CACHE_DIR``
  (a fresh directory per run: the first run of an installation);
- ``sympy``: sympy's ``Matrix.rank()`` on the 9x21 symbolic matrix (capped);
- ``rss``: peak RSS of ``observa rank robosub`` in process.

numba keeps its cache beside each tree's source: the driver runs every
child once before timing (warming both trees), and ``verify`` (warm) uses a
per-tree cache directory filled by that first run.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import common  # bench/common.py: bench/ is on the path of a script run from it
from pathlib import Path

HERE = Path(__file__).resolve()
ROOT = HERE.parent.parent
BASE_ENV = {k: v for k, v in os.environ.items() if k not in ("PYTHONDONTWRITEBYTECODE", "PYTHONPATH")}
BASE_ENV["OPENBLAS_NUM_THREADS"] = "1"
GROUPS = ("process", "core", "why", "verify", "cold", "sympy", "rss")

SYMBOLIC = common.SYMBOLIC


# --------------------------------------------------------------------------- child side


def probe(group: str, tree: Path, cap: float) -> dict:
    """One child's figures for ``group``, from ``tree``'s own bench scripts."""
    sys.path[0:1] = [str(tree / "bench"), str(tree)]
    import observa

    assert Path(observa.__file__).resolve().is_relative_to(tree.resolve()), observa.__file__
    out: dict = {"observa": observa.__file__}
    if group == "core":
        import bench_core as b

        out["robosub_rank"], out["svd_600x621"] = b.in_process_reference()
        out["large200"], _, out["large200_states"] = b.in_process_large(bias=False)
        out["large200_bias"], _, out["large200_bias_states"] = b.in_process_large(bias=True)
    elif group == "why":
        import bench_why as b

        three = b.symbolic_sensors(3)
        b.build_emission(three)
        out["generic3"] = b.median_time(lambda: b.generic_rank(b.build_emission(three)))
        many = b.symbolic_sensors(64, ("accelerometer", "accelerometer", "gyroscope", "depth"), bias_every=3)
        out["generic64"] = b.median_time(lambda: b.generic_rank(b.build_emission(many)), n=3)
        out["generic64_shape"] = list(b.build_emission(many).shape)
        H = b.build_emission(b.load_layout(tree / "layouts" / "robosub.toml")).numeric()
        fast, slow = b.removal_drops(b.structure(H)), b.removal_drops_naive(H)
        out["deps_same"] = fast[0].tolist() == slow[0].tolist() and fast[1] == slow[1]
        out["deps_fast"] = b.median_time(lambda: b.removal_drops(b.structure(H)))
        out["deps_naive"] = b.median_time(lambda: b.removal_drops_naive(H), n=3)
    elif group == "sympy":
        import bench_why as b

        three = b.symbolic_sensors(3)
        b.build_emission(three)
        out["generic3"] = b.median_time(lambda: b.generic_rank(b.build_emission(three)))
        out["sympy_rank"], out["sympy_finished"] = b.sympy_rank_seconds(cap)
    elif group == "verify":
        import numpy as np

        import bench_verify as b

        lay = b.load_layout(tree / "layouts" / "robosub.toml")
        model = b.PhysicalModel.of(lay)
        rec = b.record(lay, b.Motion.named("excite", 0), 20.0, 100.0)
        sigma0 = b.prior_sigma(model)
        x0, P0 = rec.truth[0] + 0.5 * sigma0, np.diag(sigma0**2)
        b.run_filter(model, rec.times[:3], rec.readings[:3], rec.noise, rec.truth[:3], x0, P0)
        ours, theirs, plain = [], [], []
        for _ in range(3):
            start = time.perf_counter()
            b.run_filter(model, rec.times, rec.readings, rec.noise, rec.truth, x0, P0)
            ours.append(len(rec.times) / (time.perf_counter() - start))
            theirs.append(b.filterpy_steps(model, rec, x0, P0))
            plain.append(b.numpy_steps(model, rec, x0, P0))
        out["ekf_observa"] = statistics.median(ours)
        out["ekf_filterpy"] = statistics.median(theirs)
        out["ekf_numpy"] = statistics.median(plain)
        start = time.perf_counter()
        b.analyze_view(lay, "dynamic")
        out["dynamic_first"] = time.perf_counter() - start
    elif group == "rss":
        import bench_core as b

        out["rss_rank"] = b.peak_rss_mb(
            "from observa.cli import main\ntry:\n    main(['rank', 'layouts/robosub.toml', '--quiet'])\n"
            "except SystemExit:\n    pass"
        )
        out["rss_import"] = b.peak_rss_mb("import numpy, sympy")
    else:
        raise SystemExit(f"unknown group {group}")
    # An editable install's finder serves a submodule the tree lacks from the
    # installed checkout: every observa module must have come from ``tree``.
    leaked = sorted(name for name, m in list(sys.modules.items()) if name.split(".")[0] == "observa"
                    and getattr(m, "__file__", None) and not Path(m.__file__).resolve().is_relative_to(tree.resolve()))
    if leaked:
        raise SystemExit(f"modules from outside {tree}: {leaked}")
    return out


# --------------------------------------------------------------------------- driver side


def tree_env(tree: Path, **extra) -> dict:
    return {**BASE_ENV, "PYTHONPATH": str(tree), **extra}


def run_child(group: str, tree: Path, cap: float) -> dict:
    cmd = [sys.executable, str(HERE), "--probe", group, "--tree", str(tree), "--sympy-cap", str(cap)]
    out = subprocess.run(cmd, cwd=tree, env=tree_env(tree), capture_output=True, text=True)
    if out.returncode:
        raise RuntimeError(f"{group} in {tree}: exit {out.returncode}\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def timed(cmd, cwd, env) -> dict:
    """Wall seconds (the figure) and the child's CPU seconds (user + system:
    less at the mercy of a loaded machine's scheduler, to tell noise from cause)."""
    wall, cpu = common.wall_and_cpu(cmd, cwd, env)
    return {"wall": wall, "cpu": cpu}


def rounds(jobs: dict, n: int, warm: bool = True) -> dict:
    """``jobs``: label -> zero-argument callable returning a float or a dict.
    One warm-up each, then ``n`` rounds with the order rotated every round.
    Returns label -> list of samples."""
    labels = list(jobs)
    if warm:
        for label in labels:
            jobs[label]()
    samples: dict = {label: [] for label in labels}
    for i in range(n):
        order = labels[i % len(labels):] + labels[: i % len(labels)]
        if i % 2:
            order.reverse()
        for label in order:
            samples[label].append(jobs[label]())
    return samples


def med(samples: list, key: str | None = None) -> float:
    return statistics.median([s[key] for s in samples] if key else samples)


def paired(before: list, after: list, field: str | None = None) -> list:
    """after_i / before_i of the samples taken in the same round."""
    get = (lambda x: x[field]) if field else (lambda x: x)
    try:
        return [get(a) / get(b) for a, b in zip(after, before) if not isinstance(get(b), (bool, str, list))]
    except (TypeError, ZeroDivisionError):
        return []


def loadavg() -> str:
    return "/".join(f"{v:.2f}" for v in os.getloadavg())


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--before", type=Path, default=None)
    p.add_argument("--after", type=Path, default=ROOT)
    p.add_argument("--groups", default=",".join(g for g in GROUPS if g not in ("cold", "sympy")))
    p.add_argument("-n", type=int, default=0, help="rounds (default: per group)")
    p.add_argument("--cases", default="", help="process group only: these commands (e.g. '--help,--version')")
    p.add_argument("--sympy-cap", type=float, default=60.0)
    p.add_argument("--json", type=Path, default=None, help="append the raw samples here")
    p.add_argument("--probe", default=None, help=argparse.SUPPRESS)
    p.add_argument("--tree", type=Path, default=None, help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.probe:
        print(json.dumps(probe(args.probe, args.tree.resolve(), args.sympy_cap)))
        return 0
    if args.before is None:
        p.error("--before PATH (a checkout of the older tree) is required")
    trees = {"before": args.before.resolve(), "after": args.after.resolve()}
    for name, tree in trees.items():
        out = subprocess.run([sys.executable, "-c", "import observa; print(observa.__file__)"],
                             cwd=tree, env=tree_env(tree), capture_output=True, text=True, check=True)  # fmt: skip
        print(f"{name}: {tree} (imports {out.stdout.strip()})")
    exe = Path(sys.executable).parent / "observa"
    obs = [str(exe)] if exe.exists() else [sys.executable, "-m", "observa"]
    record: dict = {"date": time.strftime("%Y-%m-%d %H:%M"), "trees": {k: str(v) for k, v in trees.items()}}
    rows = []  # (figure, before, after, unit, higher_is_better)

    def row(figure, b, a, unit="s", higher_better=False):
        rows.append((figure, b, a, unit, higher_better))
        ratio = a / b
        worse = ratio < 1 / 1.1 if higher_better else ratio > 1.1
        print(f"  {figure:58s} {b:10.4g} {a:10.4g} {unit:5s} after/before {ratio:5.2f} {'WORSE' if worse else 'ok'}",
              flush=True)  # fmt: skip

    for group in args.groups.split(","):
        t0, load0 = time.perf_counter(), loadavg()
        print(f"[{group}] load {load0}", flush=True)
        if group == "process":
            n = args.n or 11
            with tempfile.TemporaryDirectory() as tmp:
                sym = Path(tmp) / "symbolic.toml"
                sym.write_text(SYMBOLIC)
                cases = [
                    ("rank robosub", ["rank", "layouts/robosub.toml"], "import numpy, sympy"),
                    ("--help", ["--help"], "import sympy"),
                    ("--version", ["--version"], "import sympy"),
                    ("rank --view dynamic robosub", ["rank", "layouts/robosub.toml", "--view", "dynamic"], None),
                    ("rank symbolic layout", ["rank", str(sym)], "import numpy, sympy"),
                    ("minimum depth", ["minimum", "depth"], "import numpy, sympy"),
                ]
                if args.cases:
                    cases = [c for c in cases if c[0] in args.cases.split(",")]
                for name, argv, base in cases:
                    jobs = {k: (lambda t=t: timed(obs + argv, t, tree_env(t))) for k, t in trees.items()}
                    if base:
                        jobs["base"] = lambda base=base: timed([sys.executable, "-c", base], trees["after"], BASE_ENV)
                    s = rounds(jobs, n)
                    record[f"process:{name}"] = s
                    row(f"`observa {name}`, whole process", med(s["before"], "wall"), med(s["after"], "wall"))
                    row("  ... CPU (user + system)", med(s["before"], "cpu"), med(s["after"], "cpu"))
                    if base:
                        row(f"  ... / `python -c \"{base}\"`", med(s["before"], "wall") / med(s["base"], "wall"),
                            med(s["after"], "wall") / med(s["base"], "wall"), "x")  # fmt: skip
        elif group in ("core", "why", "verify", "rss", "sympy"):
            n = args.n or {"core": 5, "why": 5, "verify": 5, "rss": 3, "sympy": 1}[group]
            s = rounds({k: (lambda t=t: run_child(group, t, args.sympy_cap)) for k, t in trees.items()}, n,
                       warm=group != "sympy")  # fmt: skip
            record[group] = s
            B, A = s["before"], s["after"]
            if group == "core":
                row("robosub analyze_rank, in process, warm", med(B, "robosub_rank"), med(A, "robosub_rank"))
                row("200 accelerometers: analyze_rank, in process", med(B, "large200"), med(A, "large200"))
                row("  ... / one 600x621 SVD", med(B, "large200") / med(B, "svd_600x621"),
                    med(A, "large200") / med(A, "svd_600x621"), "x")  # fmt: skip
                row("200 biased accelerometers: analyze_rank", med(B, "large200_bias"), med(A, "large200_bias"))
                row("one 600x621 SVD (baseline, same process)", med(B, "svd_600x621"), med(A, "svd_600x621"))
            elif group == "why":
                row("generic rank, 3 symbolic accelerometers", med(B, "generic3"), med(A, "generic3"))
                row(f"generic rank, 64 symbolic sensors {A[0]['generic64_shape']}", med(B, "generic64"),
                    med(A, "generic64"))  # fmt: skip
                row("deps robosub: one factorization", med(B, "deps_fast"), med(A, "deps_fast"))
                row("deps robosub: naive loop", med(B, "deps_naive"), med(A, "deps_naive"))
                row("deps speed-up (naive / fast)", med(B, "deps_naive") / med(B, "deps_fast"),
                    med(A, "deps_naive") / med(A, "deps_fast"), "x", True)  # fmt: skip
                print(f"  same answers: before {all(x['deps_same'] for x in B)}, after {all(x['deps_same'] for x in A)}")
            elif group == "verify":
                row("EKF steps/s, observa (compiled)", med(B, "ekf_observa"), med(A, "ekf_observa"), "1/s", True)
                row("EKF steps/s, FilterPy on the same model", med(B, "ekf_filterpy"), med(A, "ekf_filterpy"),
                    "1/s", True)  # fmt: skip
                row("  observa / FilterPy", med(B, "ekf_observa") / med(B, "ekf_filterpy"),
                    med(A, "ekf_observa") / med(A, "ekf_filterpy"), "x", True)  # fmt: skip
                row("EKF steps/s, numpy reference loop", med(B, "ekf_numpy"), med(A, "ekf_numpy"), "1/s", True)
                row("dynamic view of robosub, first call in process", med(B, "dynamic_first"),
                    med(A, "dynamic_first"))  # fmt: skip
            elif group == "rss":
                row("peak RSS, observa rank robosub", med(B, "rss_rank"), med(A, "rss_rank"), "MB")
                row("peak RSS, import numpy, sympy (baseline)", med(B, "rss_import"), med(A, "rss_import"), "MB")
            else:
                b, a = B[0], A[0]
                print(f"  sympy Matrix.rank(): before {b['sympy_rank']:.1f} s (finished {b['sympy_finished']}), "
                      f"after {a['sympy_rank']:.1f} s (finished {a['sympy_finished']})")
                row("sympy rank / generic rank (3 accelerometers)", b["sympy_rank"] / b["generic3"],
                    a["sympy_rank"] / a["generic3"], "x", True)  # fmt: skip
        elif group in ("verify-cmd", "cold"):
            pass
        else:
            p.error(f"unknown group {group}")
        if group in ("verify", "cold"):
            cold = group == "cold"
            n = args.n or (3 if cold else 5)
            with tempfile.TemporaryDirectory() as tmp:
                caches = {k: Path(tmp) / k for k in trees}

                def verify(t, k):
                    cache = Path(tempfile.mkdtemp(dir=tmp)) if cold else caches[k]
                    cmd = [sys.executable, "-m", "observa", "verify", "layouts/robosub.toml", "--quiet"]
                    wall, cpu = common.wall_and_cpu(cmd, t, tree_env(t, NUMBA_CACHE_DIR=str(cache)), ok=(0, 1))
                    return {"wall": wall, "cpu": cpu}

                s = rounds({k: (lambda t=t, k=k: verify(t, k)) for k, t in trees.items()}, n, warm=not cold)
            record[f"verify:{'cold' if cold else 'warm'}"] = s
            what = "first run of an installation (empty numba cache)" if cold else "warm"
            row(f"`observa verify robosub`, {what}", med(s["before"], "wall"), med(s["after"], "wall"))
            row("  ... CPU (user + system)", med(s["before"], "cpu"), med(s["after"], "cpu"))
        record[f"load:{group}"] = [load0, loadavg()]
        print(f"[{group}] {time.perf_counter() - t0:.0f} s, load {load0} -> {loadavg()}", flush=True)
    record["rows"] = rows
    print("\nafter / before paired within each round (the two trees run back to back: a load that drifts"
          " between rounds cancels), median and range:")
    for key, s in record.items():
        if isinstance(s, dict) and isinstance(s.get("before"), list):
            for field in s["before"][0] if isinstance(s["before"][0], dict) else [None]:
                pr = paired(s["before"], s["after"], field)
                if pr:
                    print(f"  {key + (':' + field if field else ''):50s} {statistics.median(pr):6.3f}"
                          f"  ({min(pr):.2f}-{max(pr):.2f}, n={len(pr)})")
    if args.json:
        with args.json.open("a") as f:
            f.write(json.dumps(record) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
