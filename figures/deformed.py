"""The deformed gel near the contact line, for a few s = sigma/(mu R).

Each panel is the last state of a coarse march (the mesh in the current
configuration, coloured by the pressure unknown q = p - mu over mu), with
the sphere's outline: at small s the gel meets the sphere at a cusp, as in
JKR; with surface tension the free surface turns smoothly onto it, and past
the equator (large s, grown at zero load) it wraps the sphere like a liquid.
The marches run here (seconds each); nothing is read from a table.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .style import new_figure, save_png

# (s, contact-line angle in deg, growth): JKR-like, the transition, liquid-like
PANELS = ((0.1, 45.0, "loading"), (1.0, 60.0, "loading"), (10.0, 110.0, "rolling"))
MESH_RATIO = 1.1  # coarse enough that every cell is visible
WINDOW = 0.45      # half-width of the view around the contact line, R


@dataclass
class Snapshot:
    """A march's last state as a mesh: what a panel draws."""

    s: float
    phi_deg: float
    delta: float           # sphere displacement over R: its centre at z = 1 - delta
    points: np.ndarray     # (N, 2) current (r, z) over R
    cells: np.ndarray      # (E, 6) triangle6 node indices
    q: np.ndarray          # (N,) pressure unknown over mu


def snapshot(s: float, phi_deg: float, growth: str, mesh_ratio: float = MESH_RATIO) -> Snapshot:
    """Run the coarse march and keep its last contact size's state (run_march's
    on_size hook sees every state; the last one is kept)."""
    from contactst.solver import MeshOptions, SolverOptions, run_march
    from contactst.solver.states import deformed_mesh

    last = {}
    run_march(s, phi_deg, SolverOptions(mesh=MeshOptions(q=mesh_ratio), growth=growth),
              on_size=lambda hs, state, size: last.update(hs=hs, state=state, size=size))
    mesh = deformed_mesh(last["hs"], last["state"].x)
    return Snapshot(s=s, phi_deg=float(np.degrees(last["size"].phi)),
                    delta=float(last["state"].delta), points=mesh.points[:, :2],
                    cells=mesh.cells[0].data, q=mesh.point_data["q_over_mu"])


def contact_point(snap: Snapshot) -> np.ndarray:
    """Where the contact line is: on the sphere at the polar angle phi."""
    phi = np.radians(snap.phi_deg)
    return np.array([np.sin(phi), 1.0 - snap.delta - np.cos(phi)])


def fig_deformed(snaps: list[Snapshot]):
    from matplotlib.collections import PolyCollection

    fig = new_figure(figsize=(4.2 * len(snaps), 4.4))
    axes = fig.subplots(1, len(snaps))
    # each triangle6 as the polygon through its corners and mid-side nodes
    order = [0, 3, 1, 4, 2, 5]
    for ax, snap in zip(np.atleast_1d(axes), snaps):
        c = contact_point(snap)
        # every cell with a node in (or near) the view: large cells reach in from afar
        offset = np.abs(snap.points[snap.cells] - c).max(axis=2)      # (E, 6)
        near = np.any(offset < 2.5 * WINDOW, axis=1)
        cells = snap.cells[near][:, order]
        q_cell = snap.q[cells].mean(axis=1)
        lim = float(np.quantile(np.abs(q_cell), 0.95)) or 1.0
        polys = PolyCollection(snap.points[cells], array=np.clip(q_cell, -lim, lim),
                               cmap="RdBu_r", edgecolors="0.25", linewidths=0.25)
        polys.set_clim(-lim, lim)
        ax.add_collection(polys)
        t = np.linspace(0, 2 * np.pi, 400)
        ax.plot(np.sin(t), 1.0 - snap.delta - np.cos(t), color="k", lw=1.2)
        ax.plot(*c, "o", color="C1", ms=4)
        ax.set(xlim=(c[0] - WINDOW, c[0] + WINDOW), ylim=(c[1] - WINDOW, c[1] + WINDOW),
               aspect="equal", xlabel="r/R", ylabel="z/R",
               title=f"s = {snap.s:g}, contact line at {snap.phi_deg:.0f}°")
        fig.colorbar(polys, ax=ax, shrink=0.8, label="(p − μ)/μ")
    fig.suptitle("The deformed gel at the contact line (coarse mesh, q = "
                 f"{MESH_RATIO:g}; sphere in black, contact line in orange)")
    fig.tight_layout()
    return fig


def make(out_dir: Path, dpi: int = 110) -> Path:
    """Run the panels' marches and write deformed.png into out_dir."""
    snaps = [snapshot(s, phi, growth) for s, phi, growth in PANELS]
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    return save_png(fig_deformed(snaps), Path(out_dir) / "deformed.png", dpi)
