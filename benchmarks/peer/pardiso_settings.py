"""Which PARDISO settings suit the punch tangent (benchmarks/peer/punch.py's
problem), and what NGSolve's choice would cost.

    OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 python benchmarks/peer/pardiso_settings.py \
        [--n 50] [--grading 1.05] [--repeat 5] [--out FILE.json]

The converged tangent of contactst's punch problem (condensed, upper
triangle, as benchmarks/peer/punch.py factorises it) is analysed and
factorised by MKL PARDISO (symmetric indefinite, mtype -2) directly, through
the same ctypes entry point as contactst.solver.linalg, with several iparm
settings: contactst's (symmetric scaling and weighted matching, pivot
perturbation 1e-8, the factor in single precision) with each of its two
orderings, minimum degree and METIS nested dissection (contactst keeps the
one with the smaller predicted Mflop, reported here), the same with the
factor in double, and without scaling and matching (NGSolve's choice for a
symmetric matrix, with its perturbation 1e-13).  For each: analysis,
numeric factorisation (phase 22) and solve (phase 33, PARDISO's own
refinement only) times, median of `--repeat`, nnz(L), the predicted
Mflop, perturbed pivots, and the relative residual of the solve before and
after one refinement in double.  contactst.solver.linalg treats perturbed
pivots as a reason for a fresh analysis, so it never keeps the settings
without matching.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

for _v in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import punch  # noqa: E402
from contactst.solver import linalg  # noqa: E402

VARIANTS = {  # iparm entries changed from contactst's PardisoAnalysis in double
    "AMD, scaling + matching, perturbation 1e-8, single-precision factor": {27: 1},
    "AMD, scaling + matching, perturbation 1e-8 (the factor in double)": {},
    "AMD, no scaling/matching, perturbation 1e-8": {10: 0, 12: 0},
    "AMD, no scaling/matching, perturbation 1e-13 (NGSolve's)": {10: 0, 12: 0, 9: 13},
    "METIS, scaling + matching, perturbation 1e-8": {1: 2},
    "METIS, scaling + matching, perturbation 1e-8, single-precision factor "
    "(contactst's choice here)": {1: 2, 27: 1},
    "METIS, no scaling/matching, perturbation 1e-13": {1: 2, 10: 0, 12: 0, 9: 13},
}


def analysis(U, changes: dict) -> linalg.PardisoAnalysis:
    """A PardisoAnalysis of U's pattern with iparm changed (phase 11 not yet run)."""
    an = linalg.PardisoAnalysis.__new__(linalg.PardisoAnalysis)
    an.fn = linalg._pardiso()
    an.n = U.shape[0]
    an.ia = U.indptr.astype(np.int32) + 1
    an.ja = U.indices.astype(np.int32) + 1
    an.pt = np.zeros(64, dtype=np.int64)
    an.iparm = ip = np.zeros(64, dtype=np.int32)
    ip[0], ip[1], ip[9], ip[10], ip[12], ip[17], ip[18], ip[20] = 1, 0, 8, 1, 1, -1, -1, 1  # as linalg
    for k, v in changes.items():
        ip[k] = v
    an.precision = "single" if ip[27] else "double"
    an.dtype = np.float32 if ip[27] else np.float64
    an.free_slots, an.live = [1], True
    return an


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--grading", type=float, default=1.05)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    if not linalg.pardiso_available():
        sys.exit("needs the extra 'fast' (MKL PARDISO)")
    c = punch.ContactstPunch(punch.punch_mesh(args.n, args.grading))
    c.newton()
    U = c.tangent(c.x)
    A = linalg.SymmetricUpper(U)
    b = -c.residual(c.x)[c.free]
    b[0] += 1e-3
    rows = []
    for name, changes in VARIANTS.items():
        an = analysis(U, changes)
        data = an.values(U.data)
        t = time.perf_counter()
        an._call(11, 1, data)
        t_an = time.perf_counter() - t
        tf, ts = [], []
        for _ in range(args.repeat):
            t = time.perf_counter(); an._call(22, 1, data); tf.append(time.perf_counter() - t)
            t = time.perf_counter(); x = an._call(33, 1, data, b); ts.append(time.perf_counter() - t)
        # one refinement in double, as linalg does for a single-precision factor
        r1 = A @ x - b
        x1 = x - an._call(33, 1, data, r1)
        rows.append(dict(setting=name, iparm_changes={str(k): v for k, v in changes.items()},
                         relative_residual_refined_once=float(
                             np.linalg.norm(A @ x1 - b) / np.linalg.norm(b)),
                         analysis_s=t_an, factorisation_s=statistics.median(tf),
                         solve_s=statistics.median(ts), nnz_L=int(an.iparm[17]),
                         factor_mflop=int(an.iparm[18]),
                         perturbed_pivots=int(an.iparm[13]),
                         relative_residual=float(np.linalg.norm(A @ x - b) / np.linalg.norm(b))))
        an._call(-1, 1, data)
        an.live = False
        r = rows[-1]
        print(f"{name:58s} analysis {r['analysis_s']*1e3:6.1f} ms  factor "
              f"{r['factorisation_s']*1e3:6.1f} ms  solve {r['solve_s']*1e3:5.1f} ms  "
              f"nnz(L) {r['nnz_L']:>9,}  perturbed {r['perturbed_pivots']:3d}  "
              f"residual {r['relative_residual']:.1e}, refined once "
              f"{r['relative_residual_refined_once']:.1e}")
    print(f"unknowns {c.n_free:,} (free), load average {os.getloadavg()[0]:.2f}")
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(dict(command="python " + " ".join(sys.argv), unknowns_free=int(c.n_free),
                           load_average=list(os.getloadavg()), variants=rows), fh, indent=2)


if __name__ == "__main__":
    main()
