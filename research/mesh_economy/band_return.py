"""The band of finer rings ended where the contact line stops: the published
table's rolling marches with the ring ratio going back from the band's 1.01
to q past the farthest contact line, against the band as it was (1.01 out
to the end of the fine zone, 3.5 R).

    python research/mesh_economy/band_return.py [--jobs 2] [--s 2 5 10 20 100]
        [--return 1.9 2.3] [--out research/mesh_economy/results/band-return.json]

The band (sweep/grid.py BAND) brings the ratio down to 1.01 between 1.3 and
1.7 R, where the contact line lies past about 100 deg.  The table's marches
stop with the contact line at reference radii up to 1.77 R (s = 100, 162
deg), yet the rings stay at 1.01 out to 3.5 R: 72 rings, a third of a band
march's unknowns.  With MeshOptions.return_start / return_end the ratio
goes back to q (1.06) between the two radii given, by the same smooth step
the band comes in with.  Inside return_start the rings are the band's, so
the two marches bond the same surface nodes at the same reference radii and
their contact sizes pair row by row.

Each s runs the band march and the returned one at the same time (one per
core, OMP_NUM_THREADS=1), so their wall times compare.  Reported per s:
unknowns, wall time, Newton iterations, factorisations, contact sizes,
reach and why each stopped, and the largest relative change of W/(mu R)
and d/R (and of phi) over the sizes both have.
"""

from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed

from contactst._sweep.grid import preset
from contactst.solver import run_march
from contactst.solver.gel import Gel

HERE = Path(__file__).resolve().parent
PHI_MAX = 170.0


def options(s: float, ret: tuple[float, float] | None):
    opts = preset("published").solver_for("march", s)
    if ret is None:
        return opts
    return replace(opts, mesh=replace(opts.mesh, return_start=ret[0], return_end=ret[1]))


def march(s: float, ret: tuple[float, float] | None) -> dict:
    opts = options(s, ret)
    t0 = time.perf_counter()
    r = run_march(s, PHI_MAX, opts)
    return {"s": s, "return": ret, "unknowns": int(Gel(s, opts.mesh).n_dofs),
            "wall_s": time.perf_counter() - t0,
            "newton_iterations": int(r.newton_iterations.sum()),
            "factorisations": int(r.factorizations.sum()), "sizes": int(r.phi.size),
            "reach_phi_deg": float(np.degrees(r.phi[-1])), "stop": r.failure,
            "phi_deg": np.degrees(r.phi).tolist(), "W_over_muR": r.G.tolist(),
            "d_over_R": r.d_over_R.tolist()}


def compare(base: dict, other: dict) -> dict:
    n = min(base["sizes"], other["sizes"])
    out = {"sizes_compared": n}
    for key in ("W_over_muR", "d_over_R", "phi_deg"):
        a = np.asarray(base[key][:n], float)
        b = np.asarray(other[key][:n], float)
        ok = np.isfinite(a) & np.isfinite(b) & (a != 0)
        rel = np.abs(b[ok] / a[ok] - 1.0)
        out[f"{key}_max_change"] = float(rel.max()) if rel.size else None
        out[f"{key}_max_change_at_phi_deg"] = \
            float(np.asarray(base["phi_deg"][:n])[ok][np.argmax(rel)]) if rel.size else None
    out["unknowns_ratio"] = other["unknowns"] / base["unknowns"]
    out["wall_ratio"] = other["wall_s"] / base["wall_s"]
    out["factorisations_ratio"] = other["factorisations"] / base["factorisations"]
    return out


def _finite(obj):
    """NaN (the ends of a march's fits) as JSON null."""
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--s", type=float, nargs="+", default=[2.0, 5.0, 10.0, 20.0, 100.0])
    ap.add_argument("--return", dest="ret", type=float, nargs=2, default=[1.9, 2.3])
    ap.add_argument("--out", type=Path, default=HERE / "results" / "band-return.json")
    args = ap.parse_args()
    ret = tuple(args.ret)
    # base and returned of one s next to each other: they run at the same time
    jobs = [(s, r) for s in sorted(args.s, reverse=True) for r in (None, ret)]
    runs = Parallel(n_jobs=args.jobs)(delayed(march)(*j) for j in jobs)
    result = {"return": list(ret), "phi_max_deg": PHI_MAX, "marches": {}}
    for s in args.s:
        base = next(r for r in runs if r["s"] == s and r["return"] is None)
        other = next(r for r in runs if r["s"] == s and r["return"] is not None)
        c = compare(base, other)
        result["marches"][f"{s:g}"] = {"band": base, "returned": other, "change": c}
        print(f"s = {s:g}: unknowns {base['unknowns']} -> {other['unknowns']}, "
              f"wall {base['wall_s']:.1f} -> {other['wall_s']:.1f} s, "
              f"factorisations {base['factorisations']} -> {other['factorisations']}, "
              f"reach {base['reach_phi_deg']:.1f} -> {other['reach_phi_deg']:.1f} deg; "
              f"W {c['W_over_muR_max_change']:.1e}, d {c['d_over_R_max_change']:.1e} "
              f"over {c['sizes_compared']} sizes")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(_finite(result), indent=1) + "\n")


if __name__ == "__main__":
    main()
