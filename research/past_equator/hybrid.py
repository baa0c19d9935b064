"""Below s = 2, past the equator: the paper's loading to the equator, then rolling on.

    python hybrid.py --s 1 --q 1.06 1.03 [--jobs 2] [--band]

Growth 'auto' loads below s = 2, and loading stops at the equator.  Rolling
from the seed at s = 1 stops at 83 deg under the fold guard, and with the
contact line's cells exempt its states past the equator converge neither
with the mesh nor in their energy balance (benchmarks/tip_convergence.py).
This tries the remaining combination: the loading march on the table's
options (published mesh, two rings exempt) to its last size before the
equator, then rolling on from that unloaded state (solver.rolling's
RollingStart) with the same two rings exempt, judged by the energy balance,
to 150 deg.  Per mesh ratio q it records Gamma, Gamma_work and d at every
size; the summary compares Gamma and d at the coarser mesh's rolled angles
(the finer march read at them, linearly in phi between its own sizes) and
gives each rolled size's energy balance.  Results go to results/hybrid/.

With --band both run on the published table's band of finer rings
(sweep/grid.py BAND, which its rolling marches from s = 2 up use), and the
files are named ...-band.json.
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

from contactst._sweep.grid import BAND, preset
from contactst.solver import run_march
from contactst.solver.equilibrium import ConvergenceError
from contactst.solver.rolling import RollingStart, run_rolling_march

HERE = Path(__file__).parent
OUT = HERE / "results" / "hybrid"


def hybrid(s: float, q: float, band: bool = False) -> dict:
    opts = preset("published").solver
    mesh = replace(opts.mesh, q=q)
    opts = replace(opts, mesh=replace(mesh, **BAND) if band else mesh)
    last = {}
    # every size's energy balance is computed, so the last one's work is known
    load_opts = replace(opts, growth="loading", energy_check_every=1)
    loaded = run_march(s, 90.0, load_opts,
                       on_size=lambda gel, state, size: last.update(gel=gel, state=state))
    start = RollingStart.from_state(last["gel"], last["state"], loaded.Gamma_work[-1])
    out = {"s": s, "q": q, "band": band, "loading_failure": loaded.failure,
           "loading_wall_s": loaded.wall_time}
    try:
        rolled = run_rolling_march(s, 150.0, replace(opts, growth="rolling"), start=start)
    except ConvergenceError as err:  # not one size rolled
        rolled = None
        out |= {"rolling_failure": str(err), "rolling_wall_s": None,
                "rolling": {k: [] for k in ("phi_deg", "d_raw", "Gamma", "Gamma_work",
                                            "tip_states")}}
    else:
        out |= {"rolling_failure": rolled.failure, "rolling_wall_s": rolled.wall_time}
    for name, r in (("loading", loaded), ("rolling", rolled)):
        if r is None:
            continue
        out[name] = {"phi_deg": np.degrees(r.phi).tolist(), "d_raw": r.d_raw.tolist(),
                     "Gamma": r.Gamma.tolist(), "Gamma_work": r.Gamma_work.tolist(),
                     "tip_states": r.tip_states.tolist()}
    (OUT / f"s{s:g}-q{q:g}{'-band' if band else ''}.json").write_text(
        json.dumps(out, indent=1) + "\n")
    return out


def compare(coarse: dict, fine: dict) -> list[dict]:
    """Gamma and d of the coarse march's rolled sizes against the fine one's."""
    def along(m, key):
        return (np.array(m["loading"]["phi_deg"] + m["rolling"]["phi_deg"]),
                np.array(m["loading"][key] + m["rolling"][key]))
    rows = []
    phi_f, gam_f = along(fine, "Gamma")
    _, d_f = along(fine, "d_raw")
    r = coarse["rolling"]
    for phi, gam, work, d in zip(r["phi_deg"], r["Gamma"], r["Gamma_work"], r["d_raw"]):
        inside = phi <= phi_f.max()
        rows.append({"phi_deg": phi, "energy_balance": work / gam - 1,
                     "Gamma_vs_fine": gam / np.interp(phi, phi_f, gam_f) - 1 if inside else None,
                     "d_vs_fine": d / np.interp(phi, phi_f, d_f) - 1 if inside else None})
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, nargs="+", default=[1.0])
    ap.add_argument("--q", type=float, nargs="+", default=[1.06, 1.03])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--band", action="store_true", help="on the published band (BAND)")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    runs = Parallel(n_jobs=args.jobs)(delayed(hybrid)(s, q, args.band)
                                      for s in args.s for q in args.q)
    summary = {}
    for s in args.s:
        mine = sorted((r for r in runs if r["s"] == s), key=lambda r: -r["q"])
        summary[f"{s:g}"] = {
            "reach_deg": {f"{r['q']:g}": r["rolling"]["phi_deg"][-1] if r["rolling"]["phi_deg"]
                          else r["loading"]["phi_deg"][-1] for r in mine},
            "stop": {f"{r['q']:g}": r["rolling_failure"] for r in mine},
            "coarse_vs_fine": compare(mine[0], mine[-1]) if len(mine) > 1 else None}
        print(json.dumps(summary[f"{s:g}"], indent=1))
    (OUT / f"summary{'-band' if args.band else ''}.json").write_text(
        json.dumps(summary, indent=1) + "\n")


if __name__ == "__main__":
    main()
