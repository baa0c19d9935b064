"""Which fit of G is nearer near the end of a march: the table's (its
local fit reaching over the rows after a size, past the equator among them)
or the same fit on the rows up to that size only (as a march stopped there
has them)?  A march with contact sizes twice as dense near the equator
decides, at the table's last row before the equator that the dense march
passes by three of its own rows (it stops earlier than the table's).

    python research/past_equator/equator_fit_dense.py [--s 0.3 1] [--jobs 2]
        [--out research/past_equator/results/equator-fit-dense.json]

Near the equator the table's sizes are 8-15 deg apart in phi (the contact
line's reference radius grows slowly there while phi grows fast), so the
seven sizes of a local fit span most of the last 40 deg.  The dense march
is the table's march (growth auto, the contact line's cells exempt, the
published mesh) with the ring ratio falling from 1.06 at 0.35 R to 1.03
from 0.9 R out (MeshOptions q_outer): twice the sizes near the equator, on
a mesh whose cells there are half as long radially (at s >= 0.3 halving the
mesh moves W/(mu R) by 0.1% at most below a/R = 0.9).  Its G is read at the
table row's phi (monotone interpolation over its own rows) and compared with
both of the table's.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import h5py
import numpy as np
from joblib import Parallel, delayed
from scipy.interpolate import PchipInterpolator

from contactst._query.table import shipped_table
from contactst._sweep.grid import PUBLISHED_MESH, PUBLISHED_TIP_RINGS
from contactst.solver import SolverOptions, run_march
from contactst.solver.release_rate import energy_release_rate

Q_OUTER = 1.03


def dense_march(s: float) -> dict:
    mesh = replace(PUBLISHED_MESH, q_outer=Q_OUTER)
    r = run_march(s, 150.0, SolverOptions(mesh=mesh, growth="auto", tip_rings=PUBLISHED_TIP_RINGS))
    return {"s": s, "phi": r.phi.tolist(), "G": r.G.tolist(), "failure": r.failure}


def table_march(s: float, phi_limit: float) -> dict:
    """The table's march at s, its last row before the equator that the
    dense march passes by DENSE_ROWS_PAST rows or more, and G there from all
    its rows and from the rows up to that one."""
    with h5py.File(shipped_table(), "r") as f:
        g = next(g for g in f["marches"].values() if float(g.attrs["s"]) == s)
        phi, area, gamma, G = (g[k][()] for k in ("phi", "area", "Gamma", "G"))
    i = int(np.flatnonzero((phi <= np.pi / 2) & (phi <= phi_limit))[-1])
    G_cut = energy_release_rate(area[:i + 1], gamma[:i + 1])[0][-1]
    return {"phi": phi, "G": G, "i": i, "G_cut": float(G_cut)}


# so that the dense march's own fit at the compared row is a centred one
DENSE_ROWS_PAST = 3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[0.3, 1.0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results"
                                         / "equator-fit-dense.json"))
    args = ap.parse_args()
    dense = Parallel(n_jobs=args.jobs)(delayed(dense_march)(s) for s in args.s)
    out = {}
    for s, d in zip(args.s, dense):
        pd, Gd = np.asarray(d["phi"]), np.asarray(d["G"])
        t = table_march(s, pd[-1 - DENSE_ROWS_PAST])
        i = t["i"]
        phi_i = t["phi"][i]
        G_dense = float(PchipInterpolator(pd, Gd)(phi_i))
        below = int(np.sum(pd <= np.pi / 2))
        row = {"phi_deg": float(np.degrees(phi_i)),
               "table_sizes_within_20_deg_below": int(np.sum(
                   (t["phi"] <= phi_i) & (t["phi"] > phi_i - np.radians(20)))),
               "dense_sizes_within_20_deg_below": int(np.sum(
                   (pd <= phi_i) & (pd > phi_i - np.radians(20)))),
               "dense_reach_deg": float(np.degrees(pd[-1])),
               "dense_rows_past_phi": int(pd.size - np.sum(pd <= phi_i)),
               "dense_rows_below_equator": below,
               "table_rows_past": int(t["phi"].size - i - 1),
               "G_table": float(t["G"][i]), "G_cut": t["G_cut"], "G_dense": G_dense,
               "table_vs_dense": float(t["G"][i] / G_dense - 1),
               "cut_vs_dense": float(t["G_cut"] / G_dense - 1),
               "dense_failure": d["failure"]}
        out[f"{s:g}"] = row
        print(f"s = {s:g}, phi = {row['phi_deg']:.1f} deg ({row['table_rows_past']} table rows "
              f"after it): table's fit {row['table_vs_dense']:+.2%}, "
              f"without the rows past {row['cut_vs_dense']:+.2%} against the dense march's G "
              f"(its reach {row['dense_reach_deg']:.1f} deg)")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w") as fh:
        json.dump({"q_outer": Q_OUTER, "marches": out}, fh, indent=1)


if __name__ == "__main__":
    main()
