"""Prototype: does a compliant bond near the contact line keep a finely resolved
tip from folding?  (issue 6; an experiment, not solver code.)

A bonded node i within `band` (reference distance) of the contact line is held
by a spring of stiffness k per unit reference area instead of rigidly:
    E_s = sum_i (k A_i / 2) |p_i - c(delta) - b_i|^2,
with A_i the lumped (P2, 1/6-4/6-1/6) axisymmetric surface area of node i and
b_i its offset from the sphere's centre when it was bonded.  A line force sigma
spread over a length l by springs opens them by about sigma/(k l), so
k = sigma / l^2 (here mu = R = 1: k = s / l^2) makes l the regularising
length: the gap there is about l.  l rises in steps (continuation),
each solve from the last state.

The states of the default s = 100 march are captured (tip_resolution.capture),
remeshed at the tip (polar reference mesh, first ring h_ref) and re-solved with
rigid bonds; then the band's bonds become springs (anchors where the nodes
are) and the state is re-solved at zero load, l rising.  Reported: min nodal J
in the tip patch, and the energy (with E_s) and delta against the rigid state
on the same tip.  The solver's residual and tangent are extended here by
monkeypatching (reference SuperLU path only): an experiment, not solver code.

    python compliant_bonds.py --out results/compliant-bonds-s100.json
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import sys

import numpy as np
import scipy.sparse as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tip_resolution import capture, on_remeshed_tip  # noqa: E402

from contactst.solver import MeshOptions  # noqa: E402
from contactst.solver import equilibrium as eq  # noqa: E402
from contactst.solver import remesh as rm  # noqa: E402
from contactst.solver.contact import BondedSet, polar_angle, sphere_centre  # noqa: E402
from contactst.solver.halfspace import HalfSpace  # noqa: E402
from contactst.solver.linalg import Factorization, LinearSolveError  # noqa: E402


class CompliantBonds(BondedSet):
    """A bonded set whose `spring_nodes` are free dofs held by springs."""

    sn = None

    def set_springs(self, hs, nodes, anchors, k):
        self.hs = hs
        self.sn = np.asarray(nodes)
        self.anchor = np.asarray(anchors)          # offsets from the centre, (m, 2)
        self.w = k * lumped_area(hs, self.sn)     # k A_i
        n = hs.n_nodes
        self.pos_r = np.searchsorted(self.free, self.sn)
        self.pos_z = np.searchsorted(self.free, self.sn + n)
        assert np.all(self.free[self.pos_r] == self.sn) and np.all(self.free[self.pos_z] == self.sn + n)

    def gaps(self, x, delta):
        return self.hs.positions(x, self.sn) - sphere_centre(delta) - self.anchor

    def spring_energy(self, x, delta):
        g = self.gaps(x, delta)
        return float(0.5 * np.sum(self.w[:, None] * g * g))

    def spring_residual(self, x, delta):
        g = self.gaps(x, delta)
        r = np.zeros(self.n_unknowns)
        np.add.at(r, self.pos_r, self.w * g[:, 0])
        np.add.at(r, self.pos_z, self.w * g[:, 1])
        r[-1] += np.sum(self.w * g[:, 1])  # c_z = 1 - delta: d(gap_z)/d(delta) = +1
        return r

    def spring_tangent(self):
        N, D = self.n_unknowns, self.n_unknowns - 1
        rows = np.concatenate([self.pos_r, self.pos_z, self.pos_z, np.full(self.sn.size, D), [D]])
        cols = np.concatenate([self.pos_r, self.pos_z, np.full(self.sn.size, D), self.pos_z, [D]])
        vals = np.concatenate([self.w, self.w, self.w, self.w, [self.w.sum()]])
        return sp.csr_matrix((vals, (rows, cols)), shape=(N, N))


def lumped_area(hs, nodes):
    """Row-sum lumped axisymmetric reference area of surface nodes (P2 edges)."""
    E = hs.surface.edge_nodes
    area = np.zeros(hs.n_nodes)
    for e in E:
        r = hs.X[0, e]
        h = r[2] - r[0]
        for node, wgt in zip(e, (1 / 6, 4 / 6, 1 / 6)):
            area[node] += wgt * h * 2 * np.pi * max(hs.X[0, node], 0.0)
    return area[nodes]


_rhs0 = eq._rhs


def _rhs(hs, bonds, x, delta, mode, node, load):
    b, P, row = _rhs0(hs, bonds, x, delta, mode, node, load)
    if isinstance(bonds, CompliantBonds) and bonds.sn is not None and mode == "load":
        rs = bonds.spring_residual(x, delta)
        b = b + rs
        P = P + rs[-1]
    return b, P, row


_init0 = eq.BorderedLU.__init__


def _init(self, hs, bonds, x, linear=None):
    if not isinstance(bonds, CompliantBonds) or bonds.sn is None:
        return _init0(self, hs, bonds, x, linear)
    self.bonds, self.version, self.delta, self._z2 = bonds, bonds.version, np.nan, None
    try:
        K = (bonds.Tt @ hs.tangent(x) @ bonds.T).tocsr() + bonds.spring_tangent()
        self.lu = Factorization(K.tocsr())
        self._z2 = self.lu.solve(self._e())
    except LinearSolveError as err:
        raise eq.ConvergenceError(f"tangent: {err}") from err


eq._rhs = _rhs
eq.BorderedLU.__init__ = _init


def tip_state(k: dict, h_ref: float, band: float):
    """The captured state on a polar tip of first ring h_ref, its bonds split
    into rigid ones and the band's (within `band` R of the contact line, in
    the reference), re-solved with all bonds rigid."""
    delta, saved = k["delta"], k["saved"]
    ro = rm.RemeshOptions(space="reference", h_ref=h_ref)
    new, xn, nodes, offs, _ = on_remeshed_tip(k, ro)
    cl = nodes[-1]
    rigid = BondedSet(new.n_nodes, new.n_dofs, new.fixed_dofs, new.X)
    rigid.bond(nodes, offs)
    xr = rigid.expand(rigid.restrict(xn, delta), xn)
    st = eq.solve_state(new, rigid, xr, delta, mode="load", load=0.0, nodal_guard=False,
                        min_jacobian=-1e3, max_iter=60)
    soft = new.X[0, nodes] > new.X[0, cl] - band
    return new, st, nodes, offs, soft, sphere_centre(delta) + saved[1][-1], ro.radius


def soften(new, st, nodes, offs, soft, xc, radius, ells):
    """From the rigid state, the band's bonds made springs of regularising
    length l (k = s / l^2), l rising through `ells`, each solve from the last;
    stops at the first that does not converge."""
    b = CompliantBonds(new.n_nodes, new.n_dofs, new.fixed_dofs, new.X)
    b.bond(nodes[~soft], offs[~soft])
    e_rigid, d_rigid = new.energy(st.x), st.delta
    x, delta = st.x, st.delta
    out = []
    for ell in ells:
        b.set_springs(new, nodes[soft], offs[soft], new.s / ell ** 2)
        try:
            s2 = eq.solve_state(new, b, x, delta, mode="load", load=0.0, nodal_guard=False,
                                min_jacobian=-1e3, max_iter=60)
        except eq.ConvergenceError as err:
            out.append(dict(ell=ell, error=str(err)[:120]))
            break
        x, delta = s2.x, s2.delta
        out.append(dict(ell=ell, min_J_tip=float(rm.tip_min_nodal_jacobian(new, x, xc, radius)),
                        energy_rel=float((new.energy(x) + b.spring_energy(x, delta)) / e_rigid - 1),
                        delta_rel=float(delta / d_rigid - 1),
                        max_gap=float(np.max(np.hypot(*b.gaps(x, delta).T)))))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, default=100.0)
    ap.add_argument("--phi", type=float, nargs="+", default=[75, 95, 105])
    ap.add_argument("--h-ref", type=float, nargs="+", default=[0.016, 0.004, 0.001])
    ap.add_argument("--ell", type=float, nargs="+", default=[0.001, 0.002, 0.004, 0.008, 0.016, 0.032])
    ap.add_argument("--band", type=float, default=0.3)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    r, kept = capture(args.s, MeshOptions(r_fine=3.5))
    by_phi = {float(np.degrees(polar_angle(k["saved"][1][-1]))): k for k in kept.values()}
    rows = []
    for target in args.phi:
        phi = min(by_phi, key=lambda p: abs(p - target))
        for h in args.h_ref:
            new, st, nodes, offs, soft, xc, radius = tip_state(by_phi[phi], h, args.band)
            row = dict(phi=round(phi, 1), h_ref=h, soft_nodes=int(soft.sum()),
                       rigid_min_J_tip=float(rm.tip_min_nodal_jacobian(new, st.x, xc, radius)),
                       compliant=soften(new, st, nodes, offs, soft, xc, radius, args.ell))
            print(json.dumps(dict(phi=row["phi"], h_ref=h, rigid=round(row["rigid_min_J_tip"], 3),
                                  J={c["ell"]: round(c.get("min_J_tip", np.nan), 3) for c in row["compliant"]},
                                  dE={c["ell"]: float(f"{c.get('energy_rel', np.nan):.1e}") for c in row["compliant"]})),
                  flush=True)
            rows.append(row)
            with open(args.out, "w") as f:
                json.dump(dict(s=args.s, band=args.band, rows=rows), f, indent=1)


if __name__ == "__main__":
    main()
