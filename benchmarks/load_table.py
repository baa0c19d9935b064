"""The table under load against its held-out marches, and the pull-off across the transition.

    python benchmarks/load_table.py [--table data/contactst-load-table.h5] [--out FILE] [--plot PNG]

Held out.  Each held-out march (s between the table's, on a mesh shifted by
half a ring) gives its own equilibrium curve at a W/(mu R); the table gives
one interpolated in s from its marches alone.  For W/(mu R) on a log grid,
wherever both form a pull-off, they are compared: the pull-off under load
control and under displacement control (load and approach), and the load
along the curve at the same contact radius, as a fraction of pi W R.

Transition.  The pull-off under load control over pi W R of every table
march at the same grid of W/(mu R), against Hui et al.'s
omega = s (9 pi w / 4)^(-1/3).

Also the table's cost (the wall time of its marches, from the file) and
the wall time of a force curve and of a query under load from the shell.
Writes one JSON document and, with --plot, the pull-off against omega.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from contactst._query.under_load import LoadTable, OutsideLoadTable
from contactst._query.table import stored_marches
from contactst.solver.spline import CubicSpline

W_GRID = np.geomspace(1e-5, 30.0, 33)  # the scan of W/(mu R): its ends bound the bands


def pull_offs(c) -> dict:
    P_c, a_c = c.pull_off_load_control()
    d_min, a_d, P_d = c.pull_off_displacement_control()
    return {"P_c": P_c, "a_c": a_c, "delta_d": d_min, "a_d": a_d, "P_d": P_d}


def march_pull_offs(table: LoadTable):
    """(s, w, curve, pull-offs) of every march of `table` at every W/(mu R)
    of the scan where its own curve has both pull-offs."""
    for j, s in enumerate(table.s_values):
        for w in W_GRID:
            try:
                c = table.march_curve(j, w)
                r = pull_offs(c)
            except ValueError:
                continue
            yield s, w, c, r


def compare(table: LoadTable, held: LoadTable) -> tuple[list[dict], list[dict]]:
    """The comparisons, and the (s, w) where the held-out march has a
    pull-off but the table answers none."""
    rows, unanswered = [], []
    for s, w, ref, r in march_pull_offs(held):
        try:
            c = table.curve(s, w)
            m = pull_offs(c)
        except (OutsideLoadTable, ValueError) as err:
            unanswered.append({"s": float(s), "W_over_muR": float(w), "why": str(err)})
            continue
        # the load at the same contact radius, over pi w, where both have it
        lo = max(ref.a_over_R[0], c.a_over_R[0])
        hi = min(ref.a_over_R[-1], c.a_over_R[-1])
        a = np.linspace(lo, hi, 200)
        # both curves are points at contact sizes 12% apart: compared
        # through cubic splines in a, not straight lines between them
        P_ref = CubicSpline(ref.a_over_R, ref.P)(a)
        # relative to the larger of the load and pi W R (near P = 0 a
        # plain relative error means nothing)
        dP = np.abs(CubicSpline(c.a_over_R, c.P)(a) - P_ref) / np.maximum(np.abs(P_ref),
                                                                             np.pi * w)
        # the retract of an AFM curve: from the pull-off under displacement
        # control up to the load of the pull-off's magnitude, compressive
        a_top = float(np.interp(-r["P_c"], ref.P[ref.P.argmin():],
                                ref.a_over_R[ref.P.argmin():]))
        retract = (a >= r["a_d"]) & (a <= a_top)
        rows.append({
            "s": float(s), "W_over_muR": float(w),
            "retract_load_error_max": float(dP[retract].max()),
            "omega": float(s * (9 * np.pi * w / 4) ** (-1 / 3)),
            "pull_off_over_piWR": -r["P_c"] / (np.pi * w),
            "pull_off_load_error": m["P_c"] / r["P_c"] - 1,
            "pull_off_displacement_load_error": m["P_d"] / r["P_d"] - 1,
            "pull_off_displacement_delta_error": m["delta_d"] / r["delta_d"] - 1,
            "load_error_max": float(dP.max()),
            "a_range": [float(lo), float(hi)],
        })
    return rows, unanswered


def transition(table: LoadTable) -> list[dict]:
    rows = []
    for s, w, c, r in march_pull_offs(table):
        rows.append({"s": float(s), "W_over_muR": float(w),
                     "omega": float(s * (9 * np.pi * w / 4) ** (-1 / 3)),
                     "pull_off_over_piWR": float(-r["P_c"] / (np.pi * w)),
                     "pull_off_displacement_over_piWR": float(-r["P_d"] / (np.pi * w)),
                     "a_pull_off": float(r["a_c"])})
    return rows


def against_theory(table: LoadTable) -> dict:
    """s = 0 against JKR under load, s = 100 against the liquid's pi W R."""
    from contactst.theory import (jkr_approach, jkr_load, jkr_pull_off_displacement,
                                  jkr_pull_off_load, liquid_pull_off)

    jkr = []
    for w in (1e-4, 3e-4, 1e-3, 3e-3):
        c = table.curve(0.0, w)
        P, _ = c.pull_off_load_control()
        delta, _, P_d = c.pull_off_displacement_control()
        P_c, _ = jkr_pull_off_load(w)
        P_dj, _, delta_dj = jkr_pull_off_displacement(w)
        a = c.a_over_R
        small = a <= 0.2
        PJ, dJ = jkr_load(a, w), jkr_approach(a, w)
        eP = (c.P - PJ) / np.maximum(np.abs(PJ), abs(P_c))
        ed = (c.delta - dJ) / np.maximum(np.abs(dJ), abs(delta_dj))
        jkr.append({"W_over_muR": w, "pull_off_load_error": P / P_c - 1,
                    "pull_off_displacement_delta_error": delta / delta_dj - 1,
                    "pull_off_displacement_load_error": P_d / P_dj - 1,
                    "P_error_max_a_le_0.2": float(np.abs(eP[small]).max()),
                    "delta_error_max_a_le_0.2": float(np.abs(ed[small]).max()),
                    "a_max_compared": float(a[small].max())})
    liquid = []
    for w in (1.0, 3.0, 10.0):
        P, _ = table.curve(100.0, w).pull_off_load_control()
        liquid.append({"W_over_muR": w, "W_over_sigma": w / 100.0,
                       "pull_off_over_piWR": float(P / liquid_pull_off(w))})
    return {"jkr": jkr, "liquid": liquid,
            "jkr_max": {k: float(max(abs(r[k]) for r in jkr)) for k in jkr[0]
                        if k not in ("W_over_muR", "a_max_compared")},
            "liquid_max_error": float(max(abs(r["pull_off_over_piWR"] - 1) for r in liquid))}


