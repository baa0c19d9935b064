"""Fewer unknowns where the field is smooth: the published table's mesh
against coarser variants of it, march by march.

    python research/mesh_economy/unknowns.py [--jobs 2] [--s 0 1 10]
                                             [--out research/mesh_economy/results/unknowns.json]

Every variant keeps the surface nodes of the fine zone where they are (the
ring ratio q and the radii r_inner q^i), so a march on it bonds the same
nodes at the same reference radii and its contact sizes pair with the
base's.  What changes is where the field is smooth:

- ``inner``:  the innermost 16 rings dropped (r_inner 2e-3 R -> 5.1e-3 R):
  inside the seed contact (a = 0.01 R), bonded to the sphere from the start;
- ``angles``: angular divisions growing by 1.4 instead of 1.25 from the
  surface to the axis (8 instead of 10), the first one at the surface kept
  within 3%;
- ``far``:    the far field's ring ratio allowed to grow to 1.6 (was 1.3);
- ``all``:    the three together;
- ``all7``:   as ``all`` with the angles growing by 1.55 (7 divisions);
- ``all_fine1.6``: as ``all`` with the fine zone ending at 1.6 R (the
  default's), for the loading marches (``--base all``).

Each march runs with the table's options (growth ``auto``, the contact
line's cells exempt on the loading marches, fine zone to 3.5 R, phi up to
150 deg).  Reported per variant and s: unknowns, wall time, factorisations,
contact sizes, reach, and the largest relative change of W/(mu R), d/R and
a/R against the base at the base's contact sizes (compared at equal phi,
through a monotone interpolant of the variant's march).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed
from scipy.interpolate import PchipInterpolator

from contactst.solver import MeshOptions, SolverOptions, run_march

R_FINE = 3.5
PHI_MAX = 150.0
Q = 1.06
VARIANTS = {
    "base": {},
    "inner": {"r_inner": 2e-3 * Q ** 16},
    "angles": {"angle_growth": 1.4},
    "far": {"q_far": 1.6},
}
VARIANTS["all"] = {k: v for d in list(VARIANTS.values()) for k, v in d.items()}
# seven angular divisions instead of eight, the first one finer than the base's
VARIANTS["all7"] = VARIANTS["all"] | {"angle_growth": 1.55}
# the published mesh with the default's fine zone (1.6 R), for marches whose
# contact line stays inside it (growth loading: reference radius <= 1.33 R)
VARIANTS["all_fine1.6"] = VARIANTS["all"] | {"r_fine": 1.6}


def march(variant: str, s: float) -> dict:
    mesh = MeshOptions(**({"q": Q, "r_fine": R_FINE} | VARIANTS[variant]))
    opts = SolverOptions(mesh=mesh, growth="auto", tip_rings=2 if s < 2 else 0)
    t0 = time.perf_counter()
    r = run_march(s, PHI_MAX, opts)
    wall = time.perf_counter() - t0
    return {"variant": variant, "s": s, "n_dofs": int(r.n_dofs), "wall_s": wall,
            "factorizations": int(r.factorizations.sum()),
            "newton_iterations": int(r.newton_iterations.sum()),
            "sizes": int(r.phi.size), "reach_phi_deg": float(np.degrees(r.phi[-1])),
            "failure": r.failure,
            "phi": r.phi.tolist(), "a_over_R": r.a_over_R.tolist(),
            "d_over_R": r.d_over_R.tolist(), "W_over_muR": r.W_over_muR.tolist()}


def compare(base: dict, other: dict) -> dict:
    """Largest relative change of W, d, a at the base's sizes inside the
    variant's reach, and below the equator alone."""
    phi_b, phi_o = np.asarray(base["phi"]), np.asarray(other["phi"])
    inside = (phi_b >= phi_o[0]) & (phi_b <= phi_o[-1])
    out = {"sizes_compared": int(inside.sum())}
    for key in ("W_over_muR", "d_over_R", "a_over_R"):
        f = PchipInterpolator(phi_o, np.asarray(other[key]))
        rel = f(phi_b[inside]) / np.asarray(base[key])[inside] - 1.0
        below = phi_b[inside] < np.radians(90.0)
        i = int(np.argmax(np.abs(rel)))
        out[key] = {"max_abs": float(np.max(np.abs(rel))),
                    "at_phi_deg": float(np.degrees(phi_b[inside][i])),
                    "max_abs_below_equator": float(np.max(np.abs(rel[below])))
                    if below.any() else None}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--s", type=float, nargs="+", default=[0.0, 1.0, 10.0])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--base", default="base", choices=list(VARIANTS),
                    help="the variant the others are compared with")
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "unknowns.json"))
    args = ap.parse_args()
    variants = [args.base] + [v for v in args.variants if v != args.base]
    runs = Parallel(n_jobs=args.jobs)(delayed(march)(v, s) for s in args.s for v in variants)
    by = {(r["variant"], r["s"]): r for r in runs}
    summary = {}
    for s in args.s:
        base = by[(args.base, s)]
        for v in variants:
            r = by[(v, s)]
            row = {k: r[k] for k in ("n_dofs", "wall_s", "factorizations", "newton_iterations",
                                     "sizes", "reach_phi_deg", "failure")}
            if v != args.base:
                row["dofs_ratio"] = r["n_dofs"] / base["n_dofs"]
                row["change"] = compare(base, r)
            summary[f"{v} s={s:g}"] = row
            print(f"{v:7s} s={s:<4g} dofs {r['n_dofs']:6d} wall {r['wall_s']:6.1f} s "
                  f"fact {r['factorizations']:4d} reach {r['reach_phi_deg']:6.1f} deg"
                  + ("" if v == args.base else
                     "  max|dW| {W_over_muR[max_abs]:.2e} |dd| {d_over_R[max_abs]:.2e} "
                     "|da| {a_over_R[max_abs]:.2e}".format(**row["change"])))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w") as fh:
        json.dump({"q": Q, "r_fine": R_FINE, "phi_max": PHI_MAX, "base": args.base,
                   "variants": VARIANTS, "summary": summary,
                   "marches": {f"{r['variant']} s={r['s']:g}": r for r in runs}}, fh, indent=1)


if __name__ == "__main__":
    main()
