"""A band of finer rings for the published table's rolling marches: how far
it takes them, and how much its cell size moves W and d there.

    python research/past_equator/band_table.py [--s 5 10 20 50 100] [--jobs 2]
        [--up-to 130 140 150] [--out research/past_equator/results/band-table.json]

Each s is marched by rolling on the published mesh (sweep/grid.py
PUBLISHED_MESH) with the published table's band (sweep/grid.py BAND: the
ring ratio brought down to 1.01 between 1.3 and 1.7 R, where the contact
line lies past about 100 deg) and, as the check, with a finer band
(CHECK_Q_OUTER, the same grading), both with the contact line's two cell
layers exempt from the fold guard, up to phi = 170 deg.  Reported: each
march's reach and why it stopped, and between the two bands the largest
relative difference of W/(mu R) and d/R at the contact-line angles both
reach, up to 130, 140 and 150 deg (--up-to; monotone interpolation in phi).
research/README.md says what a table on it gave the query.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed
from scipy.interpolate import PchipInterpolator

from contactst._sweep.grid import BAND, BAND_TIP_RINGS, PUBLISHED_MESH
from contactst.solver import SolverOptions, run_march

CHECK_Q_OUTER = 1.0075
PHI_UP_TO = (130.0, 140.0, 150.0)


def march(s: float, q_outer: float) -> dict:
    mesh = replace(PUBLISHED_MESH, **(BAND | {"q_outer": q_outer}))
    r = run_march(s, 170.0, SolverOptions(mesh=mesh, growth="rolling", tip_rings=BAND_TIP_RINGS))
    return {"s": s, "q_outer": q_outer, "n_dofs": int(r.n_dofs),
            "reach_deg": float(np.degrees(r.phi[-1])), "failure": r.failure,
            "phi_deg": np.degrees(r.phi).tolist(), "W_over_muR": r.W_over_muR.tolist(),
            "d_over_R": r.d_over_R.tolist()}


def largest_difference(a: dict, b: dict, up: float) -> dict:
    """max |a/b - 1| of W and d at phi = 90, 91, ... up to `up` deg
    (monotone interpolation in phi along each march)."""
    phi = np.arange(90.0, up + 0.5, 1.0)
    return {key: float(np.max(np.abs(PchipInterpolator(a["phi_deg"], a[key])(phi)
                                     / PchipInterpolator(b["phi_deg"], b[key])(phi) - 1)))
            for key in ("W_over_muR", "d_over_R")}


def format_differences(diff: dict) -> str:
    """A differences() (or largest_difference by angle) dict on one line."""
    return "; ".join(f"to {k} deg W {v['W_over_muR']:.2%} d {v['d_over_R']:.2%}"
                     for k, v in diff.items())


def differences(a: dict, b: dict, up_to=PHI_UP_TO) -> dict:
    """largest_difference up to each of up_to that both marches reach."""
    top = min(a["phi_deg"][-1], b["phi_deg"][-1])
    return {f"{up:g}": largest_difference(a, b, up) for up in up_to if up <= top}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[5.0, 10.0, 20.0, 50.0, 100.0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--up-to", type=float, nargs="+", default=list(PHI_UP_TO),
                    help="contact-line angles (deg) up to which the two bands are compared")
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "band-table.json"))
    args = ap.parse_args()
    runs = Parallel(n_jobs=args.jobs)(delayed(march)(s, q) for s in args.s
                                      for q in (BAND["q_outer"], CHECK_Q_OUTER))
    out = {"band": BAND, "check_q_outer": CHECK_Q_OUTER, "tip_rings": BAND_TIP_RINGS,
           "up_to_deg": args.up_to, "s": {}}
    for s in args.s:
        band, check = (next(r for r in runs if r["s"] == s and r["q_outer"] == q)
                       for q in (BAND["q_outer"], CHECK_Q_OUTER))
        diff = differences(band, check, args.up_to)
        out["s"][f"{s:g}"] = {"reach_deg": band["reach_deg"], "failure": band["failure"],
                              "check_reach_deg": check["reach_deg"], "n_dofs": band["n_dofs"],
                              "band_vs_finer_band": diff, "marches": [band, check]}
        print(f"s = {s:g}: reach {band['reach_deg']:.1f} deg "
              f"(finer band {check['reach_deg']:.1f}); " + format_differences(diff))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w") as fh:
        json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
