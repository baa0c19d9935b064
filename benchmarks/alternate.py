"""Benchmark: one march with this checkout's code and with an earlier commit's,
run side by side, one on each core, in one sitting.

    python benchmarks/alternate.py --before REV [--s 1] [--phi-max 90] [--role march]
                                   [--repeat 3] [--out FILE.json]

A shared machine's speed moves by a fifth or more within minutes, so two
timings taken apart say little, and even runs in turn differ by more than
the change being measured.  Here each round runs the same march with the
two codes at the same time, each in a fresh process on one core
(OMP_NUM_THREADS=1), so both see the machine as it is then; the ratio of
their times, round by round, is the measure (the median of the rounds).  The
earlier code is checked out with `git worktree` into a temporary folder
and imported from there (its top-level folders laid out as the installed
package lays them out); the march is the published table's for that s and
role (sweep/grid.py: SweepSpec.solver_for).  Reports every run's wall
time, the ratio per round and its median, and the factorisations and Newton
iterations of each code (deterministic), and checks that the two give the
same contact sizes (d/R and G to 1e-8; exit status 1 if not, the file
still written).  The "after" side is this checkout as it is: its commit
and whether its tree had changes are recorded.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
# where pyproject.toml's package-dir puts each top-level folder
LAYOUT = {"solver": "solver", "theory": "theory", "sweep": "_sweep", "query": "_query",
          "figures": "figures", "data": "data", "cli": "cli", "fit": "_fit"}

RUN = """
import json, sys, time
import numpy as np
from contactst._sweep.grid import preset
from contactst.solver import run_march
s, phi, role = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
opts = preset("published").solver_for(role, s)
t = time.perf_counter()
r = run_march(s, phi, opts)
wall = time.perf_counter() - t
print(json.dumps(dict(wall_s=wall, factorisations=int(r.factorizations.sum()),
                      newton_iterations=int(r.newton_iterations.sum()),
                      sizes=int(r.phi.size), d=r.d_over_R.tolist(), G=r.G.tolist())))
"""


def package_of(checkout: Path, into: Path) -> Path:
    """A folder that imports as `contactst` from the checkout's files."""
    pkg = into / "contactst"
    pkg.mkdir(parents=True)
    for f in (checkout / "contactst").iterdir():
        (pkg / f.name).symlink_to(f)
    for src, name in LAYOUT.items():
        (pkg / name).symlink_to(checkout / src)
    return into


def start(s: float, phi: float, role: str, path: Path | None) -> subprocess.Popen:
    env = dict(os.environ, OMP_NUM_THREADS="1")
    if path is not None:
        env["PYTHONPATH"] = str(path)
    return subprocess.Popen([sys.executable, "-c", RUN, str(s), str(phi), role], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=tempfile.gettempdir())


def result(proc: subprocess.Popen) -> dict:
    out, err = proc.communicate()
    if proc.returncode:
        raise RuntimeError(f"a march failed to run:\n{err}")
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, help="the earlier commit")
    ap.add_argument("--s", type=float, default=1.0)
    ap.add_argument("--phi-max", type=float, default=90.0)
    ap.add_argument("--role", default="march", choices=("march", "holdout", "seam"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")
    def git(*cmd):
        return subprocess.run(["git", *cmd], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
    rev = git("rev-parse", args.before)
    head, dirty = git("rev-parse", "HEAD"), bool(git("status", "--porcelain", "--untracked-files=no"))
    with tempfile.TemporaryDirectory() as tmp:
        tree = Path(tmp) / "tree"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), rev], cwd=ROOT,
                       capture_output=True, check=True)
        try:
            old = package_of(tree, Path(tmp) / "path")
            runs = {"before": [], "after": []}
            for _ in range(args.repeat):
                procs = {"before": start(args.s, args.phi_max, args.role, old),
                         "after": start(args.s, args.phi_max, args.role, None)}
                for which, proc in procs.items():
                    r = result(proc)
                    runs[which].append(r)
                    print(f"{which:6s} {r['wall_s']:6.1f} s  {r['factorisations']} factorisations, "
                          f"{r['newton_iterations']} Newton iterations", flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT,
                           capture_output=True)
    b, a = runs["before"][0], runs["after"][0]
    n = min(b["sizes"], a["sizes"])
    same = {k: float(np.max(np.abs(np.asarray(a[k][:n]) / np.asarray(b[k][:n]) - 1)))
            for k in ("d", "G")}
    med = {w: float(np.median([r["wall_s"] for r in runs[w]])) for w in runs}
    ratios = [a_["wall_s"] / b_["wall_s"] for a_, b_ in zip(runs["after"], runs["before"])]
    report = {"before": rev, "after": head, "after_tree_changed": dirty, "s": args.s, "phi_max_deg": args.phi_max, "role": args.role,
              "repeat": args.repeat,
              "wall_s": {w: [round(r["wall_s"], 2) for r in runs[w]] for w in runs},
              "median_wall_s": med, "after_over_before_per_round": [round(q, 3) for q in ratios],
              "after_over_before": float(np.median(ratios)),
              "factorisations": {w: runs[w][0]["factorisations"] for w in runs},
              "newton_iterations": {w: runs[w][0]["newton_iterations"] for w in runs},
              "contact_sizes": {"before": b["sizes"], "after": a["sizes"]},
              "largest_relative_difference": same}
    print(json.dumps(report, indent=2))
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(report, fh, indent=2)
            fh.write("\n")
    if max(same.values()) > 1e-8 or b["sizes"] != a["sizes"]:
        sys.exit("the two codes give different contact sizes")


if __name__ == "__main__":
    main()
