"""The landing-root fix changes nothing below the equator.

Runs the rolling march twice on the coarse mesh, with roll_angle as it is and
with the old rule (the root nearer to alpha = 0), and compares Gamma, d, G
state by state while both march.  Below the point where the two roots
swap (past 90 deg) the results must be bit-identical, so the agreement of
'rolling' with 'loading' measured before (< 0.6% in G) carries over.

    python below_equator_identity.py --s 10 --q 1.15
"""
from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse

import numpy as np

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver import rolling


def old_roll_angle(b, v):
    lv = np.hypot(*v)
    beta_b, beta_v = np.arctan2(b[1], b[0]), np.arctan2(v[1], v[0])
    target = np.arccos(-0.5 * lv)
    cands = np.array([beta_b + target, beta_b - target])
    alphas = (cands - beta_v + np.pi) % (2 * np.pi) - np.pi
    return float(alphas[np.argmin(np.abs(alphas))])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s", type=float, default=10.0)
    ap.add_argument("--q", type=float, default=1.15)
    args = ap.parse_args()
    opts = SolverOptions(mesh=MeshOptions(q=args.q, r_fine=3.5), growth="rolling")
    new = run_march(args.s, 150.0, opts)
    fixed = rolling.roll_angle
    rolling.roll_angle = old_roll_angle
    try:
        old = run_march(args.s, 150.0, opts)
    finally:
        rolling.roll_angle = fixed
    n = min(new.phi.size, old.phi.size)
    same = np.nonzero(new.gamma_energy[:n] == old.gamma_energy[:n])[0]
    last_same = same[-1] if same.size else -1
    print(f"s = {args.s:g}, q = {args.q}: new reach {np.degrees(new.phi[-1]):.2f} deg, "
          f"old reach {np.degrees(old.phi[-1]):.2f} deg")
    print(f"identical Gamma for the first {last_same + 1} of {n} common states "
          f"(up to phi = {np.degrees(new.phi[last_same]):.2f} deg)")
    k = new.phi <= old.phi[-1] + 1e-12
    m = min(k.sum(), old.phi.size)
    # G comes from a 7-point fit, so it differs near the old march's end only
    inner = slice(0, max(m - 4, 0))
    print("max |G_new/G_old - 1| over states >= 4 before the old end:",
          float(np.max(np.abs(new.G[inner] / old.G[inner] - 1))))


if __name__ == "__main__":
    main()
