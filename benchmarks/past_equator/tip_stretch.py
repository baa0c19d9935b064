"""The free surface ahead of the contact line in the last states of a rolling
march: its stretches and where the worst cell is (notes section 10.8).

    python tip_stretch.py --s 10 --q 1.03 --law '{"skin": 0.1}' --out results/surface-law/tip-s10-q1.03-skin0.1.json

For the last `--last` accepted states before the march stops: the contact
line's polar angle, min nodal J and where that cell is (reference centre,
current distance from the contact line), and for the first five free edges
ahead of the contact line their stretch along the surface (lambda_s, current
over reference chord), the areal strain J_s - 1 and the hoop stretch
lambda_theta (Gauss-point means), with the edges' distances from the contact
line.  OMP_NUM_THREADS=1 is set before numpy loads.
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json

import numpy as np

from contactst.solver import MeshOptions
from contactst.solver.contact import polar_angle, sphere_centre
from tip_resolution import capture, surface_stretch


def describe(k: dict, n_edges: int = 5) -> dict:
    hs, x = k["hs"], k["x"]
    cl = k["saved"][0][-1]
    xc = sphere_centre(k["delta"]) + k["saved"][1][-1]
    J = hs.bulk.nodal_volume_ratio(x)
    cell = int(np.unravel_index(np.argmin(J), J.shape)[0])
    centre = hs.positions(x, hs.mesh.t[:, cell]).mean(axis=0)
    i = int(np.nonzero(hs.surface.edge_nodes[:, 0] == cl)[0][0])
    es, et = hs.surface.strains(x)
    sl = slice(i, i + n_edges)
    return dict(phi_deg=float(np.degrees(polar_angle(k["saved"][1][-1]))), min_nodal_J=float(J.min()),
                worst_cell_reference=hs.mesh.p[:, hs.mesh.t[:, cell]].mean(axis=1).tolist(),
                worst_cell_distance=float(np.hypot(*(centre - xc))),
                edges=[dict(d=e["d"], stretch=e["stretch"]) for e in surface_stretch(hs, x, cl, xc, n_edges)],
                areal_strain=((1 + es) * (1 + et) - 1)[sl].mean(axis=1).tolist(),
                hoop_stretch=(1 + et)[sl].mean(axis=1).tolist())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, default=10.0)
    ap.add_argument("--q", type=float, default=1.06)
    ap.add_argument("--law", type=json.loads, default={})
    ap.add_argument("--last", type=int, default=4)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    r, kept = capture(args.s, MeshOptions(q=args.q, r_fine=3.5), args.law)
    rows = [describe(kept[step]) for step in sorted(kept)[-args.last:]]
    for row in rows:
        print(f"phi {row['phi_deg']:6.1f}  min J {row['min_nodal_J']:6.3f} at {row['worst_cell_distance']:.3f} R"
              f"  lambda_s {[round(e['stretch'], 2) for e in row['edges']]}"
              f"  J_s-1 {np.round(row['areal_strain'], 2).tolist()}"
              f"  lambda_theta {np.round(row['hoop_stretch'], 2).tolist()}")
    with open(args.out, "w") as f:
        json.dump(dict(s=args.s, q=args.q, law=args.law, failure=r.failure, rows=rows), f, indent=1)


if __name__ == "__main__":
    main()
