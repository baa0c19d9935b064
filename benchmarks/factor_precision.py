"""Benchmark: one march with PARDISO's factor in single precision (the
default, every solve refined in double) against the factor in double,
run alternately so that both see the same machine.

    python benchmarks/factor_precision.py [--s 1] [--phi-max 90] [--repeat 3] [--out FILE.json]

Each run is its own process on one thread (OMP_NUM_THREADS=1), without a
profiler; it reports its wall time, its peak resident memory, the Newton
iterations and factorisations, and the march's a/R, d/R, G and Gamma, so
the two precisions are compared on their results as well as their times.
The profile by phase of each is benchmarks/march.py's.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

BACKENDS = ("pardiso-double", "pardiso")


def child(backend: str, s: float, phi_max: float) -> None:
    import resource

    from contactst.solver import SolverOptions, run_march

    t0 = time.perf_counter()
    r = run_march(s, phi_max, SolverOptions(linear_solver=backend))
    wall = time.perf_counter() - t0
    print(json.dumps({
        "wall_s": wall, "failure": r.failure,
        "peak_memory_GB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20,
        "newton_iterations": int(r.newton_iterations.sum()),
        "factorisations": int(r.factorizations.sum()), "contact_sizes": int(r.phi.size),
        "results": {k: getattr(r, k).tolist() for k in ("a_over_R", "d_over_R", "G", "Gamma")},
    }))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, default=1.0)
    ap.add_argument("--phi-max", type=float, default=90.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=None)
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.child, args.s, args.phi_max)
    from contactst.solver import linalg
    if not linalg.pardiso_available():
        sys.exit("needs the extra 'fast' (MKL PARDISO)")
    env = os.environ | {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    runs = {b: [] for b in BACKENDS}
    for rep in range(args.repeat):
        for b in (BACKENDS if rep % 2 == 0 else BACKENDS[::-1]):
            out = subprocess.run([sys.executable, __file__, "--child", b, "--s", str(args.s),
                                  "--phi-max", str(args.phi_max)], env=env, check=True,
                                 capture_output=True, text=True).stdout
            runs[b].append(json.loads(out.strip().splitlines()[-1]))
            print(f"{b:15s} run {rep + 1}: {runs[b][-1]['wall_s']:.1f} s", flush=True)
    report = {"command": "python " + " ".join(sys.argv), "s": args.s, "phi_max_deg": args.phi_max,
              "repeat": args.repeat, "cores": os.cpu_count()}
    for b, rs in runs.items():
        first = rs[0]
        report[b] = {
            "wall_s_runs": [round(r["wall_s"], 2) for r in rs],
            "wall_s_median": round(statistics.median(r["wall_s"] for r in rs), 2),
            "peak_memory_GB_max": round(max(r["peak_memory_GB"] for r in rs), 3),
            **{k: first[k] for k in ("newton_iterations", "factorisations", "contact_sizes",
                                     "failure")},
        }
    a, b = (runs[k][0]["results"] for k in BACKENDS)
    report["max_relative_difference"] = {
        k: max(abs(x / y - 1) for x, y in zip(b[k], a[k]) if y) for k in a}
    report["median_ratio_single_over_double"] = round(
        report["pardiso"]["wall_s_median"] / report["pardiso-double"]["wall_s_median"], 3)
    print(json.dumps({k: v for k, v in report.items()}, indent=2))
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(report, fh, indent=2)


if __name__ == "__main__":
    main()
