"""Pull-off force across the elastocapillary transition, against the small-strain theory's limits.

    python benchmarks/pull_off.py [--w 1e-3 1] [--q 1.15] [--out FILE] [--plot PNG]

For each s = sigma/(mu R) at one W/(mu R), one march under load
(contactst.curve's), and its pull-off under load control over pi W R: 1.5
for JKR, 1 in the liquid-like limit (Hui, Liu, Salez, Raphael & Jagota
2015).  Their parameter omega = sigma (mu R)^(-2/3) (9 pi W/4)^(-1/3) =
s (9 pi w/4)^(-1/3) is recorded beside it.  Two series by default: a small
W/(mu R) = 1e-3 (small strain: s from 0 to 3) and W/(mu R) = 1 (large
deformation, s = 10 to 300, W/sigma = 0.1 to 0.003).  Writes one JSON list,
and with --plot the pull-off against omega.  (Hui et al.'s small-strain
curve between the limits is not drawn: its equations are not part of
contactst.theory.)
"""

from __future__ import annotations

import os
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import time

import numpy as np

from contactst.solver.options import MAX_PHI_DEG
from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.under_load import FixedContactCurves
from contactst.theory import style_contact_radius, style_depth


def pull_off(s: float, w: float, q: float) -> dict:
    a0 = float(style_contact_radius(style_depth(w, s), s)) if s > 0 else float(np.cbrt(9 * np.pi / 8 * w))
    phi = min(MAX_PHI_DEG, float(np.degrees(np.arcsin(min(0.99, 2.0 * a0)))))
    t0 = time.perf_counter()
    a_seed = min(SolverOptions().a_seed, 0.1 * a0)  # as contactst.curve
    march = run_march(s, phi, SolverOptions(mesh=MeshOptions(q=q), a_seed=a_seed,
                                            tension_samples=8))
    row = {"s": s, "W_over_muR": w, "q": q, "omega": s * (9 * np.pi * w / 4) ** (-1 / 3),
           "sizes": int(march.phi.size)}
    try:
        c = FixedContactCurves(march).equilibrium_curve(w)
        P, a = c.pull_off_load_control()
        d, a_d, P_d = c.pull_off_displacement_control()
        row |= {"pull_off_over_piWR": -P / (np.pi * w), "a_pull_off": a,
                "pull_off_displacement_over_piWR": -P_d / (np.pi * w), "delta_min": d}
    except ValueError as err:
        row["failure"] = str(err)
    row["wall_s"] = round(time.perf_counter() - t0, 1)
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--w", type=float, nargs="+", default=[1e-3, 1.0])
    ap.add_argument("--q", type=float, default=1.15)
    ap.add_argument("--out", default=None)
    ap.add_argument("--plot", default=None)
    args = ap.parse_args()
    rows = []
    for w in args.w:
        for s in SERIES.get(w, (0.0, 0.1, 1.0, 10.0)):
            rows.append(pull_off(s, w, args.q))
            print(json.dumps(rows[-1]), flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=1)
            f.write("\n")
    if args.plot:
        plot(rows, args.plot)


SERIES = {1e-3: (0.0, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0), 1.0: (10.0, 30.0, 100.0, 300.0)}


def plot(rows: list[dict], path: str) -> None:
    from contactst.figures.style import new_figure, save_png

    fig = new_figure(figsize=(5.5, 4))
    ax = fig.subplots()
    for w, marker in ((1e-3, "o"), (1.0, "s")):
        sel = [r for r in rows if r["W_over_muR"] == w and "pull_off_over_piWR" in r]
        ax.plot([max(r["omega"], 1e-2) for r in sel], [r["pull_off_over_piWR"] for r in sel],
                marker + "-", label=f"FE, W/(μR) = {w:g}")
    ax.axhline(1.5, color="0.4", ls="--", lw=1)
    ax.axhline(1.0, color="0.4", ls=":", lw=1)
    ax.text(1.2e-2, 1.47, "JKR: 1.5", fontsize=8, va="top")
    ax.text(1.2e-2, 1.02, "liquid-like: 1", fontsize=8)
    ax.set(xscale="log", xlabel="ω = σ (μR)^(-2/3) (9πW/4)^(-1/3)  (s = 0 drawn at 0.01)",
           ylabel="pull-off under load control / (πWR)", ylim=(0.9, 1.6))
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_png(fig, path, 110)


if __name__ == "__main__":
    main()
