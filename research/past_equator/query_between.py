"""The query past the equator between the table's loading marches, where no
held-out march reaches.

    python query_between.py [--s 0.5 0.7] [--jobs 2]

The held-out march at s = 0.5 stops at 82 deg on its energy balance, so
between s = 0.3 and 1 nothing checks the query's answers past the equator
(it answers there to 97-103 deg, interpolated between the two marches'
reach).  This marches such s on the table's own options (its mesh, not the
held-out marches' shifted one) to 150 deg and compares the query from the
shipped table at every size from 60 deg: d/R and a/R at the size's
W/(mu R), and the contact-line angle.  Results go to
results/query-between.json.
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed

from contactst._query.cache import load_interpolant
from contactst._query.interpolant import INSIDE
from contactst._query.table import shipped_table
from contactst._sweep.grid import preset
from contactst.solver import run_march

OUT = Path(__file__).parent / "results" / "query-between.json"


def march(s: float) -> dict:
    spec = preset("published")
    r = run_march(s, spec.phi_max_deg, spec.solver_for("marches", s))
    return {"s": s, "phi_deg": np.degrees(r.phi).tolist(), "W_over_muR": r.G.tolist(),
            "d_over_R": r.d_over_R.tolist(), "a_over_R": r.a_over_R.tolist(),
            "stop": r.failure}


def compare(m: dict, from_deg: float = 60.0) -> dict:
    interp = load_interpolant(shipped_table())
    phi = np.asarray(m["phi_deg"])
    k = phi >= from_deg
    W, s = np.asarray(m["W_over_muR"])[k], np.full(k.sum(), m["s"])
    d, a, code, _ = interp.evaluate(W, s)
    inside = code == INSIDE
    phi_q = np.full(W.size, np.nan)
    phi_q[inside] = interp.contact_angle(W[inside], s[inside], d[inside])
    rows = [{"phi_deg": float(p), "answered": bool(i),
             "err_d": float(dq / dm - 1) if i else None,
             "err_a": float(aq / am - 1) if i else None,
             "phi_query_minus_fe_deg": float(pq - p) if i else None}
            for p, i, dq, dm, aq, am, pq in zip(phi[k], inside, d, np.asarray(m["d_over_R"])[k],
                                                a, np.asarray(m["a_over_R"])[k], phi_q)]
    past = [r for r in rows if r["answered"] and r["phi_deg"] > 90]
    return {"reach_deg": float(phi[-1]), "stop": m["stop"], "rows": rows,
            "past_equator_answered": len(past),
            "past_equator_max_err_d": max((abs(r["err_d"]) for r in past), default=None),
            "past_equator_max_err_a": max((abs(r["err_a"]) for r in past), default=None),
            "max_err_d": max(abs(r["err_d"]) for r in rows if r["answered"])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[0.5, 0.7])
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    marches = Parallel(n_jobs=args.jobs)(delayed(march)(s) for s in args.s)
    res = {f"{m['s']:g}": compare(m) | {"march": m} for m in marches}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(res, indent=1) + "\n")
    for s, r in res.items():
        print(f"s = {s}: march to {r['reach_deg']:.1f} deg ({r['stop']})")
        for row in r["rows"]:
            if row["answered"]:
                print(f"  {row['phi_deg']:6.1f} deg: d {row['err_d']:+.2%}, a {row['err_a']:+.2%}, "
                      f"phi {row['phi_query_minus_fe_deg']:+.2f} deg")
            else:
                print(f"  {row['phi_deg']:6.1f} deg: not answered (past the table's reach)")


if __name__ == "__main__":
    main()