def zero_load(table: LoadTable) -> list[dict]:
    """The curve's state at P = 0 against the shipped zero-load table's own
    rows: at W = the row's G the curve passes through zero load, and its a
    and delta there are compared with the row's a and d.  Below s = 2 the
    zero-load table's marches are the same loading marches (on a mesh with
    a wider fine zone); from s = 2 up they are rolling marches, and the
    difference is the one between the two growth procedures."""
    from contactst._query.table import shipped_table

    zero = {round(m["s"], 12): m for m in stored_marches(shipped_table(), ("marches",),
                                                          ["a_over_R", "d_over_R", "G"])}
    rows = []
    for i, s in enumerate(table.s_values):
        m = zero[round(float(s), 12)]
        for k in range(5, m["G"].size - 5, 5):
            w, a_k, d_k = float(m["G"][k]), float(m["a_over_R"][k]), float(m["d_over_R"][k])
            if not (np.isfinite(w) and a_k <= table.march(i).a_over_R.max()):
                continue
            try:
                a0, d0 = table.march_curve(i, w).at_zero_load()
            except ValueError:
                continue
            rows.append({"s": float(s), "W_over_muR": w, "a_over_R": a_k,
                         "a_error": float(a0 / a_k - 1), "d_error": float(d0 / d_k - 1)})
    return rows


SHELL_CALLS = {
    "curve_between_s": ["curve", "-W", "0.02", "--sigma", "0.001", "-E", "1e6", "-R", "1e-3",
                        "--format", "json"],
    "curve_on_grid_s": ["curve", "-W", "0.02", "--sigma", "0", "-E", "1e6", "-R", "1e-3",
                        "--format", "json"],
    "query_under_load": ["query", "-W", "0.02", "--sigma", "0.001", "-E", "1e6", "-R", "1e-3",
                         "--load", "5e-5", "--json"],
}


