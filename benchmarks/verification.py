"""Accuracy benchmark: marches against the closed forms, printed as the tables
README quotes.

    python benchmarks/verification.py --s 0 1 10 50 100 [--q 1.03] [--phi-max 90]
    python benchmarks/verification.py --s 0 --q 1.06 1.03 --at 0.1 0.2 0.3 0.5   # mesh study
    python benchmarks/verification.py --s 0 --q-outer 1.12 1.17 --phi-max 50   # s = 0 to a/R 0.75

For every march: W/(mu R) against JKR and d/R against JKR's d(W) at chosen a/R
(s = 0), d/R against the liquid limit W/sigma and against Style's eq (12), and
the energy balance |Gamma_work/Gamma_energy - 1|.  Values at a chosen a/R are
interpolated (cubic, in ln A) between the march's contact sizes.
"""

from __future__ import annotations

import argparse
import itertools
import json

import numpy as np
from scipy.interpolate import CubicSpline

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.theory import jkr_depth_from_w, jkr_work, liquid_contact_radius, style_depth


def at(result, field, a):
    """field interpolated at contact radius a (below the equator, a is monotonic)."""
    x = np.log(result.a_over_R)
    return float(CubicSpline(x, getattr(result, field))(np.log(a)))


def report(result, a_points):
    s = result.s
    past_seed = result.a_over_R > 3 * result.options["a_seed"]
    out = {"s": s, "q": result.options["mesh"]["q"], "domain_radius": result.options["domain_radius"],
           "unknowns": int(result.n_dofs), "contact_sizes": int(result.phi.size),
           "a_max": float(result.a_over_R.max()), "wall_s": round(result.wall_time, 1),
           "failure": result.failure,
           "energy_balance_max": float(np.nanmax(np.abs(result.Gamma_work[past_seed] /
                                                        result.Gamma[past_seed] - 1)))}
    rows = []
    for a in a_points:
        if not result.a_over_R[past_seed].min() <= a <= result.a_over_R.max():
            continue
        w, d = at(result, "G", a), at(result, "d_over_R", a)
        row = {"a_over_R": a, "W_over_muR": w, "d_over_R": d,
               "d_vs_eq12": d / style_depth(w, s) - 1}
        if s == 0:
            row["W_vs_JKR"] = w / jkr_work(a) - 1
            row["d_vs_JKR_d(W)"] = d / jkr_depth_from_w(w) - 1
        else:
            ws = w / s
            row["W_over_sigma"] = ws
            row["d_vs_liquid"] = d / ws - 1
            if ws <= 2:
                row["a_vs_liquid"] = a / liquid_contact_radius(ws) - 1
        rows.append(row)
    out["at"] = rows
    return out


def _plain(o):
    return o.item() if hasattr(o, "item") else str(o)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[0.0, 1.0, 10.0, 50.0, 100.0])
    ap.add_argument("--q", type=float, nargs="+", default=[MeshOptions().q])
    ap.add_argument("--q-outer", type=float, nargs="+", default=[None],
                    help="graded meshes: ring ratio rising from q to this by r = 0.9 R")
    ap.add_argument("--growth", default=SolverOptions().growth, help="'loading' or 'rolling'")
    ap.add_argument("--domain-radius", type=float, nargs="+", default=[None])
    ap.add_argument("--a-seed", type=float, nargs="+", default=[SolverOptions().a_seed])
    ap.add_argument("--phi-max", type=float, default=90.0)
    ap.add_argument("--at", type=float, nargs="+", default=[0.1, 0.2, 0.3, 0.5, 0.7, 0.9])
    ap.add_argument("--out", default=None, help="append JSON lines here")
    args = ap.parse_args()
    for s in args.s:
        for q, qo, L, seed in itertools.product(args.q, args.q_outer, args.domain_radius,
                                                args.a_seed):
            opts = SolverOptions(mesh=MeshOptions(q=q, q_outer=qo, domain_radius=L),
                                 a_seed=seed, growth=args.growth)
            rep = report(run_march(s, args.phi_max, opts), args.at)
            rep["a_seed"], rep["q_outer"], rep["growth"] = seed, qo, args.growth
            print(json.dumps(rep, default=_plain), flush=True)
            if args.out:
                with open(args.out, "a") as fh:
                    fh.write(json.dumps(rep, default=_plain) + "\n")


if __name__ == "__main__":
    main()
