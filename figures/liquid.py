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

import numpy as np
from scipy.interpolate import PchipInterpolator

from contactst._query.table import stored_marches
from contactst.theory import liquid_depth

from .style import new_figure

SEED_W_OVER_SIGMA = 0.05  # below it the seed's first contacts may wiggle in W


def large_s_marches(table: Path, s_min: float = 20.0) -> list[dict]:
    """W/sigma, d/R and phi (deg) of every march (table and held out) with
    s >= s_min, from the seed's last non-rising W on (a ValueError if W
    falls anywhere past the seed: the interpolation in W/sigma needs it to
    rise)."""
    out = []
    for g in stored_marches(table, ("marches", "holdout"), ("G", "d_over_R", "phi")):
        s = g["s"]
        if s < s_min:
            continue
        w, d, phi = g["G"] / s, g["d_over_R"], np.degrees(g["phi"])
        ok = np.isfinite(w) & np.isfinite(d)
        w, d, phi = w[ok], d[ok], phi[ok]
        falls = np.flatnonzero(np.diff(w) <= 0)
        if np.any(w[falls + 1] > SEED_W_OVER_SIGMA):
            raise ValueError(f"W/sigma falls past the seed in the march at s = {s:g}")
        start = falls[-1] + 1 if falls.size else 0
        if w.size - start < 4:
            continue
        out.append(dict(s=s, w=w[start:], d=d[start:], phi=phi[start:]))
    return sorted(out, key=lambda m: m["s"])


def at_common_w(marches: list[dict], w_over_sigma: np.ndarray) -> dict:
    """d/R and phi (deg) of each march at the given W/sigma values (PCHIP in
    W/sigma), NaN where a march does not reach; rows by march."""
    w = np.atleast_1d(np.asarray(w_over_sigma, dtype=float))
    d, phi = (np.full((len(marches), w.size), np.nan) for _ in range(2))
    for i, m in enumerate(marches):
        inside = (w >= m["w"][0]) & (w <= m["w"][-1])
        d[i, inside] = PchipInterpolator(m["w"], m["d"])(w[inside])
        phi[i, inside] = PchipInterpolator(m["w"], m["phi"])(w[inside])
    return dict(s=np.array([m["s"] for m in marches]), d=d, phi=phi)


def extrapolate_in_inverse_s(s: np.ndarray, y: np.ndarray, degree: int = 2) -> float:
    """y at 1/s -> 0 from a least-squares polynomial of the given degree in
    1/s (NaN with too few marches to leave a spare degree of freedom)."""
    if s.size < degree + 2:
        return float("nan")
    return float(np.polyfit(1.0 / s, y, degree)[-1])


def liquid_extrapolation(table: Path | list[dict], w_over_sigma: np.ndarray,
                         s_min: float = 20.0, degree: int = 2) -> dict:
    """Per W/sigma: d/R and phi (deg) extrapolated to s -> infinity from the
    marches with s >= s_min (a table path, or large_s_marches' list), the
    liquid limit's values, and how many marches went into each."""
    marches = large_s_marches(Path(table), s_min) if isinstance(table, (str, Path)) else \
        [m for m in table if m["s"] >= s_min]
    w = np.atleast_1d(np.asarray(w_over_sigma, dtype=float))
    c = at_common_w(marches, w)
    d_inf, phi_inf, n = (np.full(w.size, np.nan) for _ in range(3))
    for i in range(w.size):
        have = np.isfinite(c["d"][:, i])
        n[i] = have.sum()
        d_inf[i] = extrapolate_in_inverse_s(c["s"][have], c["d"][have, i], degree)
        phi_inf[i] = extrapolate_in_inverse_s(c["s"][have], c["phi"][have, i], degree)
    return dict(w_over_sigma=w, d_inf=d_inf, phi_inf_deg=phi_inf, n_marches=n,
                d_liquid=liquid_depth(w), phi_liquid_deg=np.degrees(np.arccos(1.0 - w)))


def fig_liquid(table: Path, s_min: float = 20.0, s_show: float = 10.0):
    """The departure from the liquid limit in d/R and phi against W/sigma of
    the marches with s >= s_show, and (right, on its own scale) that of
    their extrapolation to s -> infinity from the marches with s >= s_min."""
    marches = large_s_marches(Path(table), min(s_show, s_min))
    if not any(m["s"] >= s_min for m in marches):
        raise ValueError(f"{table} has no march with s >= {s_min:g}")
    fig = new_figure(figsize=(15, 4))
    axes = fig.subplots(1, 3)
    for m in marches:
        w = m["w"]
        axes[0].plot(w, 100 * (m["d"] / w - 1), "o-", ms=3, lw=0.7, label=f"s = {m['s']:g}")
        liquid = w <= 2.0  # no liquid contact angle beyond
        axes[1].plot(w[liquid], m["phi"][liquid] - np.degrees(np.arccos(1 - w[liquid])), "o-",
                     ms=3, lw=0.7)
    top = min(2.0, max(m["w"][-1] for m in marches if m["s"] >= s_min))
    ex = liquid_extrapolation(marches, np.linspace(0.05, top, 60), s_min)
    ok = ex["n_marches"] >= 4
    w = ex["w_over_sigma"][ok]
    axes[2].plot(w, 100 * (ex["d_inf"][ok] / ex["d_liquid"][ok] - 1), "k-", lw=1.5,
                 label="d/R ÷ (W/σ) − 1  (%)")
    axes[2].plot(w, ex["phi_inf_deg"][ok] - ex["phi_liquid_deg"][ok], "k--", lw=1.5,
                 label="φ − arccos(1 − W/σ)  (deg)")
    axes[2].set_title(f"extrapolated to 1/s → 0 (quadratic in 1/s, marches with s ≥ {s_min:g})",
                      fontsize=9)
    axes[2].legend(fontsize=8)
    for ax, ylabel in zip(axes, ("d/R ÷ (W/σ) − 1  (%)", "φ − arccos(1 − W/σ)  (deg)",
                                 "departure of the extrapolation")):
        ax.axhline(0, color="0.6", lw=0.8)
        ax.axvline(1, color="0.6", lw=0.8, ls=":")
        ax.set(xlabel="W/σ (dotted: the equator in the liquid limit)", ylabel=ylabel)
    axes[0].legend(fontsize=7)
    fig.suptitle("Approach to the liquid limit d/R = W/σ, φ = arccos(1 − W/σ), past the equator")
    fig.tight_layout()
    return fig
