"""The shipped table's reach, per march and as the query reads it, and its held-out errors.

    python benchmarks/query_reach.py [--table FILE] [--out benchmarks/query-reach-result.json]

For every march of the table: how far it reached (a/R, phi, W/sigma at its
last size, why it stopped, how many sizes needed the contact line's cells
exempt from the fold guard, the largest energy balance |Gamma_work/Gamma - 1|
over its checked sizes, and whether the fits behind G and d get noisier
where the march first accepts a state by that balance) and how far the
query reads it (the rows of query.table.read_marches).  Then the query against the held-out marches
(the table's /holdout group: s between the table's, on a mesh shifted by
half a ring), off the growth seam and across it (a held-out s between a
loading and a rolling march; also with the table read as one spline
across the seam, without its /seam march), and one bead: R = 10 um, W = 30 mN/m,
sigma = 10 mN/m on a gel of E = 30 kPa (s = 0.1, W/(mu R) = 0.3).
Seconds.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import h5py
import numpy as np

from contactst._query import Table
from contactst._query.cache import load_interpolant
from contactst._query.holdout import held_out as held_out_rows
from contactst._query.interpolant import ABOVE, BELOW, Interpolant, build_grid
from contactst._query.table import read_marches, shipped_table
from contactst.solver.release_rate import HALF_WINDOW, energy_release_rate, local_loglog_fit

BEAD = {"W": 0.03, "sigma": 0.01, "E": 30e3, "R": 10e-6}  # SI


def march_reach(table: Path) -> dict:
    """Per march (keyed by s; the loading march at the growth seam as
    'seam s=...'): its reach and the query's rows of it."""
    rows = read_marches(table)
    out = {}
    with h5py.File(table, "r") as f:
        marches = [("", "marches", label, g) for label, g in f["marches"].items()]
        marches += [("seam s=", "seam", label, g) for label, g in f.get("seam", {}).items()]
        for key, group, label, g in marches:
            s = float(g.attrs["s"])
            phi = np.degrees(g["phi"][()])
            # at the seam's s the table has both sides: the /seam march is
            # the BELOW branch's, the /marches one the ABOVE branch's
            side = BELOW if group == "seam" or not np.any((rows.s == s) & (rows.branch == ABOVE)) \
                else ABOVE
            mine = (rows.s == s) & (rows.branch == side)
            tip = g["tip_states"][()] if "tip_states" in g else np.zeros(phi.size, int)
            every = np.abs(g["Gamma_work"][()] / g["Gamma"][()] - 1)
            balance = every[tip > 0]
            # past the seed, where the seed's own energy stands in for its work
            past_seed = g["a_over_R"][()] > 3 * json.loads(g.attrs["solver_options"])["a_seed"]
            out[f"{key}{s:g}"] = {
                "label": f"{group}/{label}", "status": str(g.attrs["status"]),
                "stop": str(g.attrs["failure"]),
                "sizes": int(phi.size), "tip_sizes": int(np.sum(tip > 0)),
                "tip_sizes_checked": int(np.isfinite(balance).sum()),
                "tip_energy_max": float(np.nanmax(balance)) if np.isfinite(balance).any()
                else None,
                "energy_max": float(np.nanmax(every[past_seed])),
                "continuity": switch_continuity(g, tip),
                "a_over_R": float(g["a_over_R"][()].max()), "phi_deg": float(phi[-1]),
                "W_over_sigma": float(g["W_over_sigma"][-1]),
                "query_rows": int(mine.sum()),
                "query_a_over_R": float(rows.a_over_R[mine].max()),
                "query_phi_deg": float(rows.phi_deg[mine].max())}
    return out


def switch_continuity(g, tip: np.ndarray, n: int = 7) -> dict | None:
    """Where a march first accepts a state by the energy balance instead of
    the fold guard (tip_states > 0), with at least n sizes on either side:
    the largest noise of the local fits behind G and d (G_noise, d_noise:
    the fit's residual, relative) over the n sizes before and the n from
    it.  A step in Gamma or d at the switch would show as a jump in both."""
    first = int(np.argmax(tip > 0)) if np.any(tip > 0) else None
    if first is None or first < n or first + n > tip.size:
        return None
    G, d = g["G_noise"][()], g["d_noise"][()]
    return {"first_phi_deg": float(np.degrees(g["phi"][first])),
            "G_noise_before": float(np.nanmax(G[first - n:first])),
            "G_noise_after": float(np.nanmax(G[first:first + n])),
            "d_noise_before": float(np.nanmax(d[first - n:first])),
            "d_noise_after": float(np.nanmax(d[first:first + n]))}


def one_spline(table: Path) -> Interpolant:
    """The table read as one spline across the growth seam, without its
    /seam marches (as before the table had them): for comparison."""
    rows = read_marches(table)
    seam_side = (rows.s == rows.s[rows.branch == ABOVE].min()) & (rows.branch == BELOW) \
        if np.any(rows.branch == ABOVE) else np.zeros(rows.s.size, bool)
    rows = rows.select(~seam_side)
    return Interpolant(build_grid(replace(rows, branch=np.full(rows.s.size, BELOW))))


