"""Rolling marches past the equator on a refined band: W and d against the band's cell size.

    python band_study.py [--dir results/band] [--s 1 2 10 100] [--phi 100 110 120 130 135 140]

Reads the `reach.py --save` arrays `<dir>/band-qo<q_outer>-s<s>-q1.06.npz`,
made by

    python reach.py --s 10 100 --q 1.06 --mesh r_fine=3.5 q_outer=QO grade_start=1.2 \
        grade_end=1.45 --solver tip_rings=2 --out results/band/reach-qoQO.json \
        --save results/band/band-qoQO

for QO = 1.045, 1.03, 1.02, 1.015 (and --s 1 2 for QO = 1.03, 1.02, 1.015,
--out results/band/reach-low-s-qoQO.json): the table's mesh (ring ratio q = 1.06 up to
1.2 R) with the ratio brought down to q_outer past 1.45 R, where the contact
line lies beyond about 100 deg, and the two layers of cells at the contact
line exempt from the fold guard.  Prints, per s, each band's reach and, at
fixed contact-line angles phi (PCHIP in phi), W/(mu R) and d/R relative to
the finest band that reaches that angle, and the observed order of
convergence in the band's cell size (q_outer - 1) from the three finest
bands that reach it.
"""
from __future__ import annotations

import argparse
import glob
import json
import re
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator


def load(path: str) -> dict:
    z = np.load(path)
    ok = np.isfinite(z["G"])
    return dict(phi=np.degrees(z["phi"][ok]), G=z["G"][ok], d=z["d"][ok], s=float(z["s"]))


def at(r: dict, key: str, phi: float):
    if r["phi"][-1] < phi or r["phi"][0] > phi:
        return None
    return float(PchipInterpolator(r["phi"], r[key])(phi))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default=str(Path(__file__).parent / "results" / "band"))
    ap.add_argument("--s", type=float, nargs="+", default=[1.0, 2.0, 10.0, 100.0])
    ap.add_argument("--phi", type=float, nargs="+", default=[100, 110, 120, 130, 135, 140])
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    report = {}
    for s in args.s:
        runs = {}
        for path in glob.glob(f"{args.dir}/band-qo*-s{s:g}-q1.06.npz"):
            qo = float(re.search(r"band-qo([0-9.]+)-s", path).group(1))
            runs[qo] = load(path)
        bands = sorted(runs, reverse=True)  # coarse to fine
        print(f"s = {s:g}: reach " + ", ".join(f"q_outer {q:g}: {runs[q]['phi'][-1]:.1f} deg"
                                               for q in bands))
        rows = {}
        for phi in args.phi:
            row = {}
            for key in ("G", "d"):
                vals = {q: at(runs[q], key, phi) for q in bands}
                have = [q for q in bands if vals[q] is not None]
                if not have:
                    continue
                ref = vals[have[-1]]
                rel = {f"{q:g}": vals[q] / ref - 1 for q in have}
                order = None
                if len(have) >= 3:
                    (q1, q2, q3) = have[-3:]
                    e12, e23 = vals[q1] - vals[q2], vals[q2] - vals[q3]
                    if e12 and e23 and e12 / e23 > 0:
                        order = float(np.log(abs(e12 / e23)) / np.log((q1 - 1) / (q2 - 1)))
                row[key] = dict(relative_to_finest=rel, finest=have[-1], order=order)
            rows[f"{phi:g}"] = row
            g, d = row.get("G"), row.get("d")
            if g:
                print(f"  phi {phi:5.1f}: W/(mu R) vs q_outer {g['finest']:g}: "
                      + ", ".join(f"{k} {v:+.2%}" for k, v in g["relative_to_finest"].items())
                      + (f"  (order {g['order']:.2f})" if g["order"] else "")
                      + "; d/R: " + ", ".join(f"{k} {v:+.2%}"
                                             for k, v in d["relative_to_finest"].items()))
        report[f"{s:g}"] = dict(reach_deg={f"{q:g}": float(runs[q]["phi"][-1]) for q in bands},
                                at_phi=rows)
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1) + "\n")


if __name__ == "__main__":
    main()
