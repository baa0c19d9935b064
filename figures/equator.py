"""Through the equator: d/R, W/sigma and Gamma against the contact line's
polar angle phi, for the marches of a sweep that pass phi = 90 deg, with the
liquid limit and eq (12) overlaid, and the size of any jump at the equator.

Past the equator a/R falls again, so everything here is plotted against phi
(monotonic along a march).  Every axis is dimensionless."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import colormaps

from contactst._query.table import stored_marches
from contactst.theory import style_depth

from .style import new_figure


def marches_past_equator(table: Path, margin_deg: float = 5.0) -> list[dict]:
    """The table's marches whose contact line passes 90 + margin deg (s > 0)."""
    out = []
    for m in stored_marches(table, names=("phi", "a_over_R", "d_over_R", "G", "Gamma")):
        s = m.pop("s")
        m.pop("group")
        if s <= 0 or np.degrees(m["phi"]).max() < 90.0 + margin_deg:
            continue
        ok = np.isfinite(m["G"]) & np.isfinite(m["d_over_R"])
        m = {k: v[ok] for k, v in m.items()}
        m["phi_deg"] = np.degrees(m["phi"])
        m["s"] = s
        out.append(m)
    return sorted(out, key=lambda m: m["s"])


def equator_jump(phi_deg: np.ndarray, y: np.ndarray, window_deg: float = 30.0,
                 degree: int = 3) -> float:
    """Relative jump of y at phi = 90 deg: a least-squares fit of ln y over
    the points within window_deg of the equator by a polynomial in phi plus a
    step at 90 deg, J H(phi - 90); returns exp(J) - 1.  One fit across both
    sides, because past the equator one rolled edge spans 8-12 deg, so a
    30-deg window holds only 3-4 points there.  NaN when a side has fewer
    than 3 points or the fit has no spare degree of freedom."""
    near = np.abs(phi_deg - 90.0) < window_deg
    x, ly = phi_deg[near] - 90.0, np.log(y[near])
    step = (x > 0).astype(float)
    if step.sum() < 3 or (1 - step).sum() < 3 or x.size <= degree + 2:
        return float("nan")
    A = np.column_stack([x ** k for k in range(degree + 1)] + [step])
    coef, *_ = np.linalg.lstsq(A, ly, rcond=None)
    return float(np.expm1(coef[-1]))


def fig_equator(table: Path):
    """d/R, W/sigma and Gamma/(sigma R^2) against phi for the marches that
    pass the equator (a ValueError if none does)."""
    marches = marches_past_equator(Path(table))
    if not marches:
        raise ValueError(f"{table} has no march past the equator (phi > 95 deg)")
    fig = new_figure(figsize=(13, 4))
    axes = fig.subplots(1, 3)
    # one colour per march, ordered by s: more marches than a cycle has colours
    colours = colormaps["viridis"](np.linspace(0.0, 0.9, len(marches)))
    for m, colour in zip(marches, colours):
        s, phi = m["s"], m["phi_deg"]
        jumps = [equator_jump(phi, m[k]) for k in ("d_over_R", "G", "Gamma")]
        label = f"s = {s:g}" + ("" if np.isnan(jumps[1]) else
                                f" (step at 90°: G {100 * jumps[1]:+.2f}%, "
                                f"d {100 * jumps[0]:+.2f}%)")
        axes[0].plot(phi, m["d_over_R"], "o", ms=3, color=colour, label=label)
        axes[0].plot(phi, style_depth(m["G"], s), "-", lw=0.8, color=colour)
        axes[1].plot(phi, m["G"] / s, "o", ms=3, color=colour)
        axes[2].plot(phi, m["Gamma"] / s, "o", ms=3, color=colour)
    phi_t = np.linspace(0, 170, 200)
    axes[0].plot(phi_t, 1 - np.cos(np.radians(phi_t)), "k--", lw=1,
                 label="liquid: d/R = 1 − cos φ")
    axes[1].plot(phi_t, 1 - np.cos(np.radians(phi_t)), "k--", lw=1, label="liquid: W/σ = d/R")
    for ax, ylabel in zip(axes, ("d/R (lines: eq 12 at the FE W)", "W/σ = G/s",
                                 "Γ/(σR²)")):
        ax.axvline(90, color="0.6", lw=0.8)
        ax.set(xlabel="contact line's polar angle φ (deg; 90 = equator)", ylabel=ylabel)
    axes[0].legend(fontsize=7)
    axes[1].legend(fontsize=7)
    fig.suptitle("Through the equator (grey line, φ = 90°); the legend gives the fitted step of G and d there")
    fig.tight_layout()
    return fig
