"""When a converged state is admissible: no cell inverted or folded, except,
when the march allows it, the cells at the contact line.

The guard refuses a state with J < min_jacobian at a quadrature point, and
(the nodal guard) one with a cell folded at one of its P2 nodes.  Both are
checked cell by cell here so that the cells at the contact line can be told
apart from the rest.

Why the contact line may be exempt.  The free surface's stretch at the
contact line grows without bound as it is approached (a power of the
distance), and at s = 0 the contact edge carries JKR's square-root field.  A
straight-sided P2 cell with a vertex there folds once the field is resolved
finely enough: the finer the cell, the smaller the contact at which it folds
(research/past-equator-notes.md, 9.6).  The global quantities do not follow
the fold: across tip resolutions the energy moves by ~1e-5 folded or not.
So with ``tip_rings = k > 0`` the guard skips the k layers of cells around
the contact line node, and such a state is judged by the march's own checks
of its global quantities instead (the contact line advances, the energy
balance holds) and by the mesh study of benchmarks/tip_convergence.py.
Every state accepted that way is counted, and the count is stored per
contact size (`tip_states`), so a reader can tell the two criteria apart.
"""

from __future__ import annotations

import numpy as np


class Inadmissible(RuntimeError):
    """A converged state the guard refuses (solve_state raises it on as a
    ConvergenceError)."""


# The global checks that judge a march's sizes where the guard is relaxed at
# the contact line: the work done against the stored energy (eq 10 against
# Gamma) within this fraction, and the contact line ahead of the last size.
ENERGY_TOLERANCE = 2e-3


def check_size(phi_last: float | None, phi: float, gamma: float, gamma_work: float) -> None:
    """Refuse (raise Inadmissible) a contact size whose global quantities
    show that the march has stopped converging: its contact line is not
    ahead of the last one, or the work that made it is not its stored
    energy (where that was checked: Gamma_work finite)."""
    if not 0.0 < phi < np.pi:
        raise Inadmissible(f"the contact line left the sphere's side (phi = "
                           f"{np.degrees(phi):.1f} deg: its node crossed the axis)")
    if phi_last is not None and not phi > phi_last:
        raise Inadmissible(f"the contact line did not advance (phi = {np.degrees(phi):.1f} deg "
                           f"after {np.degrees(phi_last):.1f} deg)")
    if not np.isfinite(gamma_work):
        return
    if not (np.isfinite(gamma) and gamma > 0.0):
        raise Inadmissible(f"the stored energy is {gamma:.3g}, not a positive number")
    if abs(gamma_work / gamma - 1.0) > ENERGY_TOLERANCE:
        raise Inadmissible(f"the work done is {gamma_work / gamma - 1.0:+.2%} off the stored "
                           f"energy (more than {ENERGY_TOLERANCE:.1%})")


class Guard:
    """The admissibility check of one march's states.

    Parameters
    ----------
    bulk : bulk.Bulk
    surface_nodes : the free surface's P2 nodes, from the axis outwards.
    min_jacobian : the smallest J allowed at a quadrature point.
    nodal : also refuse a cell folded at one of its P2 nodes.
    tip_rings : layers of cells around the contact line exempt from both
        checks (0: none).
    """

    def __init__(self, bulk, surface_nodes: np.ndarray, *, min_jacobian: float = 0.05,
                 nodal: bool = False, tip_rings: int = 0):
        self.bulk = bulk
        self.min_jacobian = float(min_jacobian)
        self.nodal = bool(nodal)
        self.tip_rings = int(tip_rings)
        self.tip_states = 0  # states accepted with cells at the contact line failing the guard
        self._surface = np.zeros(bulk.n_nodes, dtype=bool)
        self._surface[surface_nodes] = True
        self._surface_order = np.asarray(surface_nodes)  # vertex, mid-side, vertex, ...
        self._cells = bulk.ub.element_dofs          # (6, E) P2 nodes of each cell
        self._vertices = bulk.ub.mesh.t             # (3, E)
        self._n_vertices = bulk.n_vertices          # P2 numbering: vertices first
        self._tip_key = None
        self._tip = np.zeros(self._cells.shape[1], dtype=bool)

    def tip_cells(self, contact_node: int) -> np.ndarray:
        """Mask (E,) of the cells within tip_rings layers of `contact_node`:
        the cells that hold it (for a mid-side node, those that hold either
        end of its surface edge, so that a ring is the same whether the
        contact line sits on a vertex or between two), then those sharing a
        vertex with them, and so on."""
        if self._tip_key != contact_node:
            ends = [contact_node]
            if contact_node >= self._n_vertices:
                k = int(np.nonzero(self._surface_order == contact_node)[0][0])
                ends = self._surface_order[[k - 1, k + 1]]
            tip = np.any(np.isin(self._cells, ends), axis=0)
            for _ in range(self.tip_rings - 1):
                verts = np.unique(self._vertices[:, tip])
                tip = np.any(np.isin(self._vertices, verts), axis=0)
            self._tip_key, self._tip = contact_node, tip
        return self._tip

    def check(self, x: np.ndarray, bonded: np.ndarray) -> None:
        """Refuse the state x (raise Inadmissible), or accept it; a state
        accepted only because its failing cells are at the contact line of
        the bonded set `bonded` is counted in tip_states."""
        j_cell = self.bulk.cell_min_jacobian(x)
        bad = j_cell < self.min_jacobian
        if self.nodal:
            j_node = self.bulk.cell_min_nodal_jacobian(x)
            bad = bad | (j_node <= 0.0)
        if not bad.any():
            return
        keep = np.ones_like(bad)
        if self.tip_rings > 0 and bonded.size:
            on_surface = bonded[self._surface[bonded]]
            keep = ~self.tip_cells(int(on_surface[np.argmax(self.bulk.node_coords[0, on_surface])]))
        where = " outside the contact line's cells" if self.tip_rings else ""
        jmin = float(j_cell[keep].min())
        if self.nodal and (keep & (j_node <= 0.0)).any():
            raise Inadmissible(f"a cell is folded at a node{where} (J = {j_node[keep].min():.3f} "
                               f"there, min J = {jmin:.3f} at the quadrature points)")
        if jmin < self.min_jacobian:
            raise Inadmissible(f"elements nearly inverted{where} (min J = {jmin:.3f})")
        self.tip_states += 1
