"""Reach of the rolling march with and without the current-configuration tip
remesh (solver/remesh.py), and the oracles along the way.

    python remesh_reach.py --s 100 10 1 --out results/remesh-reach.json \
        --variant none '{}' --variant fan6 '{"edge_max": 0.1, "h": 0.04, "fan": 6}'

Per run: the stop, the last phi and W/sigma, every recorded state (phi, a/R,
d/R, W/sigma, Gamma_energy, Gamma_work) and the remesh log (energies before
the transfer, after it and after the re-solve; min nodal J in the patch).
OMP_NUM_THREADS=1 is set before numpy loads.
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse
import json

import numpy as np

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.remesh import RemeshOptions


def run(s: float, q: float, remesh: dict | None, phi_max: float) -> dict:
    opts = SolverOptions(mesh=MeshOptions(q=q, r_fine=3.5), growth="rolling",
                         remesh=None if remesh is None else RemeshOptions(**remesh))
    r = run_march(s, phi_max, opts)
    log = [{k: v for k, v in e.items()} for e in getattr(r, "remesh_log", [])]
    jumps = [e["energy_new"] - e["energy_old"] for e in log if "energy_new" in e]
    out = dict(s=s, q=q, remesh=remesh, failure=r.failure, wall=round(r.wall_time, 1),
               n=int(r.phi.size), phi_deg_last=float(np.degrees(r.phi[-1])),
               W_over_sigma_last=float(r.G[-1] / s), W_over_muR_last=float(r.G[-1]),
               remeshes=len(jumps), remesh_failed=sum("failed" in e for e in log),
               states=dict(phi_deg=np.degrees(r.phi).round(4).tolist(),
                           a_over_R=r.a_over_R.round(6).tolist(),
                           d_over_R=r.d_over_R.round(6).tolist(),
                           W_over_sigma=(r.G / s).round(6).tolist(),
                           W_over_muR=r.G.round(6).tolist(),
                           gamma_energy=r.gamma_energy.tolist(),
                           gamma_work=r.gamma_work.tolist(),
                           G_noise=r.G_noise.tolist()),
               remesh_log=log)
    sel = r.a_over_R > 0.05
    out["work_vs_energy_max"] = float(np.max(np.abs(r.gamma_work[sel] / r.gamma_energy[sel] - 1)))
    if jumps:
        # the remesh jumps are not work: add them to the work integral
        # state by state to see the rolls' own bookkeeping
        steps = np.array([e["phi_deg"] for e in log if "energy_new" in e])
        dE = np.array(jumps)
        corr = np.array([dE[steps <= p + 1e-9].sum() for p in np.degrees(r.phi)])
        out["work_vs_energy_max_jumps_added"] = float(np.max(np.abs(
            (r.gamma_work[sel] + corr[sel]) / r.gamma_energy[sel] - 1)))
        out["remesh_energy_jump_rel_max"] = float(np.max(np.abs(
            dE / np.array([e["energy_old"] for e in log if "energy_new" in e]))))
        out["remesh_transfer_rel_max"] = float(np.max([abs(e["energy_transfer"] / e["energy_old"] - 1)
                                                       for e in log if "energy_new" in e]))
    if s >= 50:
        ws = r.G / s
        ok = np.isfinite(ws) & (r.phi > np.radians(10))
        a_liq = np.sqrt(np.clip(1 - (ws - 1) ** 2, 0, None))
        out["liquid"] = dict(W_over_sigma_max=float(ws[ok].max()),
                             d_err_max=float(np.max(np.abs(r.d_over_R[ok] / ws[ok] - 1))),
                             a_err_max=float(np.max(np.abs(r.a_over_R[ok] / a_liq[ok] - 1))))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, nargs="+", default=[100.0])
    ap.add_argument("--q", type=float, default=1.06)
    ap.add_argument("--phi-max", type=float, default=150.0)
    ap.add_argument("--variant", nargs=2, action="append", metavar=("NAME", "JSON"),
                    help="a remesh variant: name and RemeshOptions as JSON ('none': off)")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    variants = args.variant or [["none", "none"]]
    rows = []
    for s in args.s:
        for name, js in variants:
            remesh = None if js == "none" else json.loads(js)
            record(rows, dict(variant=name) | run(s, args.q, remesh, args.phi_max), args.out)


def record(rows: list, row: dict, out: str) -> None:
    """Append a run's row, print its summary (without the per-state arrays)
    and rewrite the JSON file with every row so far."""
    rows.append(row)
    print(json.dumps({k: v for k, v in row.items() if k not in ("states", "remesh_log")}),
          flush=True)
    with open(out, "w") as f:
        json.dump(rows, f, indent=1, default=float)


if __name__ == "__main__":
    main()
