"""Does the accepted state survive a finer tip?  Re-solve accepted states of the
default rolling march on tip meshes of several resolutions (solver/remesh.py)
and report min nodal J at the tip and the stretch of the free surface next
to the contact line.

    python tip_resolution.py --s 100 --out results/tip-resolution-s100.json

1. The default march (q = 1.06, r_fine = 3.5, nodal guard, chord path) runs,
   and the last equilibrium before each contact step is kept (the hook in
   rolling.py that a remesh would use is replaced by a recorder).
2. Each kept state is remeshed about its contact line (a polar mesh in the
   reference, space='reference', first ring h_ref; or the current-
   configuration mesh, space='current'), transferred, and re-solved at zero
   load with the nodal guard off; the guard's number (min nodal J in the tip
   patch) and the energy change are recorded, with the free-surface stretch
   (current / reference length) of the first edges ahead of the contact line.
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
from contactst.solver import remesh as rm
from contactst.solver import rolling
from contactst.solver.contact import BondedSet, polar_angle, sphere_centre
from contactst.solver.equilibrium import LinearContext, solve_state


def capture(s: float, mesh: MeshOptions, surface_elasticity: dict | None = None):
    """The last equilibrium before every contact step of the default march
    (its failing step included), with the paper's surface tension or a
    surface law (solver/surface_stress.py)."""
    kept = {}

    def recorder(hs, saved, state, options, solve_kw, profile_nodes, step, reason):
        kept[step] = dict(hs=hs, x=state.x.copy(), delta=state.delta,
                          saved=(saved[0].copy(), saved[1].copy()))
        raise rolling.ConvergenceError("recorded")

    real = rolling._remeshed
    rolling._remeshed = recorder
    try:
        # edge_max = 0: the recorder is called before every roll (and at the
        # failure); it refuses, so the march is the default one.
        r = run_march(s, 150, SolverOptions(mesh=mesh, growth="rolling",
                                            remesh=rm.RemeshOptions(edge_max=0.0, j_trigger=None,
                                                                    max_tries=1)),
                      surface_elasticity=surface_elasticity)
    finally:
        rolling._remeshed = real
    return r, kept


def surface_stretch(hs, x, cl, xc, n=6):
    E = hs.surface.edge_nodes
    i = int(np.nonzero(E[:, 0] == cl)[0][0])
    out = []
    for e in E[i:i + n]:
        P = hs.positions(x, e)
        out.append(dict(d=float(np.hypot(*(0.5 * (P[0] + P[2]) - xc))),
                        stretch=float(np.hypot(*(P[2] - P[0])) / (hs.X[0, e[2]] - hs.X[0, e[0]]))))
    return out


def on_remeshed_tip(k: dict, ro: rm.RemeshOptions):
    """A captured state on the remeshed tip: the new half-space, the state
    transferred, and its bonded nodes and offsets (the contact line last;
    the new surface nodes on bonded edges bonded where they are)."""
    hs, x, delta, saved = k["hs"], k["x"], k["delta"], k["saved"]
    arrays, patch, log = rm.remesh_tip(hs, x, saved[0], ro)
    new = hs.on_mesh(arrays)
    xn = rm.transfer(hs, x, new, patch)
    nodes, offsets, _ = rm.carried_bonds(hs, new, xn, saved, delta)
    return new, xn, nodes, offsets, log


def resolve(k: dict, ro: rm.RemeshOptions) -> dict:
    hs, x, delta, saved = k["hs"], k["x"], k["delta"], k["saved"]
    new, xn, nodes, offs, log = on_remeshed_tip(k, ro)
    b = BondedSet(new.n_nodes, new.n_dofs, new.fixed_dofs, new.X)
    b.bond(nodes, offs)
    xn = b.expand(b.restrict(xn, delta), xn)
    xc = sphere_centre(delta) + saved[1][-1]
    st = solve_state(new, b, xn, delta, mode="load", load=0.0, linear=LinearContext(new),
                     nodal_guard=False, min_jacobian=-1e3)
    return dict(min_J_tip=rm.tip_min_nodal_jacobian(new, st.x, xc, ro.radius),
                energy_rel_change=float(new.energy(st.x) / hs.energy(x) - 1),
                delta_rel_change=float(st.delta / delta - 1),
                stretch=surface_stretch(new, st.x, b.nodes[-1], xc), cells=log["new_cells"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, default=100.0)
    ap.add_argument("--h-ref", type=float, nargs="+", default=[0.016, 0.004, 0.001])
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    mesh = MeshOptions(r_fine=3.5)
    r, kept = capture(args.s, mesh)
    phis = np.degrees(r.phi)
    rows = []
    for step in sorted(kept):
        k = kept[step]
        phi = float(np.degrees(polar_angle(k["saved"][1][-1])))
        if phi < 50:
            continue
        xc = sphere_centre(k["delta"]) + k["saved"][1][-1]
        row = dict(step=step, phi_deg=phi,
                   default_mesh=dict(min_J_tip=rm.tip_min_nodal_jacobian(k["hs"], k["x"], xc, 0.3),
                                     stretch=surface_stretch(k["hs"], k["x"], k["saved"][0][-1], xc)),
                   reference_polar={}, current=None)
        for h in args.h_ref:
            try:
                row["reference_polar"][str(h)] = resolve(k, rm.RemeshOptions(space="reference", h_ref=h))
            except Exception as err:  # noqa: BLE001 - record and go on
                row["reference_polar"][str(h)] = dict(error=str(err))
        try:
            row["current"] = resolve(k, rm.RemeshOptions(h=0.01, grade=0.4, fan=6))
        except Exception as err:  # noqa: BLE001
            row["current"] = dict(error=str(err))
        rows.append(row)
        print(json.dumps(dict(phi=round(phi, 1), default=round(row["default_mesh"]["min_J_tip"], 3),
                              polar={h: round(v.get("min_J_tip", np.nan), 3)
                                     for h, v in row["reference_polar"].items()},
                              current=round(row["current"].get("min_J_tip", np.nan), 3))),
              flush=True)
        with open(args.out, "w") as f:
            json.dump(dict(s=args.s, march_phi_deg=phis.tolist(), failure=r.failure, rows=rows),
                      f, indent=1)


if __name__ == "__main__":
    main()
