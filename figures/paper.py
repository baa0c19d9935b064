"""The paper's figures (Xu, Jagota & Hui 2014) from a sweep table, each with
its closed-form theory overlaid, plus a regime map the paper does not have.

One function per figure; each takes the table path and returns a matplotlib
Figure.  `make_all` writes them as PNGs.  Every axis is dimensionless."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from contactst._query.cache import load_interpolant
from contactst._query.interpolant import REGIME_BOUNDS, surface_share
from contactst._query.table import stored_marches
from contactst.theory import (jkr_contact_radius, jkr_depth_from_w, liquid_contact_radius,
                              style_contact_radius, style_depth)

from .equator import fig_equator, marches_past_equator
from .liquid import fig_liquid, large_s_marches
from .style import new_figure, save_png

DPI = 110


def _march(table: Path, s: float) -> dict:
    """The stored march nearest to s (its arrays by name, and its s)."""
    out = min(stored_marches(table), key=lambda g: abs(g["s"] - s))
    out.pop("group")
    ok = np.isfinite(out["W_over_muR"])
    for k, v in list(out.items()):
        if isinstance(v, np.ndarray) and v.shape[:1] == ok.shape:
            out[k] = v[ok]
    return out


def _table_s(table: Path) -> np.ndarray:
    return np.array(sorted(m["s"] for m in stored_marches(table, names=())))


def _against_limit(x, m, x_theory, d_theory, a_theory, limit: str, xlabel: str, title: str,
                   log: bool):
    """FE d/R and a/R against x, with a limit theory's curves."""
    fig = new_figure(figsize=(5, 4))
    ax = fig.subplots()
    plot = ax.loglog if log else ax.plot
    plot(x, m["d_over_R"], "o", ms=3, label="FE d/R")
    plot(x, m["a_over_R"], "s", ms=3, label="FE a/R")
    plot(x_theory, d_theory, "k-", lw=1, label=f"{limit} d/R")
    plot(x_theory, a_theory, "k--", lw=1, label=f"{limit} a/R")
    ax.set(xlabel=xlabel, ylabel="d/R, a/R", title=title)
    ax.legend(fontsize=8)
    return fig


def fig3a(table: Path):
    """s = 0: d/R and a/R against W/(mu R), with JKR."""
    m = _march(table, 0.0)
    w = np.geomspace(m["W_over_muR"].min(), m["W_over_muR"].max() * 2, 200)
    return _against_limit(m["W_over_muR"], m, w, jkr_depth_from_w(w), jkr_contact_radius(w),
                          "JKR", "W/(μR)", f"Fig 3a: s = {m['s']:g}", log=True)


def fig3b(table: Path, s: float = 50.0):
    """Large s: d/R and a/R against W/sigma, with the liquid limit."""
    m = _march(table, s)
    Y = m["W_over_muR"] / m["s"]
    y = np.linspace(0, min(Y.max() * 1.05, 2.0), 200)
    return _against_limit(Y, m, y, y, liquid_contact_radius(y), "liquid", "W/σ",
                          f"Fig 3b: s = {m['s']:g}", log=False)


def fig4a(table: Path, s_max: float = 50.0):
    """d/R against W/(mu R) at W/sigma = 1 (so s = W/(mu R)), with both limits."""
    interp = load_interpolant(table)
    X = np.geomspace(1e-3, s_max, 300)
    d, _, code, _ = interp.evaluate(X, X)
    fig = new_figure(figsize=(5, 4))
    ax = fig.subplots()
    ax.semilogx(X, d, "C0-", lw=2, label="FE (table)")
    ax.semilogx(X, jkr_depth_from_w(X), "k--", lw=1, label="JKR (s = 0)")
    ax.semilogx(X, np.ones_like(X), "k:", lw=1, label="liquid, d/R = W/σ = 1")
    ax.semilogx(X, style_depth(X, X), "C3-.", lw=1, label="eq (12)")
    s_tab = _table_s(table)
    s_tab = s_tab[(s_tab > 0) & (s_tab <= s_max)]
    d_tab, _, c_tab, _ = interp.evaluate(s_tab, s_tab)
    ax.semilogx(s_tab, d_tab, "C0o", ms=4, label="at the table's s")
    ax.set(xlabel="W/(μR) = s at W/σ = 1", ylabel="d/R", ylim=(0, 1.6),
           title="Fig 4a: W/σ = 1, s from 0 to 50")
    ax.legend(fontsize=8)
    return fig


