"""A sweep on a Dask cluster started the way users start one, against loky.

    python benchmarks/dask_cluster.py [--preset thickness] [--kill-after 4] [--workdir DIR]

1. `contactst sweep --preset P --jobs 2` on loky (worker processes here).
2. `dask scheduler` and two `dask worker` processes (one thread each), then
   the same sweep with `--backend dask --scheduler ADDRESS`.  Once
   --kill-after marches are stored, the process of one worker that is
   running a march is killed (SIGKILL); its nanny starts a new one and the
   scheduler hands the lost march out again.
3. Every dataset of the two files is compared (1e-7 relative, as the sweep
   tests compare a resumed sweep with an uninterrupted one), and the wall
   times are recorded with the number of marches.

Writes benchmarks/dask-cluster-result.json.  Needs contactst[dask].
`--recompare` compares the two files of a finished run in --workdir again
and updates that comparison in the result file, keeping the run's times.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
import psutil  # a dependency of distributed

from contactst._sweep.grid import ROLES

OUT = Path(__file__).with_name("dask-cluster-result.json")
ONE_THREAD = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def stored(path: Path) -> int:
    try:
        with h5py.File(path, "r") as f:
            return sum(len(f[g]) for g in ROLES if g in f)
    except OSError:  # not there yet, or being replaced
        return 0


def statuses(path: Path) -> dict:
    """How many marches of each status the file holds (partial: stopped
    before the reach, with the reason recorded)."""
    with h5py.File(path, "r") as f:
        st = [str(g.attrs["status"]) for role in ROLES if role in f for g in f[role].values()]
    return {k: st.count(k) for k in sorted(set(st))}


def content(path: Path) -> dict:
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
    return out


def compare(a: Path, b: Path) -> dict:
    """Every dataset of b against a: equal to 1e-7 relative, or 1e-9 of the
    dataset's largest entry (the sweep tests' rule); NaN and inf in the same
    places."""
    ca, cb = content(a), content(b)
    out = {"same_datasets": sorted(ca) == sorted(cb), "datasets": len(ca), "unequal": []}
    worst = 0.0
    for name, ref in ca.items():
        other = cb.get(name)
        if other is None or other.shape != ref.shape:
            out["unequal"].append(name)
            continue
        fin = np.isfinite(ref)
        scale = np.max(np.abs(ref[fin])) if fin.any() else 0.0
        if not (np.array_equal(fin, np.isfinite(other))
                and np.array_equal(ref[~fin], other[~fin], equal_nan=True)
                and np.allclose(other[fin], ref[fin], rtol=1e-7, atol=1e-9 * scale)):
            out["unequal"].append(name)
        big = fin & (np.abs(ref) > 1e-9 * scale)
        if big.any():
            worst = max(worst, float(np.max(np.abs(other[big] / ref[big] - 1))))
    out["largest_relative_difference"] = worst
    out["equal"] = out["same_datasets"] and not out["unequal"]
    return out


def sweep_cmd(preset: str, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "contactst.cli.main", "sweep", "--preset", preset,
            "-o", str(out), "--quiet", *extra]


def start_cluster(workdir: Path, env: dict):
    sched_file = workdir / "scheduler.json"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    scheduler = subprocess.Popen(dask + ["--host", "127.0.0.1", "--port", "0",
                                         "--scheduler-file", str(sched_file), "--no-dashboard"],
                                 env=env, stdout=subprocess.DEVNULL,
                                 stderr=open(workdir / "scheduler.log", "w"))
    for _ in range(300):
        if sched_file.exists() and sched_file.stat().st_size:
            break
        time.sleep(0.1)
    address = json.loads(sched_file.read_text())["address"]
    workers = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker",
                                 "--scheduler-file", str(sched_file), "--nworkers", "1",
                                 "--nthreads", "1", "--no-dashboard", "--name", f"w{i}"],
                                env=env, stdout=subprocess.DEVNULL,
                                stderr=open(workdir / f"worker{i}.log", "w"))
               for i in range(2)]
    return address, scheduler, workers


def restarts(workdir: Path) -> list[str]:
    """The nannies' log lines about worker processes that ended, with the reason."""
    lines = []
    for log in sorted(workdir.glob("worker*.log")):
        for line in log.read_text(errors="replace").splitlines():
            if any(k in line for k in ("died", "Restarting", "exit", "Killed", "memory")):
                lines.append(f"{log.stem}: {line.strip()[:300]}")
    return lines


