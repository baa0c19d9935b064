"""No-slip adhesive contact with a rigid sphere of radius 1.

The sphere's centre is at (0, 1 - delta): delta is how far its lowest point
has moved below the undeformed surface z = 0.  A surface node that touches the
sphere is bonded where it touched: its offset b = x - c(delta) from the centre
is frozen, and from then on it moves rigidly with the sphere,
x = c(delta) + b.  With the bonded set fixed, the unknowns are the free
degrees of freedom and delta,

    x = x_c + T y,    y = (x_free, delta),

and the generalised force conjugate to delta is the load on the sphere,
P = dPi/d(delta) = (T^T R)_delta (positive when it pushes the sphere in).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def sphere_centre(delta: float) -> np.ndarray:
    return np.array([0.0, 1.0 - delta])


def gap(position: np.ndarray, delta: float) -> float:
    """Signed distance of a point (r, z) outside the unit sphere."""
    return float(np.hypot(*(position - sphere_centre(delta))) - 1.0)


def polar_angle(offset: np.ndarray) -> float:
    """Polar angle on the sphere of a point at offset (r, z) from the centre,
    measured from the sphere's lowest point."""
    return float(np.arctan2(offset[0], -offset[1]))


def wedge_angle(points: np.ndarray, delta: float, first_free: int) -> float:
    """The gel's wedge at the contact line, in degrees: the angle, measured
    through the gel, between the sphere's surface behind the contact line
    (the bonded side) and the free surface leaving it.  `points` (m, 2) are
    deformed surface positions in order from the axis, the bonded ones
    first; the contact line is the vertex points[first_free - 1], and the
    free surface's direction there is the tangent of the quadratic edge
    through it, the next (mid-side) node and the vertex after.  In the
    liquid limit it is Young's angle, W/sigma = 1 + cos(theta): it closes as
    W/sigma tends to 2 (complete wetting), where the states with a contact
    line at a finite angle run out."""
    rel = np.asarray(points, dtype=float) - sphere_centre(delta)
    b = rel[first_free - 1]
    t = 4.0 * (rel[first_free] - b) - (rel[first_free + 1] - b)   # d/ds of the P2 edge at b
    n = b / np.hypot(*b)                      # the sphere's outward normal there
    behind = np.array([n[1], -n[0]])          # along the sphere, towards the axis
    return float(np.degrees(np.arctan2(t @ n, t @ behind)))


class BondedSet:
    """Surface nodes bonded to the sphere and the reduction x <-> y."""

    def __init__(self, n_nodes: int, n_dofs: int, fixed_dofs: np.ndarray, X: np.ndarray):
        self.n_nodes, self.n_dofs = n_nodes, n_dofs
        self.fixed_dofs = fixed_dofs
        self.X = X
        self.nodes = np.zeros(0, dtype=int)
        self.offsets = np.zeros((0, 2))
        self.version = 0
        self._rebuild()

    def bond(self, nodes: np.ndarray, offsets: np.ndarray) -> None:
        self.nodes = np.concatenate([self.nodes, np.atleast_1d(nodes)])
        self.offsets = np.vstack([self.offsets, np.atleast_2d(offsets)])
        self._rebuild()

    def _rebuild(self) -> None:
        self.version += 1  # factorisations remember the version they belong to
        n = self.n_nodes
        mask = np.ones(self.n_dofs, dtype=bool)
        mask[self.fixed_dofs] = False
        mask[self.nodes] = False
        mask[self.nodes + n] = False
        self.free = np.nonzero(mask)[0]
        nf = self.free.size
        self.n_unknowns = nf + 1
        rows = np.concatenate([self.free, self.nodes + n])
        cols = np.concatenate([np.arange(nf), np.full(self.nodes.size, nf)])
        vals = np.concatenate([np.ones(nf), -np.ones(self.nodes.size)])
        self.T = sp.csr_matrix((vals, (rows, cols)), shape=(self.n_dofs, nf + 1))
        self.Tt = self.T.T.tocsr()

    # -- x <-> y ----------------------------------------------------------------
    def expand(self, y: np.ndarray, x_template: np.ndarray) -> np.ndarray:
        """Full state from the unknowns (fixed dofs taken from x_template)."""
        x = x_template.copy()
        x[self.free] = y[:-1]
        delta = y[-1]
        n, nodes = self.n_nodes, self.nodes
        c = sphere_centre(delta)
        x[nodes] = c[0] + self.offsets[:, 0] - self.X[0, nodes]
        x[nodes + n] = c[1] + self.offsets[:, 1] - self.X[1, nodes]
        return x

    def restrict(self, x: np.ndarray, delta: float) -> np.ndarray:
        return np.concatenate([x[self.free], [delta]])

    def reduce(self, K: sp.csr_matrix, R: np.ndarray):
        """T^T K T and T^T R (the last entry of the latter is the load P)."""
        return (self.Tt @ K @ self.T).tocsr(), self.Tt @ R
