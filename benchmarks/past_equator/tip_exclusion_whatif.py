"""What if the nodal guard ignored the cells at the contact line?

A what-if, not a feature: tip_resolution.py shows that the cells touching the
contact line fold whenever the tip is resolved finely enough (at every phi
from 52 deg on, the finer the tip the lower min J), while the energy of the
state changes by < 1e-5.  Here the nodal guard (J > 0 at every P2 node) is
applied to every cell except those with a vertex at the contact line or at
the nodes being rolled (monkeypatched for this script only); the quadrature-
point guard (J >= 0.05) is kept everywhere unless --exclude-quad.  Prints the reach and the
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
from remesh_reach import record, run

EXCLUDE: list[np.ndarray] = []   # reference positions (2,) of the excluded vertices
QUAD = [False]                     # exclude the tip cells from the quadrature guard too
_real_min_nodal = Bulk.min_nodal_jacobian
_real_min_quad = Bulk.min_jacobian
_real_roll = rolling._roll


def _tip_cells(self):
    """Cells with a vertex at one of the EXCLUDE reference positions (they
    survive a remesh: bonded and surface nodes keep their reference positions)."""
    ed = self._nodes_dofs if hasattr(self, "_nodes_dofs") else self.ub.element_dofs
    V = self.node_coords[:, ed[:3]]                               # (2, 3, E)
    tip = np.zeros(ed.shape[1], dtype=bool)
    for X in EXCLUDE:
        tip |= np.any(np.hypot(V[0] - X[0], V[1] - X[1]) < 1e-12 * max(1.0, abs(X[0])), axis=0)
    return tip


def _min_nodal_excluding(self, x):
    # the axis nodes do not count, as in Bulk.min_nodal_jacobian
    J = self.nodal_volume_ratio(x)
    J = np.where(self.node_coords[0, self._nodes_dofs].T > 0, J, np.inf)
    if EXCLUDE:
        J = J[~_tip_cells(self)]
    return float(np.min(J))


def _min_quad_excluding(self, x):
    if not (QUAD[0] and EXCLUDE):
        return _real_min_quad(self, x)
    from contactst.solver import neohooke
    H, _ = self.fields(x)
    J = 1.0 + neohooke.volume_change(H)                           # (E, Q)
    return float(J[~_tip_cells(self)].min())


def _roll(hs, bonds, nodes, state, *args, **kw):
    EXCLUDE[:] = [hs.X[:, bonds.nodes[-1]].copy()] + [hs.X[:, n].copy() for n in nodes]
    try:
        return _real_roll(hs, bonds, nodes, state, *args, **kw)
    finally:
        EXCLUDE[:] = [hs.X[:, nodes[-1]].copy()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, nargs="+", default=[100.0])
    ap.add_argument("--q", type=float, default=1.06)
    ap.add_argument("--remesh", default="none", help="RemeshOptions as JSON, or 'none'")
    ap.add_argument("--exclude-quad", action="store_true",
                    help="exclude the tip cells from the quadrature-point guard too")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    QUAD[0] = args.exclude_quad
    Bulk.min_nodal_jacobian = _min_nodal_excluding
    Bulk.min_jacobian = _min_quad_excluding
    rolling._roll = _roll
    rows = []
    for s in args.s:
        EXCLUDE.clear()
        row = dict(variant="tip-excluded nodal guard" + (" and quadrature guard" if QUAD[0] else "")) | run(
            s, args.q, None if args.remesh == "none" else json.loads(args.remesh), 150.0)
        record(rows, row, args.out)


if __name__ == "__main__":
    main()
