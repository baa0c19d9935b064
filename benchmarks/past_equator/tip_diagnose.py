"""Where the rolling march inverts: the deformed mesh near the contact line.

    python tip_diagnose.py --s 100 --q 1.15 [--mesh diagonal=flipped] --png tip.png

Keeps the input state of every roll (monkeypatching rolling._roll); when the
march stops, re-rolls the failing edge with the J guard relaxed, so the state
that trips the guard can be looked at, and reports which cell holds min J
(relative to the new contact vertex) and the angles of the fan there.
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json

import numpy as np

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver import rolling, equilibrium, neohooke

kept = {}
_orig_roll = rolling._roll


def _keep(hs, bonds, nodes, state, samples, solve_kw, max_halvings=6, path="rigid"):
    kept.update(hs=hs, nodes=nodes.copy(), state=state, bond_nodes=bonds.nodes.copy(),
                bond_offsets=bonds.offsets.copy(), bonds=bonds)
    return _orig_roll(hs, bonds, nodes, state, samples, solve_kw, max_halvings, path=path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, default=100.0)
    ap.add_argument("--q", type=float, default=1.15)
    ap.add_argument("--mesh", nargs="*", default=[])
    ap.add_argument("--png", default=None)
    args = ap.parse_args()
    extra = {k: json.loads(v) if v[:1] in "0123456789-[{tfn" else v
             for k, v in (i.split("=", 1) for i in args.mesh)}
    rolling._roll = _keep
    r = run_march(args.s, 170.0, SolverOptions(mesh=MeshOptions(q=args.q, **extra),
                                                growth="rolling"))
    print("reach", np.degrees(r.phi[-1]), r.failure)
    hs, st = kept["hs"], kept["state"]
    # Re-roll the failing edge with the guard at -inf to see the state.
    bonds = rolling.BondedSet(hs.n_nodes, hs.n_dofs, hs.fixed_dofs, hs.X)
    bonds.bond(kept["bond_nodes"], kept["bond_offsets"])
    orig = equilibrium.solve_state

    def loose(*a, **k):
        k["min_jacobian"] = -np.inf
        return orig(*a, **k)
    rolling.solve_state = loose
    lin = equilibrium.LinearContext(hs, "auto")
    try:
        st2, *_ = _orig_roll(hs, bonds, kept["nodes"], st, 8, dict(xtol=1e-10, max_iter=25,
                                                                    linear=lin), path="chord")
    except Exception as e:  # noqa
        print("re-roll failed:", e)
        st2 = st
    rolling.solve_state = orig
    for name, x in (("before roll", st.x), ("after roll", st2.x)):
        H, _ = hs.bulk.fields(x)
        J = 1 + neohooke.volume_change(H)
        e, qp = np.unravel_index(np.argmin(J), J.shape)
        tri = hs.mesh.t[:, e]
        tip = kept["nodes"][-1]
        print(f"{name}: min J {J.min():.3f} in cell {e} (vertices {tri}, new contact node {tip},"
              f" old contact node {kept['bond_nodes'][-1]}); cell J range {J[e].min():.3f}..{J[e].max():.3f}")
        pos = hs.positions(x, tri)
        print("   cell vertices current:", np.round(pos, 4).tolist())
        print("   cell vertices reference:", np.round(hs.X[:, tri].T, 4).tolist())
    if args.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, 2, figsize=(12, 6))
        c = np.array([0.0, 1 - st2.delta])
        for ax, (x, title) in zip(axs, ((st.x, "before the failing roll"),
                                        (st2.x, "after it (guard off)"))):
            P = hs.positions(x, np.arange(hs.mesh.p.shape[1]))
            H, _ = hs.bulk.fields(x)
            J = 1 + neohooke.volume_change(H)
            ax.tripcolor(P[:, 0], P[:, 1], hs.mesh.t.T, facecolors=J.min(axis=1),
                         edgecolors="k", linewidth=0.3, cmap="RdYlGn", vmin=0, vmax=1.5)
            tip = hs.positions(x, kept["nodes"][-1:])[0]
            th = np.linspace(0, 2 * np.pi, 400)
            cc = np.array([0.0, 1 - (st.delta if x is st.x else st2.delta)])
            ax.plot(cc[0] + np.cos(th), cc[1] + np.sin(th), "b-", lw=0.8)
            w = 0.35
            ax.set_xlim(tip[0] - w, tip[0] + w)
            ax.set_ylim(tip[1] - w, tip[1] + w)
            ax.set_aspect("equal")
            ax.set_title(title + " (colour: min J per cell)")
        fig.savefig(args.png, dpi=110)


if __name__ == "__main__":
    main()
