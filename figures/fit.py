"""The picture of a fit, like the paper's Fig. 5: d and a against R on log
axes, the measured beads, the FE fit and JKR at the same W for comparison."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .style import new_figure, save_png

DPI = 120


def plot_fit(results, curves, path: Path):
    """Two panels (d, a against R, micrometres), one colour per gel; filled
    markers: beads fitted; hollow: beads outside the table's reach; solid
    line: the FE surface at the fitted W and sigma (absent outside the
    reach); dashed: JKR with the same W (sigma ignored)."""
    from matplotlib import rcParams
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

    fig = new_figure(figsize=(9, 4.6), layout="constrained")
    axes = fig.subplots(1, 2)
    handles = []
    any_out = False
    colors = rcParams["axes.prop_cycle"].by_key()["color"]
    k = 0
    for res, cur in zip(results, curves):
        b = res.beads
        gel = np.asarray(b["gel"], dtype=object)
        used = np.asarray(b["used"], bool)
        for g in res.gels:
            c = colors[k % len(colors)]
            k += 1
            sel = gel == g
            E = 3 * res.mu[g]
            lab = f"{g + ': ' if g else ''}E = {E / 1e3:.3g} kPa"
            fitlab = f"W = {res.W * 1e3:.3g}, σ = {res.sigma * 1e3:.3g} mN/m"
            if res.status["sigma"] not in ("constrained", "poorly constrained"):
                fitlab = f"W = {res.W * 1e3:.3g} mN/m, σ unconstrained"
            handles.append(Line2D([], [], color=c, marker="o", ms=4, label=f"{lab}; fit {fitlab}"))
            for ax, q in zip(axes, ("d", "a")):
                R = np.asarray(b["R"], float) * 1e6
                y = np.asarray(b[q], float) * 1e6
                err = np.asarray(b[f"{q}_err"], float) * 1e6
                m_in, m_out = sel & used, sel & ~used
                ax.errorbar(R[m_in], y[m_in], yerr=np.where(np.isfinite(err[m_in]), err[m_in], 0),
                            fmt="o", color=c, ms=4)
                if m_out.any():
                    any_out = True
                    ax.plot(R[m_out], y[m_out], "o", mfc="none", color=c, ms=4)
                cg = cur[g]
                Rc = np.asarray(cg["R"], float) * 1e6
                ax.plot(Rc, np.asarray(cg[f"{q}_fit"], float) * 1e6, "-", color=c, lw=1.2)
                ax.plot(Rc, np.asarray(cg[f"{q}_jkr"], float) * 1e6, "--", color=c, lw=0.8)
    for ax, q in zip(axes, ("depth d", "contact radius a")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            axis.set_major_formatter(FormatStrFormatter("%g"))
            axis.set_minor_formatter(NullFormatter())
        ax.set(xlabel="sphere radius R (µm)", ylabel=f"{q} (µm)")
    handles += [Line2D([], [], color="k", lw=1.2, label="FE surface at the fit"),
                Line2D([], [], color="k", lw=0.8, ls="--", label="JKR, same W (σ = 0)")]
    if any_out:
        handles.append(Line2D([], [], color="k", marker="o", mfc="none", ls="none",
                              label="outside the table's reach (not fitted)"))
    fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=7, frameon=False)
    return save_png(fig, path, DPI)