def busy_worker_process(nannies) -> psutil.Process:
    """The worker process (a nanny's child) using the most CPU: it is marching."""
    procs = [c for n in nannies for c in psutil.Process(n.pid).children()]
    for p in procs:
        p.cpu_percent(None)
    time.sleep(1.0)
    return max(procs, key=lambda p: p.cpu_percent(None))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--preset", default="thickness")
    ap.add_argument("--kill-after", type=int, default=4)
    ap.add_argument("--workdir", type=Path, default=None)
    ap.add_argument("--recompare", action="store_true")
    ap.add_argument("--dask-only", action="store_true",
                    help="keep the loky run of the result file and its loky.h5 in --workdir")
    args = ap.parse_args()
    if args.recompare:
        out = json.loads(OUT.read_text())
        out["dask_vs_loky"] = compare(args.workdir / "loky.h5", args.workdir / "dask.h5")
        for run in ("loky", "dask"):
            out[run]["statuses"] = statuses(args.workdir / f"{run}.h5")
        OUT.write_text(json.dumps(out, indent=1) + "\n")
        print(json.dumps(out["dask_vs_loky"], indent=1))
        return
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="contactst-dask-"))
    workdir.mkdir(parents=True, exist_ok=True)
    env = os.environ | ONE_THREAD
    out = {"preset": args.preset, "cores": os.cpu_count()}

    loky = workdir / "loky.h5"
    if args.dask_only:
        out["loky"] = json.loads(OUT.read_text())["loky"]
    else:
        t0 = time.perf_counter()
        done = subprocess.run(sweep_cmd(args.preset, loky, "--jobs", "2"), env=env,
                              capture_output=True, text=True)
        out["loky"] = {"wall_s": round(time.perf_counter() - t0, 1), "exit": done.returncode,
                       "marches": stored(loky), "summary": done.stdout.strip().splitlines()[-1:]}

    address, scheduler, workers = start_cluster(workdir, env)
    dask_file = workdir / "dask.h5"
    dask_file.unlink(missing_ok=True)
    try:
        t0 = time.perf_counter()
        run = subprocess.Popen(sweep_cmd(args.preset, dask_file, "--backend", "dask",
                                         "--scheduler", address),
                               env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        killed = None
        while run.poll() is None:
            if killed is None and stored(dask_file) >= args.kill_after:
                victim = busy_worker_process(workers)
                killed = {"pid": victim.pid, "after_stored": stored(dask_file),
                          "at_s": round(time.perf_counter() - t0, 1)}
                victim.send_signal(signal.SIGKILL)
            time.sleep(1.0)
        stdout, stderr = run.communicate()
        out["dask"] = {"wall_s": round(time.perf_counter() - t0, 1), "exit": run.returncode,
                       "marches": stored(dask_file), "workers": 2, "threads_per_worker": 1,
                       "killed_worker": killed,
                       "summary": stdout.strip().splitlines()[-1:],
                       "stderr_tail": stderr.strip().splitlines()[-3:],
                       "worker_restarts": restarts(workdir)}
    finally:
        for p in workers + [scheduler]:
            p.terminate()
        for p in workers + [scheduler]:
            p.wait(timeout=30)
    out["dask_vs_loky"] = compare(loky, dask_file)
    out["loky"]["statuses"], out["dask"]["statuses"] = statuses(loky), statuses(dask_file)
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
