"""Surface elasticity as a regularisation of the contact line (notes section 10.8).

    python surface_law_study.py --s 10 --q 1.06 1.03 \
        --laws '{"areal_modulus": 0.1}' '{"skin": 0.03}' --out results/surface-law/s10.json

For each mesh q, runs the rolling march with the paper's surface tension and
with each surface law (solver/surface_stress.py), and reports how far each
gets past the equator (and why it stops), and W/(mu R) and d/R at fixed
contact-line angles relative to the surface-tension march on the same mesh.
A regularisation is what moves the fold (reach grows on the finer mesh) at a
modulus small enough that W barely moves.  OMP_NUM_THREADS=1 is set before
numpy loads.
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json

import numpy as np

from contactst.solver import MeshOptions, SolverOptions, run_march
from mesh_study import relative_at


def march(s: float, q: float, law: dict) -> dict:
    r = run_march(s, 150.0, SolverOptions(mesh=MeshOptions(q=q, r_fine=3.5), growth="rolling"),
                  surface_elasticity=law)
    ok = np.isfinite(r.G)
    sel = r.a_over_R > 0.05
    return dict(phi=np.degrees(r.phi[ok]), G=r.G[ok], d=r.d_over_R[ok],
                summary=dict(q=q, law=law, reach_deg=round(float(np.degrees(r.phi[-1])), 1),
                             failure=r.failure, wall_s=round(r.wall_time, 1),
                             min_nodal_J=float(r.quality[:, 1].min()),
                             work_vs_energy=float(np.max(np.abs(r.gamma_work[sel]
                                                                / r.gamma_energy[sel] - 1)))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, default=10.0)
    ap.add_argument("--q", type=float, nargs="+", default=[1.06, 1.03])
    ap.add_argument("--laws", nargs="+", type=json.loads,
                    default=[{"areal_modulus": 0.1}, {"skin": 0.01}, {"skin": 0.03}, {"skin": 0.1}])
    ap.add_argument("--phi", type=float, nargs="+", default=[60, 90, 110, 120])
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    rows = []
    for q in args.q:
        ref = march(args.s, q, {})
        rows.append(ref["summary"])
        print(json.dumps(ref["summary"]), flush=True)
        for law in args.laws:
            r = march(args.s, q, law)
            row = r["summary"] | dict(
                phi_deg=args.phi, W_rel=relative_at(r, ref, args.phi),
                d_rel=relative_at(r, ref, args.phi, key="d"))
            rows.append(row)
            print(json.dumps(row), flush=True)
            with open(args.out, "w") as f:
                json.dump(dict(s=args.s, rows=rows), f, indent=1)


if __name__ == "__main__":
    main()
