"""Benchmark: wall time of a sweep preset with 1 and with 2 worker processes.

    python benchmarks/sweep.py [--preset quick|published] [--jobs 1 2] [--repeat 1]
                               [--out FILE.json]

Runs `contactst sweep --preset P --jobs N` from scratch for each N (a fresh
file each time, in a temporary directory), `--repeat` times (the runs of
the different N alternating), prints the wall times, their medians and the
speed-up, and checks that the files hold the same triads.  Each worker is
limited to one BLAS thread, so N workers use N cores.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

from contactst._sweep.grid import ROLES


def run(preset: str, jobs: int, path: Path) -> float:
    env = os.environ | {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "contactst.cli.main", "sweep", "--preset", preset,
                           "-o", str(path), "--jobs", str(jobs), "--quiet"],
                          env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    sys.stdout.write(proc.stdout)
    sys.stderr.write(proc.stderr)
    if proc.returncode not in (0, 1):  # 1: some march stopped early; still a timing
        raise SystemExit(f"sweep failed with exit status {proc.returncode}")
    return wall


def march_times(path: Path) -> dict:
    """Each table march's wall time, named by its point ("s=1", or
    "s=1,poisson=0.4" in a sweep over more than s)."""
    with h5py.File(path, "r") as f:
        names = [str(p) for p in f.attrs.get("parameters", ["s"])]
        return {",".join(f"{k}={float(g.attrs[k]):g}" for k in names):
                round(float(g.attrs["wall_time"]), 1) for g in f["marches"].values()}


def march_count(path: Path) -> dict:
    """The marches of the file, table and held out, and how many of each status."""
    with h5py.File(path, "r") as f:
        st = [str(g.attrs["status"]) for role in ROLES if role in f for g in f[role].values()]
    return {"marches": len(st), "statuses": {k: st.count(k) for k in sorted(set(st))}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="quick")
    ap.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()

    runs, files = {n: [] for n in args.jobs}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeat):
            for n in args.jobs:
                path = Path(tmp) / f"sweep-{n}-{rep}.h5"
                runs[n].append(run(args.preset, n, path))
                files[(n, rep)] = path
                print(f"--jobs {n}, run {rep + 1}: {runs[n][-1]:.1f} s wall", flush=True)
        walls = {n: statistics.median(w) for n, w in runs.items()}
        first = files[(args.jobs[0], 0)]
        with h5py.File(first, "r") as f:
            ref = f["triads/depth"][()]
        for path in files.values():
            with h5py.File(path, "r") as f:
                np.testing.assert_allclose(f["triads/depth"][()], ref, rtol=1e-9)
        # each march's time from the run of median wall time (with the first
        # --jobs): a run the machine slowed would overstate every march
        n0 = args.jobs[0]
        median_rep = sorted(range(args.repeat), key=lambda k: runs[n0][k])[(args.repeat - 1) // 2]
        per_march = march_times(files[(n0, median_rep)])
        counts = march_count(first)
    base = walls[args.jobs[0]]
    result = {"preset": args.preset, "cores": os.cpu_count(), "host": platform.node(),
              "date": time.strftime("%Y-%m-%d"), **counts,
              "repeat": args.repeat,
              # the median of the runs, and every run
              "wall_s": {str(n): round(w, 1) for n, w in walls.items()},
              "wall_s_runs": {str(n): [round(w, 1) for w in ws] for n, ws in runs.items()},
              "speedup": {str(n): round(base / w, 2) for n, w in walls.items()},
              # each march's own wall time, from the median run with the first --jobs
              "march_wall_s": per_march, "march_wall_s_jobs": args.jobs[0],
              "march_wall_s_run": median_rep + 1}
    print(json.dumps(result, indent=1))
    if args.out:
        Path(args.out).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