def shell(table: Path, repeats: int = 5) -> dict:
    """Wall time of a force curve and of a query under load from the shell,
    Python's start-up included: the median of `repeats` calls each, s."""
    import shutil
    import statistics
    import subprocess
    import time

    exe = shutil.which("contactst")
    out = {}
    for name, args in SHELL_CALLS.items():
        cmd = [exe, *args] + (["--table", str(table)] if args[0] == "curve" else [])
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            subprocess.run(cmd, capture_output=True, check=True)
            times.append(time.perf_counter() - t0)
        out[name + "_s"] = statistics.median(times)
    return out


def summary(rows: list[dict]) -> dict:
    out = {"n": len(rows), "s": sorted({r["s"] for r in rows})}
    for k in ("pull_off_load_error", "pull_off_displacement_load_error",
              "pull_off_displacement_delta_error", "load_error_max",
              "retract_load_error_max"):
        v = np.abs([r[k] for r in rows])
        out[k + "_max"] = float(v.max())
        out[k + "_median"] = float(np.median(v))
    return out


def collapse(trans: list[dict]) -> dict:
    """How far the pull-off at larger W/(mu R) (larger strains) departs from
    the small-strain master curve: the points at W/(mu R) <= 1e-3 (the
    small-strain regime, every s), as a function of ln omega, against the
    points at larger W/(mu R) at the same omega."""
    from scipy.interpolate import PchipInterpolator

    small = sorted((r["omega"], r["pull_off_over_piWR"]) for r in trans
                   if r["W_over_muR"] <= 1e-3 and r["omega"] > 0)
    om = np.log([o for o, _ in small])
    keep = np.concatenate([[True], np.diff(om) > 1e-9])
    master = PchipInterpolator(om[keep], np.array([p for _, p in small])[keep])
    out = []
    for lo, hi in ((1e-3, 1e-2), (1e-2, 0.1), (0.1, 1.0), (1.0, 30.0)):
        dev = [r["pull_off_over_piWR"] / float(master(np.log(r["omega"]))) - 1 for r in trans
               if lo < r["W_over_muR"] <= hi and om[0] <= np.log(max(r["omega"], 1e-300)) <= om[-1]]
        if dev:
            out.append({"W_over_muR_range": [lo, hi], "n": len(dev),
                        "max_abs_departure": float(np.max(np.abs(dev))),
                        "mean_departure": float(np.mean(dev))})
    return {"omega_range": [float(np.exp(om[0])), float(np.exp(om[-1]))], "bins": out}


def tension_used(table: LoadTable) -> list[dict]:
    """Per s, the deepest state the equilibrium curves use, in strokes below
    the unloaded state (xi; the marches sample to -TENSION_DEPTH): on the
    branch from 0.8 times the pull-off contact under displacement control
    up (what the pull-offs and their splines read), over every W/(mu R) of
    the band."""
    out = []
    for i, s in enumerate(table.s_values):
        fc = table.fixed_contact_curves(i)
        deepest = []
        for w in W_GRID:
            c = fc.equilibrium_curve(w)
            try:
                _, a_d, _ = c.pull_off_displacement_control()
            except ValueError:
                continue
            xi = (c.delta - fc.d0[c.sizes]) / fc.L[c.sizes]
            deepest.append(float(xi[c.a_over_R >= 0.8 * a_d].min()))
        if deepest:
            out.append({"s": float(s), "deepest_xi": min(deepest),
                        "median_deepest_xi": float(np.median(deepest))})
    return out


def bands(trans: list[dict]) -> list[dict]:
    """Per s, the range of W/(mu R) (on the grid) with a pull-off on the table."""
    out = []
    for s in sorted({r["s"] for r in trans}):
        w = [r["W_over_muR"] for r in trans if r["s"] == s]
        out.append({"s": s, "W_over_muR_min": min(w), "W_over_muR_max": max(w)})
    return out


