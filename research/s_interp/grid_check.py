"""The recommended interpolant read as the query reads it: evaluated on the
query's cached (u, v) grid (GRID_U x GRID_V over the table's u, v box,
u = ln W/(mu R), v = ln(s + KAPPA a0)) and read bilinearly, against the
same interpolant evaluated at the rows directly.

    OMP_NUM_THREADS=1 python research/s_interp/grid_check.py
        [--out research/s_interp/results/grid-check.json]

Recommended: loading branch TPS in (u - 0.5 v, v); rolling branch cubic
(r^3) RBF, degree 1, in (u - v, 0.25 v).  The grid stays in (u, v): the
new coordinates are a linear map of them, so only the spline's input
changes.  Reported: max relative difference grid vs direct evaluation in
d and a at the table's own rows and at the held-out rows, per branch, and
the held-out errors per s read from the grid.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.interpolate import RBFInterpolator

sys.path.insert(0, str(Path(__file__).parent))
from common import ABOVE, BELOW, branch_rows, load, summarise  # noqa: E402

from contactst._query.interpolant import (GRID_U, GRID_V, contact_line_angle,  # noqa: E402
                                          corrections, v_of)
from contactst.theory import style_depth  # noqa: E402

# (alpha, beta, kernel) per branch: spline coordinates (u - alpha v, beta v)
RECOMMENDED = {BELOW: (0.5, 1.0, "thin_plate_spline"), ABOVE: (1.0, 0.25, "cubic")}


def bilinear(gu, gv, F, u, v):
    fu = (np.clip(u, gu[0], gu[-1]) - gu[0]) / (gu[1] - gu[0])
    fv = (np.clip(v, gv[0], gv[-1]) - gv[0]) / (gv[1] - gv[0])
    i, j = np.minimum(fu.astype(int), gu.size - 2), np.minimum(fv.astype(int), gv.size - 2)
    tu, tv = fu - i, fv - j
    return ((1 - tu) * (1 - tv) * F[i, j] + tu * (1 - tv) * F[i + 1, j]
            + (1 - tu) * tv * F[i, j + 1] + tu * tv * F[i + 1, j + 1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path,
                    default=Path(__file__).parent / "results" / "grid-check.json")
    args = ap.parse_args()
    table, hold, h, seam_s = load()
    U, V = np.log(table.W_over_muR), v_of(table.s, table.W_over_muR)
    gu, gv = np.linspace(U.min(), U.max(), GRID_U), np.linspace(V.min(), V.max(), GRID_V)
    UU, VV = np.meshgrid(gu, gv, indexing="ij")
    out = {"recommended": {str(b): list(p) for b, p in RECOMMENDED.items()}, "branches": {}}
    ed_all = np.full(hold.s.size, np.nan)
    ea_all = np.full(hold.s.size, np.nan)
    for b, (alpha, beta, kernel) in RECOMMENDED.items():
        m = branch_rows(table, b)
        um, vm = np.log(m.W_over_muR), v_of(m.s, m.W_over_muR)
        rbf = RBFInterpolator(np.column_stack([um - alpha * vm, beta * vm]),
                              np.column_stack(corrections(m.W_over_muR, m.s, m.d_over_R,
                                                          m.phi_deg)),
                              kernel=kernel, degree=1)
        G = rbf(np.column_stack([(UU - alpha * VV).ravel(), beta * VV.ravel()]))
        Gd, Gp = G[:, 0].reshape(UU.shape), G[:, 1].reshape(UU.shape)
        res = {}
        k = h.inside & ((hold.s >= seam_s) == (b == ABOVE))
        for name, rows in (("table_rows", m), ("held_out_rows", hold.select(k))):
            u, v = np.log(rows.W_over_muR), v_of(rows.s, rows.W_over_muR)
            direct = rbf(np.column_stack([u - alpha * v, beta * v]))
            cd, cp = bilinear(gu, gv, Gd, u, v), bilinear(gu, gv, Gp, u, v)
            d12 = style_depth(rows.W_over_muR, rows.s)
            d_g, d_x = d12 * np.exp(cd), d12 * np.exp(direct[:, 0])
            a_g = np.sin(contact_line_angle(d_g, cp))
            a_x = np.sin(contact_line_angle(d_x, direct[:, 1]))
            res[name] = {"grid_vs_direct_d": float(np.max(np.abs(d_g / d_x - 1))),
                         "grid_vs_direct_a": float(np.max(np.abs(a_g / a_x - 1))),
                         "grid_vs_rows_d": float(np.max(np.abs(d_g / rows.d_over_R - 1))),
                         "grid_vs_rows_a": float(np.max(np.abs(a_g / rows.a_over_R - 1)))}
            if name == "held_out_rows":
                ed_all[k] = np.abs(d_g / rows.d_over_R - 1)
                ea_all[k] = np.abs(a_g / rows.a_over_R - 1)
        out["branches"]["below" if b == BELOW else "above"] = res
        print(b, json.dumps(res), flush=True)
    k = h.inside
    out["held_out_from_grid"] = summarise(ed_all[k], ea_all[k], hold.phi_deg[k], hold.s[k])
    out["held_out_from_grid_off_seam"] = {"max_err_d": float(np.max(ed_all[k & ~h.across_seam])),
                                          "max_err_a": float(np.max(ea_all[k & ~h.across_seam]))}
    for s, e in out["held_out_from_grid"].items():
        print(f"s = {s}: d {100 * e['max_err_d']:.2f}% (at {e['phi_deg_d']:.0f} deg), "
              f"a {100 * e['max_err_a']:.2f}%")
    print("off seam", out["held_out_from_grid_off_seam"])
    args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
