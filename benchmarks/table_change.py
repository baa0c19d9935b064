"""How a remade table's answers moved: d/R and a/R at the same W/(mu R),
march by march, against an earlier version of the table.

    python benchmarks/table_change.py --before REV [--table data/contactst-table.h5]
                                      [--out benchmarks/table-change-result.json]

The earlier table is read from git (`git show REV:data/contactst-table.h5`).
For every march in both (table, held out, seam; paired by their s), each earlier row's W/(mu R)
is looked up on the remade march (monotone interpolation in ln W of ln d and
ln a; rows outside the remade march's range are left out), and the largest
relative change of d/R and a/R is reported: over all rows, and over the rows
with the contact line below 85 deg (before the last rows near the equator,
whose G rests on the local fit's end).  Also each march's reach before and
after.  `compare_tables.py` is the check to solver tolerance, row by row.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import h5py
import numpy as np
from scipy.interpolate import PchipInterpolator

from contactst._sweep.grid import ROLES

ROOT = Path(__file__).resolve().parents[1]
BELOW_DEG = 85.0


def _point(g: h5py.Group) -> tuple:
    return tuple((k, float(g.attrs[k])) for k in ("s", "thickness", "poisson") if k in g.attrs)


def at_same_W(old: h5py.Group, new: h5py.Group) -> dict:
    W_new = new["W_over_muR"][()]
    keep = np.concatenate([[True], np.diff(W_new) > 0])  # W rises along a march
    W_old = old["W_over_muR"][()]
    phi_old = np.degrees(old["phi"][()])
    out = {"reach_deg_before": float(phi_old[-1]),
           "reach_deg_after": float(np.degrees(new["phi"][-1]))}
    for key in ("d_over_R", "a_over_R"):
        f = PchipInterpolator(np.log(W_new[keep]), np.log(new[key][()][keep]), extrapolate=False)
        rel = np.exp(f(np.log(W_old))) / old[key][()] - 1.0
        fin = np.isfinite(rel)
        below = fin & (phi_old < BELOW_DEG)
        out[key] = {"max_abs": float(np.max(np.abs(rel[fin]))),
                    "at_phi_deg": float(phi_old[fin][np.argmax(np.abs(rel[fin]))]),
                    "max_abs_below": float(np.max(np.abs(rel[below])))}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, help="git revision of the earlier table")
    ap.add_argument("--table", default="data/contactst-table.h5")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    got = subprocess.run(["git", "-C", str(ROOT), "show", f"{args.before}:{args.table}"],
                         capture_output=True)
    if got.returncode != 0:
        raise SystemExit(f"no {args.table} at git revision {args.before!r}: "
                         f"{got.stderr.decode().strip()}")
    blob = got.stdout
    with tempfile.NamedTemporaryFile(suffix=".h5") as tmp:
        tmp.write(blob)
        tmp.flush()
        marches = {}
        with h5py.File(tmp.name, "r") as old, h5py.File(ROOT / args.table, "r") as new:
            for role in ROLES:
                # paired by their point, not their group's name: a grid with
                # another s renumbers the groups after it
                before = {_point(g): g for g in old.get(role, {}).values()}
                for name, g in new.get(role, {}).items():
                    if _point(g) in before:
                        marches[f"{role}/{name}"] = at_same_W(before[_point(g)], g)
    summary = {}
    for key in ("d_over_R", "a_over_R"):
        for part in ("max_abs", "max_abs_below"):
            worst = max(marches, key=lambda m: marches[m][key][part])
            summary[f"{key}_{part}"] = {"value": marches[worst][key][part], "march": worst}
    for m, r in marches.items():
        print(f"{m:22s} reach {r['reach_deg_before']:6.1f} -> {r['reach_deg_after']:6.1f} deg; "
              f"at the same W: d {r['d_over_R']['max_abs']:.1e} (below {BELOW_DEG:g} deg "
              f"{r['d_over_R']['max_abs_below']:.1e}), a {r['a_over_R']['max_abs']:.1e} "
              f"({r['a_over_R']['max_abs_below']:.1e})")
    if args.out:
        with open(args.out, "w") as fh:
            json.dump({"before": args.before, "table": args.table, "below_deg": BELOW_DEG,
                       "summary": summary, "marches": marches}, fh, indent=1)


if __name__ == "__main__":
    main()
