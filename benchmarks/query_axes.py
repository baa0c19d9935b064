"""The query and the fit over a table's further parameter: held-out errors,
the choice of coordinate, and what ignoring a film or compressibility costs.

    python benchmarks/query_axes.py --thickness FILE --poisson FILE [--out FILE.json]

FILEs: sweep files of `contactst sweep --preset thickness` and `--preset
poisson` (each with its held-out marches, on a mesh shifted by half a ring
and at values of s and of h/R or nu the table never saw).

1. Held-out errors: every held-out row the query answers (inside the
   table's reach), against the FE, in d and a; per held-out march and
   overall, with the rows across the seam of growth 'auto' (s between the
   last loading and the first rolling march) apart.
2. How the layers are interpolated: linearly or by a natural cubic spline,
   in the default coordinate (R/h for layers, nu) or an alternative (ln h/R;
   ln(1.01 - 2 nu)), by the same held-out errors.
3. The fit on a film: synthetic beads (8 radii from 0.7 to 1.4 times
   R_mid, on one film of thickness h = 2 and 5 R_mid) made from the
   thickness table's query, fitted with h given and on the shipped
   half-space table as if there were no film: without noise, the bias of
   ignoring the film; with 3% noise (20 seeds), the recovery with h given
   and how often the 95% intervals hold the truth.  The same for a gel of
   Poisson's ratio 0.3 fitted as if incompressible (mu = E/3).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from contactst._fit.core import fit_beads
from contactst._fit.surface import Surface
from contactst._fit.synthetic import synthetic_beads
from contactst._query.cache import load_interpolant
from contactst._query.holdout import held_out
from contactst._query.interpolant import Interpolant, build_grid
from contactst._query.table import read_marches, shipped_table

# name: (description, coordinate)
ALTERNATIVES = {"thickness": {"inv_h": ("R/h", lambda h: 1.0 / np.asarray(h, float)),
                              "log_h": ("ln h/R", lambda h: np.log(np.asarray(h, float)))},
                "poisson": {"nu": ("nu", lambda nu: np.asarray(nu, float)),
                            "log_nu": ("ln(1.01 - 2 nu)",
                                       lambda nu: np.log(1.01 - 2 * np.asarray(nu)))}}
# Fit cases: (s at R_mid, W/(mu R_mid)); E and R_mid fixed.  JKR-like, the
# transition and liquid-like, at contact sizes where a film of 2 R matters.
E, R_MID = 3e3, 10e-6
FIT_CASES = ((0.1, 0.1), (1.0, 0.5), (10.0, 5.0))
RADII = R_MID * np.geomspace(0.7, 1.4, 8)
NOISE, SEEDS = 0.03, 20


def held_out_errors(interp: Interpolant, table: Path, axis: str) -> dict:
    h = held_out(table, interp)
    held, inside, seam, err_d, err_a = h.rows, h.inside, h.across_seam, h.err_d, h.err_a
    t = getattr(held, axis)
    marches = []
    for s, x in sorted({(float(s), float(x)) for s, x in zip(held.s, t)}):
        m = (held.s == s) & (t == x)
        k = m & inside
        marches.append({"s": s, axis: x, "rows": int(m.sum()), "inside": int(k.sum()),
                        "phi_max_deg": float(held.phi_deg[m].max()),
                        "phi_max_inside_deg": float(held.phi_deg[k].max()) if k.any() else None,
                        "max_err_d": float(err_d[k].max()) if k.any() else None,
                        "max_err_a": float(err_a[k].max()) if k.any() else None,
                        "seam": bool(seam[m][0])})
    out = {"rows": int(held.s.size), "inside": int(inside.sum()), "marches": marches}
    for name, part in (("off_seam", ~seam), ("seam", seam)):
        k = inside & part
        out[name] = {"rows": int(k.sum()),
                     "max_err_d": float(err_d[k].max()) if k.any() else None,
                     "max_err_a": float(err_a[k].max()) if k.any() else None,
                     "median_err_d": float(np.median(err_d[k])) if k.any() else None,
                     "median_err_a": float(np.median(err_a[k])) if k.any() else None}
    return out


def fit_case(interp_true, surface_fit, s, X, *, thickness=None, poisson=None, given=True,
             noise=0.0, seeds=1):
    """The fitted W and sigma over the truth (medians over seeds) and, with
    noise, how often the 95% intervals hold the truth."""
    mu = E / (2 * (1 + (0.5 if poisson is None else poisson)))
    W, sigma = X * mu * R_MID, s * mu * R_MID
    ratios, covered = [], []
    for seed in range(seeds):
        beads, left = synthetic_beads(interp_true, W, sigma, E, RADII, noise=noise, seed=seed,
                                      thickness=thickness, poisson=poisson)
        if not given:  # the same beads read as if on the incompressible half-space
            beads.h[:] = np.nan
            beads.nu[:] = np.nan
            beads.mu[:] = E / 3.0
        try:
            r = fit_beads(beads, surface_fit)
        except ValueError as err:
            return {"error": str(err)[:300], "beads": len(beads), "left_out": int(left.size)}
        ratios.append((r.W / W, r.sigma / sigma))
        covered.append((r.W_ci[0] <= W <= r.W_ci[1], r.sigma_ci[0] <= sigma <= r.sigma_ci[1]))
    ratios, covered = np.array(ratios), np.array(covered, float)
    out = {"W_over_true": float(np.median(ratios[:, 0])),
           "sigma_over_true": float(np.median(ratios[:, 1])),
           "W_over_sigma_over_true": float(np.median(ratios[:, 0] / ratios[:, 1])),
           "beads": int(len(beads)), "left_out": int(left.size), "seeds": seeds, "noise": noise}
    if seeds > 1:
        out |= {"W_covered": float(covered[:, 0].mean()),
                "sigma_covered": float(covered[:, 1].mean())}
    return out


def fit_rows(interp, surf, half, **gel):
    rows = []
    for s, X in FIT_CASES:
        row = {"s": s, "W_over_muR": X} | gel
        if "thickness" in gel:
            row["h_over_R_mid"] = gel["thickness"] / R_MID
        row["given"] = fit_case(interp, surf, s, X, **gel)
        row["ignored"] = fit_case(interp, half, s, X, given=False, **gel)
        row["given_noisy"] = fit_case(interp, surf, s, X, noise=NOISE, seeds=SEEDS, **gel)
        rows.append(row)
        print(json.dumps(row))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--thickness", type=Path, required=True)
    ap.add_argument("--poisson", type=Path, required=True)
    ap.add_argument("--out", default="benchmarks/query-axes-result.json")
    ap.add_argument("--skip-fit", action="store_true")
    args = ap.parse_args()
    res = {"date": time.strftime("%Y-%m-%d"), "tables": {}}
    interps = {}
    for axis, path in (("thickness", args.thickness), ("poisson", args.poisson)):
        marches = read_marches(path)
        t0 = time.perf_counter()
        interp = Interpolant(build_grid(marches))  # what the first query after install does
        build_s = time.perf_counter() - t0
        interps[axis] = interp
        held = read_marches(path, "holdout")
        entry = {"file": path.name, "file_MB": path.stat().st_size / 1e6, "grid_build_s": build_s,
                 "marches": int(len({(s, x) for s, x in zip(marches.s, getattr(marches, axis))})),
                 "holdout_marches": int(len({(s, x) for s, x in zip(held.s, getattr(held, axis))})),
                 "s_values": np.unique(marches.s).tolist(),
                 "values": np.unique(getattr(marches, axis)).tolist(),
                 "held_out": held_out_errors(interp, path, axis), "coordinates": {}}
        for name, (what, f) in ALTERNATIVES[axis].items():
            for rule in ("linear", "cubic"):
                e = held_out_errors(Interpolant(interp.grid, coordinate=f, rule=rule), path, axis)
                entry["coordinates"][f"{name}_{rule}"] = {"coordinate": what, "rule": rule} | {
                    k: e[k] for k in ("off_seam", "seam")}
        res["tables"][axis] = entry
        print(axis, json.dumps({k: entry["held_out"][k] for k in ("off_seam", "seam")}))
    if not args.skip_fit:
        half = Surface(load_interpolant(shipped_table()), source="shipped")
        surf = Surface(interps["thickness"], source="thickness")
        res["film_fits"] = [row for h in (2.0, 5.0)
                            for row in fit_rows(interps["thickness"], surf, half,
                                                thickness=h * R_MID)]
        surf = Surface(interps["poisson"], source="poisson")
        res["poisson_fits"] = fit_rows(interps["poisson"], surf, half, poisson=0.3)
    Path(args.out).write_text(json.dumps(res, indent=1) + "\n")
    print("wrote", args.out)


if __name__ == "__main__":
    main()