def fig4bcd(table: Path, s_values=(0.0, 1.0, 50.0), a_target: float = 0.5):
    """Unloaded surface profiles at equal contact area for three s."""
    fig = new_figure(figsize=(4 * len(s_values), 3.4))
    axes = fig.subplots(1, len(s_values), sharey=True)
    for ax, s in zip(np.atleast_1d(axes), s_values):
        m = _march(table, s)
        i = int(np.argmin(np.abs(m["a_over_R"] - a_target)))
        r, z = m["profiles_r"][i], m["profiles_z"][i]
        d = m["d_over_R"][i]
        t = np.linspace(-np.pi / 2, np.pi / 2, 200)
        ax.plot(r, z, "C0-", lw=1.5, label="gel surface")
        ax.plot(np.cos(t) * 1.0, 1.0 - d + np.sin(t), "k-", lw=1, label="sphere")
        ax.axhline(0, color="0.7", lw=0.5)
        ax.set(xlim=(0, 2.0), ylim=(-1.2, 0.8), aspect="equal", xlabel="r/R",
               title=f"s = {m['s']:g}: a/R = {m['a_over_R'][i]:.3f}, d/R = {d:.3f}")
    np.atleast_1d(axes)[0].set_ylabel("z/R")
    np.atleast_1d(axes)[0].legend(fontsize=8, loc="lower right")
    fig.suptitle("Figs 4b-d: unloaded profiles at equal contact area")
    fig.tight_layout()
    return fig


def fig6(table: Path, s_values=(0.1, 1.0, 10.0, 50.0)):
    """FE against eqs (12) (d) and (13) (a) for several s."""
    fig = new_figure(figsize=(9, 4))
    ax1, ax2 = fig.subplots(1, 2)
    for k, s in enumerate(s_values):
        m = _march(table, s)
        X, s_m = m["W_over_muR"], m["s"]
        d12 = style_depth(X, s_m)
        ax1.loglog(X, m["d_over_R"], "o", ms=2.5, color=f"C{k}", label=f"FE s = {s_m:g}")
        ax1.loglog(X, d12, "-", lw=1, color=f"C{k}")
        ax2.loglog(X, m["a_over_R"], "o", ms=2.5, color=f"C{k}", label=f"FE s = {s_m:g}")
        ax2.loglog(X, style_contact_radius(d12, s_m), "-", lw=1, color=f"C{k}")
    ax1.set(xlabel="W/(μR)", ylabel="d/R", title="Fig 6: d/R, FE (dots) and eq (12) (lines)")
    ax2.set(xlabel="W/(μR)", ylabel="a/R", title="a/R, FE (dots) and eq (13) (lines)")
    ax1.legend(fontsize=7)
    fig.tight_layout()
    return fig


def regime_map(table: Path):
    """Contours of d/R and a/R over (W/(mu R), W/sigma) from the query
    surface, and the regime bounds (surface tension's share of the adhesion
    energy, 10% and 90%)."""
    interp = load_interpolant(table)
    X = np.geomspace(1e-5, 300, 300)  # to s = 100 at W/sigma = 3
    Y = np.geomspace(1e-3, 2.0, 240)
    XX, YY = np.meshgrid(X, Y)
    S = XX / YY
    d, a, code, _ = interp.evaluate(XX, S)
    share = surface_share(XX, S, d)
    fig = new_figure(figsize=(10, 4.2))
    axes = fig.subplots(1, 2, sharey=True)
    base = [1e-4, 1e-3, 1e-2, 0.03, 0.1, 0.3, 0.5, 0.7, 0.9]
    # past the equator d/R passes 1 while a/R turns back below 1
    for ax, field, name, levels in ((axes[0], d, "d/R", base + [1.0, 1.25, 1.5]),
                                    (axes[1], a, "a/R", base + [0.99])):
        cs = ax.contour(XX, YY, field, levels=levels, colors="C0", linewidths=1)
        ax.clabel(cs, fontsize=7, fmt="%g")
        rb = ax.contour(XX, YY, share, levels=list(REGIME_BOUNDS), colors="C3",
                        linestyles=["--", "-."], linewidths=1)
        ax.clabel(rb, fontsize=7, fmt={REGIME_BOUNDS[0]: "10% surface", REGIME_BOUNDS[1]: "90% surface"})
        ax.set(xscale="log", yscale="log", xlabel="W/(μR)", title=f"{name} (blue); regime bounds (red)")
    axes[0].set_ylabel("W/σ")
    axes[0].text(2e-5, 1.2e-3, "blank: outside the table", fontsize=7, color="0.4")
    fig.suptitle("Regimes over (W/(μR), W/σ): surface tension's share of the adhesion energy")
    fig.tight_layout()
    return fig


FIGURES = {"fig3a": fig3a, "fig3b": fig3b, "fig4a": fig4a, "fig4bcd": fig4bcd, "fig6": fig6,
           "regimes": regime_map}


def make_all(table: Path, out_dir: Path) -> list[Path]:
    """Every figure the table supports, written to out_dir as <name>.png
    (PNGs without version metadata: the same table gives the same bytes)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = Path(table)
    # drawn only for tables that reach past the equator / have marches at s >= 20
    optional = {"equator": (marches_past_equator, fig_equator),
                "liquid": (large_s_marches, fig_liquid)}
    makers = dict(FIGURES) | {name: make for name, (has, make) in optional.items() if has(table)}
    written = []
    for name, make in makers.items():
        written.append(save_png(make(table), out_dir / f"{name}.png", DPI))
    return written
