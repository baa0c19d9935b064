"""The liquid limit approached in 1/s, past the equator.

The liquid limit (s -> infinity: d/R = W/sigma, phi = arccos(1 - W/sigma)) is
exact only at infinite s, so a march at s = 100 sits a few percent off it
(eq 12 puts the correction at order 1/s).  Here the table's large-s marches
are read at a common W/sigma and extrapolated to 1/s -> 0 by a polynomial in
1/s: the extrapolated depth and contact angle must land on the liquid limit,
wherever the marches reach, past the equator too.  Every quantity is
dimensionless."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
from scipy.interpolate import PchipInterpolator

from contactst.theory import liquid_depth


def large_s_marches(table: Path, s_min: float = 20.0) -> list[dict]:
    """W/sigma, d/R and phi (deg) of every march (table and held out) with
    s >= s_min, from the first row on which W/sigma rises monotonically."""
    out = []
    with h5py.File(table, "r") as f:
        for group in ("marches", "holdout"):
            for g in f.get(group, {}).values():
                s = float(g.attrs["s"])
                if "G" not in g or s < s_min:
                    continue
                w, d, phi = g["G"][()] / s, g["d_over_R"][()], np.degrees(g["phi"][()])
                ok = np.isfinite(w) & np.isfinite(d)
                w, d, phi = w[ok], d[ok], phi[ok]
                # the seed's few smallest contacts can wiggle in W; the
                # interpolation in W/sigma needs the rising part only
                start = np.flatnonzero(np.diff(w) <= 0)
                start = start[-1] + 1 if start.size else 0
                out.append(dict(s=s, w=w[start:], d=d[start:], phi=phi[start:]))
    return sorted(out, key=lambda m: m["s"])


def at_common_w(marches: list[dict], w_over_sigma: float) -> dict:
    """d/R and phi (deg) of each march at one W/sigma (PCHIP in W/sigma);
    marches that do not reach it are left out."""
    rows = [(m["s"], float(PchipInterpolator(m["w"], m["d"])(w_over_sigma)),
             float(PchipInterpolator(m["w"], m["phi"])(w_over_sigma)))
            for m in marches if m["w"][0] <= w_over_sigma <= m["w"][-1]]
    s, d, phi = (np.array(c) for c in zip(*rows)) if rows else (np.empty(0),) * 3
    return dict(s=s, d=d, phi=phi)


def extrapolate_in_inverse_s(s: np.ndarray, y: np.ndarray, degree: int = 2) -> float:
    """y at 1/s -> 0 from a least-squares polynomial of the given degree in
    1/s (NaN with too few marches to leave a spare degree of freedom)."""
    if s.size < degree + 2:
        return float("nan")
    return float(np.polyfit(1.0 / s, y, degree)[-1])


def liquid_extrapolation(table: Path, w_over_sigma: np.ndarray, s_min: float = 20.0,
                         degree: int = 2) -> dict:
    """Per W/sigma: d/R and phi (deg) extrapolated to s -> infinity, the
    liquid limit's values, and how many marches went into each."""
    marches = large_s_marches(Path(table), s_min)
    w = np.atleast_1d(np.asarray(w_over_sigma, dtype=float))
    d_inf, phi_inf, n = (np.full(w.size, np.nan) for _ in range(3))
    for i, wi in enumerate(w):
        c = at_common_w(marches, wi)
        n[i] = c["s"].size
        d_inf[i] = extrapolate_in_inverse_s(c["s"], c["d"], degree)
        phi_inf[i] = extrapolate_in_inverse_s(c["s"], c["phi"], degree)
    return dict(w_over_sigma=w, d_inf=d_inf, phi_inf_deg=phi_inf, n_marches=n,
                d_liquid=liquid_depth(w), phi_liquid_deg=np.degrees(np.arccos(1.0 - w)))


def fig_liquid(table: Path, s_min: float = 20.0):
    """The large-s marches' departure from the liquid limit in d/R and phi,
    against W/sigma, and their extrapolation to s -> infinity."""
    from .paper import _plt

    plt = _plt()
    marches = large_s_marches(Path(table), 10.0)
    if not any(m["s"] >= s_min for m in marches):
        raise ValueError(f"{table} has no march with s >= {s_min:g}")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for m in marches:
        w = m["w"]
        axes[0].plot(w, 100 * (m["d"] / w - 1), "o-", ms=3, lw=0.7, label=f"s = {m['s']:g}")
        axes[1].plot(w, m["phi"] - np.degrees(np.arccos(np.clip(1 - w, -1, 1))), "o-", ms=3, lw=0.7)
    top = min(2.0, max(m["w"][-1] for m in marches if m["s"] >= s_min))
    ex = liquid_extrapolation(Path(table), np.linspace(0.2, top, 40), s_min)
    ok = ex["n_marches"] >= 4
    axes[0].plot(ex["w_over_sigma"][ok], 100 * (ex["d_inf"][ok] / ex["d_liquid"][ok] - 1), "k-", lw=2,
                 label=f"extrapolated to 1/s → 0 (quadratic, s ≥ {s_min:g})")
    axes[1].plot(ex["w_over_sigma"][ok], ex["phi_inf_deg"][ok] - ex["phi_liquid_deg"][ok], "k-", lw=2)
    for ax, ylabel in zip(axes, ("d/R ÷ (W/σ) − 1  (%)", "φ − arccos(1 − W/σ)  (deg)")):
        ax.axhline(0, color="0.6", lw=0.8)
        ax.axvline(1, color="0.6", lw=0.8, ls=":")
        ax.set(xlabel="W/σ (1 = equator in the liquid limit)", ylabel=ylabel)
    axes[0].legend(fontsize=7)
    fig.suptitle("Approach to the liquid limit (dotted line at W/σ = 1: the equator in that limit)")
    fig.tight_layout()
    return fig
