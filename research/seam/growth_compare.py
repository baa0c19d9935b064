"""Loading against rolling growth below the equator, per s: where the seam of growth 'auto' may sit.

    python growth_compare.py --s 2 3 4 5 10 [--jobs 2]

Runs the paper's loading march on the shipped table's options (published mesh,
the contact line's two rings exempt) and compares it, at common contact-line
angles phi, with the rolling march of the same s in data/contactst-table.h5
(a march or a held-out march).  Prints and writes, per s, the largest relative
difference in d/R and W/(mu R) for phi <= 60, 75, 85 deg and the wall time.
Arrays go to results/loading-s<s>.npz, the summary to results/growth-compare.json.
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
from dataclasses import replace
from pathlib import Path

import h5py
import numpy as np
from joblib import Parallel, delayed

from contactst._sweep.grid import preset
from contactst.solver import run_march

HERE = Path(__file__).parent
TABLE = HERE.parents[1] / "data" / "contactst-table.h5"
PHI_CUTS = (60.0, 75.0, 85.0)


def loading(s: float) -> dict:
    spec = preset("published")
    r = run_march(s, 90.0, replace(spec.solver, growth="loading"))
    out = dict(phi=r.phi, d=r.d_over_R, W=r.W_over_muR, a=r.a_over_R, wall=r.wall_time,
               failure=r.failure or "")
    np.savez(HERE / "results" / f"loading-s{s:g}.npz", **out)
    return out


def rolling(s: float) -> dict:
    with h5py.File(TABLE, "r") as f:
        for role in ("marches", "holdout"):
            for name, g in f[role].items():
                if np.isclose(g.attrs["s"], s):
                    return dict(phi=g["phi"][()], d=g["d_over_R"][()], W=g["W_over_muR"][()],
                                wall=float(g.attrs["wall_time"]), label=f"{role}/{name}")
    raise SystemExit(f"no march at s = {s:g} in {TABLE}")


def compare(load: dict, roll: dict) -> dict:
    out = {}
    for cut in PHI_CUTS:
        sel = (load["phi"] <= np.radians(cut)) & (load["phi"] >= np.radians(5)) & np.isfinite(load["W"])
        phi = load["phi"][sel]
        fin = np.isfinite(roll["W"])
        d_roll = np.interp(phi, roll["phi"], roll["d"])
        W_roll = np.interp(phi, roll["phi"][fin], roll["W"][fin])
        out[f"phi<={cut:g}"] = dict(
            d=float(np.max(np.abs(d_roll / load["d"][sel] - 1))),
            W=float(np.max(np.abs(W_roll / load["W"][sel] - 1))))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, nargs="+", default=[2.0, 3.0, 4.0, 5.0, 10.0])
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    (HERE / "results").mkdir(exist_ok=True)
    loads = Parallel(n_jobs=args.jobs)(delayed(loading)(s) for s in args.s)
    summary = {}
    for s, load in zip(args.s, loads):
        roll = rolling(s)
        summary[f"{s:g}"] = dict(loading_wall=round(load["wall"], 1), rolling_wall=round(roll["wall"], 1),
                                 loading_reach_deg=float(np.degrees(load["phi"][-1])),
                                 loading_failure=load["failure"], rolling=roll["label"],
                                 rolling_minus_loading=compare(load, roll))
        print(f"s = {s:g}: {json.dumps(summary[f'{s:g}'])}")
    (HERE / "results" / "growth-compare.json").write_text(json.dumps(summary, indent=1) + "\n")


if __name__ == "__main__":
    main()