def held_out(table: Path, interp: Interpolant | None = None) -> dict:
    interp = interp or load_interpolant(table)
    h = held_out_rows(table, interp)
    held, inside, seam, err_d, err_a = h.rows, h.inside, h.across_seam, h.err_d, h.err_a
    t = interp.grid.march_s
    j = np.clip(np.searchsorted(t, held.s, side="right") - 1, 0, t.size - 2)
    out = {"rows": int(held.s.size), "answered": int(inside.sum())}
    # just above the seam: between the seam's rolling march and the next
    above = np.isclose(t[j], interp.seam_s) & (held.s > interp.seam_s)
    for name, part in (("off_seam", ~seam), ("seam", seam), ("above_seam", above)):
        k = inside & part
        if not k.any():
            continue
        i = np.argmax(np.where(k, err_d, -1))
        out[name] = {"rows": int(k.sum()), "max_err_d": float(err_d[k].max()),
                     "max_err_a": float(err_a[k].max()),
                     "median_err_d": float(np.median(err_d[k])),
                     "median_err_a": float(np.median(err_a[k])),
                     "worst_d_s": float(held.s[i]), "worst_d_phi_deg": float(held.phi_deg[i])}
    past = inside & ~seam & (held.phi_deg > 90)
    out["past_equator"] = {"rows": int(past.sum()), "max_err_d": float(err_d[past].max()),
                           "max_err_a": float(err_a[past].max()),
                           "largest_phi_deg": float(held.phi_deg[past].max())}
    return out


def equator_fit(table: Path) -> dict:
    """How much the rows past the equator move W/(mu R) and d/R of the rows
    before it, through the local fit that G and d come from
    (solver.release_rate): per march that passes 90 deg, W and d of its
    last row before the equator from all its rows, against the same fit on
    its rows up to that one only (as a march stopped there has them)."""
    out = {}
    with h5py.File(table, "r") as f:
        for group in ("marches", "seam", "holdout"):
            for label, g in f.get(group, {}).items():
                if "G" not in g:
                    continue  # a failed march: no rows
                phi = g["phi"][()]
                before = np.flatnonzero(phi <= np.pi / 2)
                if before.size == phi.size or before.size < 2 * HALF_WINDOW + 1:
                    continue
                i = before[-1]
                area, gamma, d_raw = g["area"][()], g["Gamma"][()], g["d_raw"][()]
                G_cut = energy_release_rate(area[:i + 1], gamma[:i + 1])[0][-1]
                d_cut = local_loglog_fit(area[:i + 1], d_raw[:i + 1])[0][-1]
                out.setdefault(group, {})[label] = {
                    "s": float(g.attrs["s"]), "phi_deg": float(np.degrees(phi[i])),
                    "rows_past": int(phi.size - i - 1),
                    "W_change": float(g["G"][i] / G_cut - 1),
                    "d_change": float(g["d_over_R"][i] / d_cut - 1)}
    rows = [r for per_group in out.values() for r in per_group.values()]
    if rows:
        out["max_abs_W_change"] = max(abs(r["W_change"]) for r in rows)
        out["max_abs_d_change"] = max(abs(r["d_change"]) for r in rows)
    return out


def bead(table: Path) -> dict:
    r = Table(table).query(BEAD["W"], BEAD["sigma"], BEAD["R"], E=BEAD["E"])
    mu = BEAD["E"] / 3
    return BEAD | {"s": BEAD["sigma"] / (mu * BEAD["R"]),
                   "W_over_muR": BEAD["W"] / (mu * BEAD["R"]),
                   "d_over_R": float(r.d_over_R), "a_over_R": float(r.a_over_R),
                   "phi_deg": float(r.phi)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", type=Path, default=None)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/query-reach-result.json"))
    args = ap.parse_args()
    table = args.table or shipped_table()
    reach = march_reach(table)
    checked = [r["tip_energy_max"] for r in reach.values() if r["tip_energy_max"] is not None]
    res = {"table": str(table), "reach": reach,
           "tip_sizes": sum(r["tip_sizes"] for r in reach.values()),
           "tip_sizes_checked": sum(r["tip_sizes_checked"] for r in reach.values()),
           "tip_energy_max": max(checked) if checked else None,
           "energy_max": max(r["energy_max"] for r in reach.values()),
           "held_out": held_out(table), "held_out_one_spline": held_out(table, one_spline(table)),
           "equator_fit": equator_fit(table), "bead": bead(table)}
    args.out.write_text(json.dumps(res, indent=1) + "\n")
    for s, r in res["reach"].items():
        print(f"{s if s.startswith('seam') else 's = ' + s}: march to a/R {r['a_over_R']:.3f}, "
              f"phi {r['phi_deg']:.1f} deg "
              f"({r['tip_sizes']} sizes tip-accepted); query to phi {r['query_phi_deg']:.1f} deg")
    for key, label in (("held_out", "held out"),
                       ("held_out_one_spline", "  read as one spline across the seam")):
        print(label + ": " + "; ".join(
            f"{part.replace('_', ' ')} d {h['max_err_d']:.2%}, a {h['max_err_a']:.2%}"
            for part, h in res[key].items() if part in ("off_seam", "seam", "above_seam")))
    e = res["equator_fit"]
    if e:
        print(f"rows past the equator move the last row before it by up to "
              f"{e['max_abs_W_change']:.2%} in W and {e['max_abs_d_change']:.2%} in d "
              "(the local fit)")
    b = res["bead"]
    print(f"bead: s = {b['s']:.3g}, W/(mu R) = {b['W_over_muR']:.3g}: d/R {b['d_over_R']:.4f}, "
          f"a/R {b['a_over_R']:.4f}")


if __name__ == "__main__":
    main()
