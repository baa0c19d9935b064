"""The gel's wedge at the contact line where the shipped table's marches end.

    python research/past_equator/wedge.py [--out research/past_equator/results/wedge.json]

In the liquid limit the contact line sits at Young's angle, W/sigma =
1 + cos(theta), theta the angle between the gel's free surface and the
sphere measured through the gel; as W/sigma -> 2 the gel's wedge closes
(theta -> 0) and no state with a contact line at a finite angle is left
(complete wetting).  This reads, from the surface profiles the table
stores, theta at every recorded size of every march (marches, held-out
ones and the seam's; a loading march's sizes are its unloaded states, their
contact lines on vertices as a rolling march's are): the angle between the sphere's surface behind
the contact line (the bonded side) and the tangent of the first free P2
edge there (contactst.solver.contact.wedge_angle, as a rolling march's
stop message gives it).  Per march: theta at the last five sizes, W/sigma
there against Young's 1 + cos(theta), and the contact angle phi at which
theta, fitted linearly in phi over the last three sizes, reaches 0 (where
the march's states run out whatever the mesh), beside the stop reason the
table records.  Seconds; reads data/contactst-table.h5.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import h5py
import numpy as np

from contactst.solver.contact import sphere_centre, wedge_angle

HERE = Path(__file__).parent
TABLE = HERE.parents[1] / "data" / "contactst-table.h5"
BONDED_GAP = 1e-7  # a bonded node's gap is round-off; a free node's is >= 1e-3 here
LAST = 5


def wedge_of(r: np.ndarray, z: np.ndarray, delta: float) -> float:
    """theta (deg) at the contact line of one stored profile (surface nodes
    in order; the bonded ones are those on the sphere)."""
    ok = np.isfinite(r)
    points = np.column_stack([r[ok], z[ok]])
    gap = np.hypot(*(points - sphere_centre(delta)).T) - 1.0
    return wedge_angle(points, delta, int(np.argmax(gap > BONDED_GAP)))


def closing_phi(phi_deg: np.ndarray, theta: np.ndarray) -> float:
    """phi at which theta, linear in phi over the last three sizes, is 0."""
    slope, icpt = np.polyfit(phi_deg[-3:], theta[-3:], 1)
    return float(-icpt / slope) if slope < 0 else float("nan")


def march_summary(g) -> dict:
    phi = np.degrees(g["phi"][:])
    delta = g["d_raw"][:]
    ws = g["W_over_sigma"][:]
    th = np.array([wedge_of(g["profiles_r"][i], g["profiles_z"][i], delta[i])
                   for i in range(phi.size)])
    last = slice(phi.size - LAST, phi.size)
    return {"s": float(g.attrs["s"]), "reach_deg": float(phi[-1]),
            "stop": str(g.attrs["failure"]),
            "rows": [{"phi_deg": float(p), "W_over_sigma": float(w),
                      "theta_deg": round(float(t), 2),
                      "young_W_over_sigma": float(1 + np.cos(np.radians(t)))}
                     for p, w, t in zip(phi[last], ws[last], th[last])],
            "theta_at_reach_deg": round(float(th[-1]), 2),
            "closes_at_phi_deg": round(closing_phi(phi, th), 1),
            "young_fit": young_fit(ws, th)}


def young_fit(ws: np.ndarray, th: np.ndarray) -> dict:
    """How far theta is from Young's angle arccos(W/sigma - 1) where that
    exists (W/sigma in [0.2, 1.95]): the largest difference, degrees."""
    sel = (ws >= 0.2) & (ws <= 1.95)
    if not sel.any():
        return {}
    diff = th[sel] - np.degrees(np.arccos(ws[sel] - 1.0))
    return {"rows": int(sel.sum()), "largest_deg": round(float(np.abs(diff).max()), 2),
            "median_deg": round(float(np.median(diff)), 2)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(HERE / "results" / "wedge.json"))
    args = ap.parse_args()
    out = {"table": "data/contactst-table.h5", "s": {}}
    with h5py.File(TABLE, "r") as f:
        for group in ("marches", "holdout", "seam"):
            for name, g in f[group].items():
                m = march_summary(g)
                m["group"] = group
                out["s"][f"{m['s']:g}" + (" seam" if group == "seam" else "")] = m
                print(f"s = {m['s']:6g} ({group:7s}): reach {m['reach_deg']:5.1f} deg, "
                      f"W/sigma {m['rows'][-1]['W_over_sigma']:.3f}, theta there "
                      f"{m['theta_at_reach_deg']} deg, closes at {m['closes_at_phi_deg']} deg")
    out["s"] = dict(sorted(out["s"].items(), key=lambda kv: float(kv[0].split()[0])))
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
