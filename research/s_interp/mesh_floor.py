"""What the held-out marches can tell: each held-out march (shifted mesh)
against a march at the same s on the table's own mesh (direct_marches.py),
d and a at the held-out rows' W/(mu R) (PCHIP in ln W along the direct
march), and the signed errors of the baseline and the recommended
interpolant against both, row by row past 85 deg.

    OMP_NUM_THREADS=1 python research/s_interp/mesh_floor.py
        [--out research/s_interp/results/mesh-floor.json]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

sys.path.insert(0, str(Path(__file__).parent))
from common import (ABOVE, branch_rows, json_marches, load, rbf_fit, uv_product,  # noqa: E402
                    uv_sheared)

RESULTS = Path(__file__).parent / "results"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=RESULTS / "mesh-floor.json")
    args = ap.parse_args()
    table, hold, h, seam_s = load()
    roll = branch_rows(table, ABOVE)
    direct = json_marches(RESULTS / "direct-marches.json")
    preds = {"baseline": rbf_fit(uv_product)(roll),
             "recommended": rbf_fit(uv_sheared(1.0, 0.25), kernel="cubic")(roll)}
    out = {}
    for s in np.unique(direct.s):
        m = direct.select(direct.s == s)
        r = hold.select((hold.s == s) & h.inside & (hold.phi_deg > 85))
        r = r.select(np.log(r.W_over_muR) <= np.log(m.W_over_muR).max())
        lnW = np.log(m.W_over_muR)
        d_dir = np.exp(PchipInterpolator(lnW, np.log(m.d_over_R))(np.log(r.W_over_muR)))
        a_dir = PchipInterpolator(lnW, m.a_over_R)(np.log(r.W_over_muR))
        rows = []
        for i in range(r.s.size):
            row = {"phi_deg": float(r.phi_deg[i]),
                   "held_out_vs_direct_d": float(r.d_over_R[i] / d_dir[i] - 1),
                   "held_out_vs_direct_a": float(r.a_over_R[i] / a_dir[i] - 1)}
            for name, p in preds.items():
                d, phi = p(r.W_over_muR[i:i + 1], r.s[i:i + 1])
                row[f"{name}_vs_held_out_d"] = float(d[0] / r.d_over_R[i] - 1)
                row[f"{name}_vs_direct_d"] = float(d[0] / d_dir[i] - 1)
                row[f"{name}_vs_held_out_a"] = float(np.sin(phi[0]) / r.a_over_R[i] - 1)
                row[f"{name}_vs_direct_a"] = float(np.sin(phi[0]) / a_dir[i] - 1)
            rows.append(row)
            print(f"s = {s:g} phi {row['phi_deg']:5.1f}: held-out vs direct d "
                  f"{100 * row['held_out_vs_direct_d']:+.2f}%; query d vs held-out / direct: "
                  + "; ".join(f"{n} {100 * row[f'{n}_vs_held_out_d']:+.2f}/"
                              f"{100 * row[f'{n}_vs_direct_d']:+.2f}%" for n in preds))
        out[f"{s:g}"] = rows
    args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
