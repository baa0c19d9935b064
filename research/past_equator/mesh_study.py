"""Mesh study past the equator from saved rolling marches (notes section 10).

    python mesh_study.py [--dir results/meshq] [--s 10] [--phi 90 100 110 114 118 120 130]

Reads the `reach.py --save` arrays `<dir>/q-s<s>-q<q>.npz` of one s and prints,
per mesh q, the reach, and W/(mu R) at fixed contact-line angles (PCHIP in phi
of the stored G) relative to q = 1.06, the default mesh; then d against
eq (12) at each recorded state past 85 deg.
"""
from __future__ import annotations

import argparse
import glob
import re
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

from contactst.theory import style_depth


def load(path: str) -> dict:
    z = np.load(path)
    ok = np.isfinite(z["G"])
    return dict(phi=np.degrees(z["phi"][ok]), G=z["G"][ok], d=z["d"][ok], s=float(z["s"]))


def relative_at(r: dict, ref: dict, phis, key: str = "G") -> list:
    """r[key] / ref[key] - 1 at the angles phis (PCHIP in phi), None where
    either march did not reach."""
    out = []
    for p in phis:
        if r["phi"][-1] < p or ref["phi"][-1] < p:
            out.append(None)
        else:
            out.append(float(PchipInterpolator(r["phi"], r[key])(p)
                             / PchipInterpolator(ref["phi"], ref[key])(p) - 1))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", default=str(Path(__file__).parent / "results" / "meshq"))
    ap.add_argument("--s", type=float, default=10.0)
    ap.add_argument("--phi", type=float, nargs="+", default=[90, 100, 110, 114, 118, 120, 130])
    ap.add_argument("--reference", type=float, default=1.06)
    args = ap.parse_args()
    runs = {}
    for path in glob.glob(f"{args.dir}/q-s{args.s:g}-q*.npz"):
        q = float(re.search(r"-q([0-9.]+)\.npz$", path).group(1))
        runs[q] = load(path)
    if args.reference not in runs:
        raise SystemExit(f"no march with q = {args.reference} for s = {args.s:g} in {args.dir}")
    ref = runs[args.reference]
    print(f"s = {args.s:g}: W/(mu R) relative to q = {args.reference} (PCHIP in phi); "
          "'-' where the mesh did not reach")
    print("q      reach(deg)  " + "  ".join(f"{p:>7.0f}" for p in args.phi))
    for q in sorted(runs):
        r = runs[q]
        cells = ["      -" if g is None else f"{100 * g:+6.2f}%"
                 for g in relative_at(r, ref, args.phi)]
        print(f"{q:<6g} {r['phi'][-1]:9.1f}   " + "  ".join(cells))
    print("\nd/R against eq (12) at the FE's W, states past 85 deg:")
    for q in sorted(runs):
        r = runs[q]
        sel = r["phi"] > 85
        e = r["d"][sel] / style_depth(r["G"][sel], r["s"]) - 1
        print(f"q {q:g}: " + " ".join(f"{p:.0f}:{100 * x:+.1f}%" for p, x in zip(r["phi"][sel], e)))


if __name__ == "__main__":
    main()
