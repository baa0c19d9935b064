"""Surface tension: the energy sigma x (current area) of the gel's top surface.

The top surface is a chain of quadratic (P2) edges; on an edge with nodes
(left, mid, right) the current position is ``x(xi) = sum_a N_a(xi) x_a`` and
its area, a surface of revolution about the z axis, is

    A = integral_0^1 2 pi x_r(xi) |x'(xi)| dxi.

The energy is included on the whole top surface, as in the paper: the part in
contact is bonded to the sphere and only translates with it, which leaves its
area unchanged, so only the free part contributes to the residual.  The
gradient and Hessian below are exact derivatives of the quadrature of A.
"""

from __future__ import annotations

import numpy as np

# Gauss-Legendre on [0, 1]; |x'| is not a polynomial, 5 points make the
# quadrature error negligible against the discretisation error.
_XG, _WG = np.polynomial.legendre.leggauss(5)
XI = 0.5 * (_XG + 1.0)
WEIGHTS = 0.5 * _WG

# Quadratic shape functions on [0, 1], nodes at 0 (left), 1/2 (mid), 1 (right).
N = np.array([2 * (XI - 0.5) * (XI - 1), 4 * XI * (1 - XI), 2 * XI * (XI - 0.5)])  # (3, G)
DN = np.array([4 * XI - 3, 4 - 8 * XI, 4 * XI - 1])                                  # (3, G)


class Surface:
    """The top surface z = 0 of the reference mesh as chained P2 edges."""

    def __init__(self, edge_nodes: np.ndarray, node_coords: np.ndarray, n_nodes: int):
        # edge_nodes: (Ne, 3) P2 node indices (left, mid, right), ordered by r.
        self.edge_nodes = edge_nodes
        self.n_nodes = n_nodes
        self.X = node_coords[:, edge_nodes].transpose(1, 2, 0)  # (Ne, 3, 2)
        # Local dofs of an edge: u_r of its 3 nodes, then u_z of its 3 nodes.
        self.dofs = np.hstack([edge_nodes, edge_nodes + n_nodes])  # (Ne, 6)

    def positions(self, x: np.ndarray) -> np.ndarray:
        u = np.stack([x[self.edge_nodes], x[self.edge_nodes + self.n_nodes]], axis=-1)
        return self.X + u                                           # (Ne, 3, 2)

    @staticmethod
    def _area_density(pos: np.ndarray):
        rq = np.einsum("ag,eac->ecg", N, pos)[:, 0]       # (Ne, G) x_r at Gauss points
        t = np.einsum("ag,eac->ecg", DN, pos)             # (Ne, 2, G) tangent x'
        tn = np.sqrt(t[:, 0] ** 2 + t[:, 1] ** 2)
        return rq, t, tn

    def area(self, x: np.ndarray) -> float:
        rq, _, tn = self._area_density(self.positions(x))
        return float(2 * np.pi * np.sum(rq * tn * WEIGHTS))

    def area_change(self, x: np.ndarray) -> float:
        """A(x) - A(0), written in the displacements so that nothing cancels:
        far out on a large domain x_r |x'| is ~1e6 while its change is ~1e-9."""
        u = self.positions(x) - self.X
        r0 = np.einsum("ag,eac->ecg", N, self.X)[:, 0]
        dr = np.einsum("ag,eac->ecg", N, u)[:, 0]
        _, n1, dn = self._length_change(u)
        return float(2 * np.pi * np.sum((dr * n1 + r0 * dn) * WEIGHTS))

    def _length_change(self, u: np.ndarray):
        """|X'|, |x'| and |x'| - |X'| at the Gauss points, the last without
        cancellation."""
        t0 = np.einsum("ag,eac->ecg", DN, self.X)
        dt = np.einsum("ag,eac->ecg", DN, u)
        n0 = np.sqrt(np.sum(t0 ** 2, axis=1))
        n1 = np.sqrt(np.sum((t0 + dt) ** 2, axis=1))
        return n0, n1, (2 * np.sum(t0 * dt, axis=1) + np.sum(dt ** 2, axis=1)) / (n1 + n0)

    def area_gradient(self, x: np.ndarray, n_dofs: int) -> np.ndarray:
        rq, t, tn = self._area_density(self.positions(x))
        w = 2 * np.pi * WEIGHTS
        # d(x_r |t|)/dx_{a,r} = N_a |t| + x_r t_r/|t| N'_a ; /dx_{a,z} = x_r t_z/|t| N'_a
        gr = np.einsum("ag,eg->ea", N, tn * w) + np.einsum("ag,eg->ea", DN, rq * t[:, 0] / tn * w)
        gz = np.einsum("ag,eg->ea", DN, rq * t[:, 1] / tn * w)
        g = np.hstack([gr, gz])
        return np.bincount(self.dofs.ravel(), g.ravel(), minlength=n_dofs)

    def local_hessians(self, x: np.ndarray) -> np.ndarray:
        """Element Hessians of the area, (Ne, 6, 6) in the local dof order."""
        rq, t, tn = self._area_density(self.positions(x))
        w = 2 * np.pi * WEIGHTS
        e_hat = t / tn[:, None]                                       # unit tangent
        Ne = rq.shape[0]
        H = np.zeros((Ne, 2, 3, 2, 3))  # [e, i, a, j, b]
        # x_r N'_a N'_b (delta_ij - e_i e_j)/|t|
        proj = np.eye(2)[None, :, :, None] - e_hat[:, :, None] * e_hat[:, None, :]  # (Ne,2,2,G)
        H += np.einsum("eijg,ag,bg,eg->eiajb", proj, DN, DN, rq / tn * w)
        # N_a delta_ir e_j N'_b + N_b delta_jr e_i N'_a
        cross = np.einsum("ag,ejg,bg,g->eajb", N, e_hat, DN, w)      # (Ne,3,2,3)
        H[:, 0] += cross
        H[:, :, :, 0] += cross.transpose(0, 2, 3, 1)
        return H.reshape(Ne, 6, 6)

    def pattern(self):
        rows = np.repeat(self.dofs, 6, axis=1).ravel()
        cols = np.tile(self.dofs, 6).ravel()
        return rows, cols