def cost(path: Path) -> dict:
    """The marches' own wall times (one core each) summed, beside the
    shipped zero-load table's: what the load dimension adds to the tables."""
    from contactst._query.table import shipped_table

    def walls(p):
        return {g: [m["attrs"]["wall_time"] for m in stored_marches(p, (g,), ["phi"], attrs=True)]
                for g in ("marches", "holdout", "seam")}
    w, z = walls(path), walls(shipped_table())
    total = float(sum(w["marches"]) + sum(w["holdout"]))
    zero = float(sum(z["marches"]) + sum(z["holdout"]) + sum(z["seam"]))
    # where it goes: below s = 2 the zero-load table's marches are the same
    # loading marches without tension samples, so their factorisations over
    # the same contact sizes are what the samples add to
    names = ["a_over_R", "factorizations", "newton_iterations"]
    mine = {round(m["s"], 12): m for m in stored_marches(path, ("marches",), names)}
    theirs = {round(m["s"], 12): m for m in stored_marches(shipped_table(), ("marches",), names)}
    fact = {"with": 0, "without": 0, "its_with": 0, "its_without": 0}
    for s, m in mine.items():
        if s >= 2 or s not in theirs:
            continue
        # over the same range of contact (the load table records every
        # second vertex, booking the skipped one's work on the next record)
        top = min(m["a_over_R"][-1], theirs[s]["a_over_R"][-1])
        mine_in, theirs_in = m["a_over_R"] <= top, theirs[s]["a_over_R"] <= top
        fact["with"] += int(m["factorizations"][mine_in].sum())
        fact["without"] += int(theirs[s]["factorizations"][theirs_in].sum())
        fact["its_with"] += int(m["newton_iterations"][mine_in].sum())
        fact["its_without"] += int(theirs[s]["newton_iterations"][theirs_in].sum())
    return {"marches": len(w["marches"]), "holdout": len(w["holdout"]),
            "factorizations_ratio_below_s2": fact["with"] / fact["without"],
            "newton_ratio_below_s2": fact["its_with"] / fact["its_without"],
            "core_s": total, "core_s_max_march": float(max(w["marches"] + w["holdout"])),
            "zero_load_table_core_s": zero, "ratio_to_zero_load_table": total / zero}


def plot(rows: list[dict], path: str) -> None:
    from contactst.figures.style import new_figure, save_png

    fig = new_figure(figsize=(5.8, 4.2))
    ax = fig.subplots()
    s_values = sorted({r["s"] for r in rows})
    cmap = __import__("matplotlib").colormaps["viridis"]
    for k, s in enumerate(s_values):
        sel = [r for r in rows if r["s"] == s]
        om = [max(r["omega"], 3e-3) for r in sel]
        ax.plot(om, [r["pull_off_over_piWR"] for r in sel], "o-", ms=2.5, lw=0.8,
                color=cmap(k / max(1, len(s_values) - 1)), label=f"s = {s:g}")
    ax.axhline(1.5, color="0.4", ls="--", lw=1)
    ax.axhline(1.0, color="0.4", ls=":", lw=1)
    ax.text(3.5e-3, 1.47, "JKR: 1.5", fontsize=8, va="top")
    ax.text(3.5e-3, 1.02, "liquid-like: 1", fontsize=8)
    ax.set(xscale="log", ylim=(0.85, 1.6),
           xlabel="ω = σ (μR)^(-2/3) (9πW/4)^(-1/3)  (s = 0 drawn at 0.003)",
           ylabel="pull-off under load control / (πWR)")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    save_png(fig, path, 110)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", default=None, help="a table under load (default: the shipped one)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--plot", default=None)
    args = ap.parse_args()
    table = LoadTable(args.table)
    held = LoadTable(table.path, group="holdout")
    rows, unanswered = compare(table, held)
    trans = transition(table)
    zl = zero_load(table)
    below = [r for r in zl if r["s"] < 2]
    above = [r for r in zl if r["s"] >= 2]
    doc = {"table": table.path.name,
           "held_out": summary(rows) | {"unanswered": len(unanswered)},
           "held_out_unanswered": unanswered, "cost": cost(table.path),
           "shell": shell(table.path),
           "theory": against_theory(table),
           "zero_load": {"loading_marches_max": {k: float(max(abs(r[k]) for r in below))
                                                 for k in ("a_error", "d_error")},
                         "rolling_table_max": {k: float(max(abs(r[k]) for r in above))
                                               for k in ("a_error", "d_error")},
                         "rows": zl},
           "bands": bands(trans), "collapse": collapse(trans),
           "tension_used": tension_used(table), "held_out_rows": rows,
           "transition": trans}
    print(json.dumps({k: doc[k] for k in ("held_out", "cost", "shell", "theory", "collapse")},
                     indent=1))
    print(json.dumps({k: v for k, v in doc["zero_load"].items() if k != "rows"}, indent=1))
    if args.out:
        with open(args.out, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
    if args.plot:
        plot(trans, args.plot)


if __name__ == "__main__":
    main()
