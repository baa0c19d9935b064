"""How the query's interpolation across s answers marches it never saw:
the shipped spline (thin-plate spline of c_d, c_phi in u = ln W/(mu R),
v = ln(s + KAPPA a0)) against sheared/scaled coordinates, other kernels
and a tensor interpolant along each march by its contact-line angle.

    OMP_NUM_THREADS=1 python research/s_interp/coordinates.py
        [--out research/s_interp/results/coordinates.json]

Needs results/direct-marches.json (direct_marches.py) and
results/band-marches.json (band_marches.py).  Each variant is judged by

- held-out: the shipped table's /holdout rows the query answers (its INSIDE
  mask), each read from the branch of its s; max relative error of d and
  a per held-out s and over the groups off the seam, across it (s = 1.75)
  and just above it (s = 2.5);
- loo_rolling / loo_loading: each interior march of a branch answered from
  the branch's other marches (rows inside the neighbours' reach);
- direct: marches at s = 15, 35, 70 on the table's own (unshifted) mesh,
  which separate the interpolation error from the held-out marches' mesh
  difference (up to 0.64% in d at 122 deg at s = 35, 0.86% at s = 15);
- band: rolling marches on the band mesh to 150-160 deg (s = 5, 10, 20,
  30, 35, 50, 70, 100): s = 35 answered from the others, from the others
  without s = 30 (the grid on which the query was 2.8% off), and each
  interior s left out;
- bead: the answer at s = 0.1, W/(mu R) = 0.3 (the benchmark's bead).

Variants of coordinates are applied to both branches; the tensor
interpolant (ln s or 1/s across s) needs s > 0 and is applied to the
rolling branch, the loading branch read by the shipped spline.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from common import (ABOVE, BELOW, bandset, branch_rows, held_out_scores, json_marches,  # noqa: E402
                    load, loo_scores, phi_tensor_fit, rbf_fit, reach_mask, rel_errors,
                    uv_product, uv_sheared)

RESULTS = Path(__file__).parent / "results"
BAND_ALL = (5.0, 10.0, 20.0, 30.0, 50.0, 70.0, 100.0)
BEAD = (0.3, 0.1)  # W/(mu R), s


def variants():
    base = rbf_fit(uv_product)
    v = {"baseline: TPS (u, v)": base}
    for alpha, beta in ((1.0, 1.0), (1.0, 0.5), (1.0, 0.25), (1.0, 0.15), (0.5, 1.0),
                        (0.0, 0.5), (0.0, 2.0)):
        v[f"TPS (u - {alpha:g} v, {beta:g} v)"] = rbf_fit(uv_sheared(alpha, beta))
    v["cubic r^3 (u - v, 0.25 v)"] = rbf_fit(uv_sheared(1.0, 0.25), kernel="cubic")
    v["quintic deg 2 (u - v, 0.25 v)"] = rbf_fit(uv_sheared(1.0, 0.25), kernel="quintic",
                                                   degree=2)
    v["quintic deg 2 (u - v, 0.5 v)"] = rbf_fit(uv_sheared(1.0, 0.5), kernel="quintic",
                                                  degree=2)
    for across, coord in (("cubic", "ln"), ("cubic", "inv"), ("pchip", "ln"), ("linear", "ln")):
        v[f"tensor by phi, {across} in {'ln s' if coord == 'ln' else '1/s'}"] = {
            BELOW: base, ABOVE: phi_tensor_fit(across, coord, extend=0.3)}
    return v


def nan_max(x):
    return float(np.nanmax(x)) if np.isfinite(x).any() else None


def answer(fit, rows_train, rows_test):
    te = rows_test.select(reach_mask(rows_train, rows_test))
    ed, ea, _ = rel_errors(fit(rows_train), te)
    i, j = int(np.nanargmax(ed)), int(np.nanargmax(ea))
    return {"rows": int(te.s.size), "unanswered": int(np.isnan(ed).sum()),
            "max_err_d": float(ed[i]), "phi_deg_d": float(te.phi_deg[i]),
            "max_err_a": float(ea[j]), "phi_deg_a": float(te.phi_deg[j])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=RESULTS / "coordinates.json")
    args = ap.parse_args()
    table, hold, h, seam_s = load()
    roll, loading = branch_rows(table, ABOVE), branch_rows(table, BELOW)
    direct = json_marches(RESULTS / "direct-marches.json")
    band = bandset(RESULTS)
    ms_roll = np.unique(roll.s)
    above = (hold.s > seam_s) & (hold.s < ms_roll[1])
    out = {"seam_s": seam_s, "variants": {}}
    for name, fit in variants().items():
        t0 = time.time()
        per_branch = fit if isinstance(fit, dict) else {BELOW: fit, ABOVE: fit}
        sc, ed, ea = held_out_scores(per_branch, table, hold, h, seam_s)
        k = h.inside & above
        sc["above_seam"] = {"max_err_d": nan_max(ed[k]), "max_err_a": nan_max(ea[k])}
        res = {"held_out": sc,
               "loo_rolling": loo_scores(per_branch[ABOVE], roll),
               "loo_loading": loo_scores(per_branch[BELOW], loading),
               "direct": {f"{s:g}": answer(per_branch[ABOVE], roll, direct.select(direct.s == s))
                          for s in np.unique(direct.s)}}
        fb = per_branch[ABOVE]
        bt = {"35_from_all": answer(fb, band.select(np.isin(band.s, BAND_ALL)),
                                    band.select(band.s == 35.0)),
              "35_without_30": answer(fb, band.select(np.isin(band.s, [s for s in BAND_ALL
                                                                       if s != 30.0])),
                                      band.select(band.s == 35.0))}
        for sk in BAND_ALL[1:-1]:
            bt[f"loo_{sk:g}"] = answer(fb, band.select(np.isin(band.s, [s for s in BAND_ALL
                                                                        if s != sk])),
                                       band.select(band.s == sk))
        res["band"] = bt
        d, phi = per_branch[BELOW](loading)(np.array([BEAD[0]]), np.array([BEAD[1]]))
        res["bead"] = {"d_over_R": float(d[0]), "a_over_R": float(np.sin(phi[0]))}
        out["variants"][name] = res
        ps = sc["per_s"]
        print(f"{name:40s} HO " + " ".join(f"{s}:{100 * ps[s]['max_err_d']:.2f}/"
                                           f"{100 * ps[s]['max_err_a']:.2f}"
                                           for s in ("15", "35", "70"))
              + f" off {100 * sc['off_seam']['max_err_d']:.2f}/{100 * sc['off_seam']['max_err_a']:.2f}"
              + " | band35 " + " ".join(f"{100 * bt[k]['max_err_d']:.2f}/{100 * bt[k]['max_err_a']:.2f}"
                                        for k in ("35_from_all", "35_without_30"))
              + f"  ({time.time() - t0:.0f} s)", flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
