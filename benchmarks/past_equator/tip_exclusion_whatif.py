"""What if the nodal guard ignored the cells at the contact line?

A what-if, not a feature: tip_resolution.py shows that the cells touching the
contact line fold whenever the tip is resolved finely enough (at every phi
from 52 deg on, the finer the tip the lower min J), while the energy of the
state changes by < 1e-5.  Here the nodal guard (J > 0 at every P2 node) is
applied to every cell except those with a vertex at the contact line or at
the nodes being rolled (monkeypatched for this script only); the quadrature-
point guard (J >= 0.05) is kept everywhere.  Prints the reach and the
oracles of each march as JSON.

    python tip_exclusion_whatif.py --s 100 10 1 --out results/tip-exclusion-q1.06.json
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse
import json

import numpy as np

from contactst.solver import rolling
from contactst.solver.bulk import Bulk
from remesh_reach import run

EXCLUDE: list[np.ndarray] = []
_real_min_nodal = Bulk.min_nodal_jacobian
_real_roll = rolling._roll


def _min_nodal_excluding(self, x):
    Jp = self.nodal_jacobian(x)
    ed = self._nodes_dofs
    X_r = self.node_coords[0, ed].T
    u_r = x[ed].T
    J = np.where(X_r > 0, Jp * (1 + u_r / np.where(X_r > 0, X_r, 1.0)), np.inf)
    if EXCLUDE:
        tip = np.isin(ed[:3], np.concatenate(EXCLUDE)).any(axis=0)
        J = J[~tip]
    return float(np.min(J))


def _roll(hs, bonds, nodes, state, *args, **kw):
    EXCLUDE[:] = [np.array([bonds.nodes[-1]]), np.asarray(nodes)]
    try:
        return _real_roll(hs, bonds, nodes, state, *args, **kw)
    finally:
        EXCLUDE[:] = [np.asarray(nodes[-1:])]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, nargs="+", default=[100.0])
    ap.add_argument("--q", type=float, default=1.06)
    ap.add_argument("--remesh", default="none", help="RemeshOptions as JSON, or 'none'")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    Bulk.min_nodal_jacobian = _min_nodal_excluding
    rolling._roll = _roll
    rows = []
    for s in args.s:
        EXCLUDE.clear()
        row = dict(variant="tip-excluded nodal guard") | run(
            s, args.q, None if args.remesh == "none" else json.loads(args.remesh), 150.0)
        rows.append(row)
        print(json.dumps({k: v for k, v in row.items() if k not in ("states", "remesh_log")}),
              flush=True)
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=1, default=float)


if __name__ == "__main__":
    main()
