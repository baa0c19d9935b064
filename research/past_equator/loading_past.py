"""The shipped table's loading marches past the equator, against the same
marches on a mesh with half the cell at the contact line.

    python loading_past.py [--s 0 0.1 0.3 1] [--q 1.03] [--jobs 2]

Below s = 2 the shipped table's marches are grown under load through the
equator, to a contact size or two past it, each state judged by its energy
balance (the contact line's two rings of cells exempt from the fold guard).
This marches the same s on the table's options but for the ring ratio
(q = 1.03 against the table's 1.06) to 150 deg, and compares W/(mu R), d/R
and Gamma at the table's own rows from 60 deg up (the finer march read at
each row's phi, linearly in phi between its sizes), and d and phi at each
row's W (what a query answers; the finer march read linearly in ln W);
None past the finer march's reach.  Results go to results/loading-past/
(--reuse compares the saved finer marches again).  At s = 0 it also gives
W/(mu R) at the equator (a/R = 1) over JKR's, on both meshes.
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

from contactst._query.table import shipped_table, stored_marches
from contactst._sweep.grid import preset
from contactst.solver import run_march
from contactst.theory import jkr_contact_radius

HERE = Path(__file__).parent
OUT = HERE / "results" / "loading-past"


def fine_march(s: float, q: float) -> dict:
    spec = preset("published")
    opts = spec.solver_for("marches", s)
    opts = replace(opts, mesh=replace(opts.mesh, q=q))
    r = run_march(s, spec.phi_max_deg, opts)
    return {"s": s, "q": q, "phi": r.phi.tolist(), "W_over_muR": r.G.tolist(),
            "d_over_R": r.d_over_R.tolist(), "Gamma": r.Gamma.tolist(),
            "energy": (r.Gamma_work / r.Gamma - 1).tolist(), "stop": r.failure,
            "wall_s": r.wall_time}


def table_march(s: float) -> dict:
    names = ("phi", "W_over_muR", "d_over_R", "Gamma")
    return next(m for m in stored_marches(shipped_table(), names=names) if m["s"] == s)


def compare(coarse: dict, fine: dict, from_deg: float = 60.0) -> list[dict]:
    """Per table row from `from_deg` up: W, d and Gamma against the finer
    march at the row's phi, and d and phi at the row's W (what a query
    answers), the finer march read linearly in phi, or in ln W; None past
    the finer march's reach."""
    phi_f, lnW_f = np.asarray(fine["phi"]), np.log(fine["W_over_muR"])
    rows = []
    for i in np.flatnonzero(np.degrees(coarse["phi"]) >= from_deg):
        p, lnW = coarse["phi"][i], np.log(coarse["W_over_muR"][i])
        row = {"phi_deg": float(np.degrees(p))}
        inside = phi_f[0] <= p <= phi_f[-1]
        for k in ("W_over_muR", "d_over_R", "Gamma"):
            ref = float(np.interp(p, phi_f, fine[k])) if inside else np.nan
            row[k + "_coarse_vs_fine"] = float(coarse[k][i] / ref - 1) if inside else None
        # W grows along a march; read where it does up to the row's W
        inside_W = bool(np.all(np.diff(lnW_f) > 0)) and lnW_f[0] <= lnW <= lnW_f[-1]
        row["d_at_W_coarse_vs_fine"] = float(
            coarse["d_over_R"][i] / np.interp(lnW, lnW_f, fine["d_over_R"]) - 1) if inside_W else None
        row["phi_at_W_coarse_minus_fine_deg"] = float(
            np.degrees(p - np.interp(lnW, lnW_f, phi_f))) if inside_W else None
        rows.append(row)
    return rows


def at_equator_vs_jkr(march: dict) -> dict | None:
    """s = 0: W/(mu R) where the contact line reaches the equator (a/R = 1;
    ln W read by a monotone cubic in phi through the march's sizes from 60
    deg), over JKR's W at a = R, and a/R = 1 over JKR's a at that W."""
    phi, W = np.asarray(march["phi"]), np.asarray(march["W_over_muR"])
    k = phi >= np.radians(60.0)
    if phi[-1] < np.pi / 2 or k.sum() < 3:
        return None
    w90 = float(np.exp(PchipInterpolator(phi[k], np.log(W[k]))(np.pi / 2)))
    w_jkr = brentq(lambda w: float(jkr_contact_radius(w)) - 1.0, 1e-6, 10.0)
    return {"W_over_muR": w90, "W_over_jkr": w90 / w_jkr,
            "a_over_jkr": 1.0 / float(jkr_contact_radius(w90))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[0.0, 0.1, 0.3, 1.0])
    ap.add_argument("--q", type=float, default=1.03)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--reuse", action="store_true",
                    help="compare the finer marches saved by an earlier run instead of marching")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    saved = [OUT / f"s{s:g}-q{args.q:g}.json" for s in args.s]
    if args.reuse:
        fines = [json.loads(p.read_text()) for p in saved]
    else:
        fines = Parallel(n_jobs=args.jobs)(delayed(fine_march)(s, args.q) for s in args.s)
    summary = {}
    for s, fine in zip(args.s, fines):
        if not args.reuse:
            (OUT / f"s{s:g}-q{args.q:g}.json").write_text(json.dumps(fine) + "\n")
        table = table_march(s)
        summary[f"{s:g}"] = {
            "table_reach_deg": float(np.degrees(table["phi"][-1])),
            "fine_reach_deg": float(np.degrees(fine["phi"][-1])), "fine_stop": fine["stop"],
            "fine_wall_s": fine["wall_s"], "rows": compare(table, fine)}
        if s == 0:
            summary["0"]["equator_vs_jkr"] = {"table": at_equator_vs_jkr(table),
                                              f"q={args.q:g}": at_equator_vs_jkr(fine)}
            print(f"  at the equator against JKR: {summary['0']['equator_vs_jkr']}")
        print(f"s = {s:g}: table to {summary[f'{s:g}']['table_reach_deg']:.1f} deg, "
              f"q = {args.q:g} to {summary[f'{s:g}']['fine_reach_deg']:.1f} deg")
        for r in summary[f"{s:g}"]["rows"]:
            if r["W_over_muR_coarse_vs_fine"] is not None:
                at_W = "" if r["d_at_W_coarse_vs_fine"] is None else (
                    f"; at its W: d {r['d_at_W_coarse_vs_fine']:+.2%}, "
                    f"phi {r['phi_at_W_coarse_minus_fine_deg']:+.2f} deg")
                print(f"  {r['phi_deg']:6.1f} deg: W {r['W_over_muR_coarse_vs_fine']:+.2%}, "
                      f"d {r['d_over_R_coarse_vs_fine']:+.2%}, Gamma {r['Gamma_coarse_vs_fine']:+.2%}"
                      + at_W)
    (OUT / f"summary-q{args.q:g}.json").write_text(json.dumps(summary, indent=1) + "\n")


if __name__ == "__main__":
    main()
