"""Bulk terms: the axisymmetric mixed neo-Hookean energy, its residual and tangent.

Incompressible by default; with a Poisson's ratio nu < 1/2 the pressure
equation is relaxed (perturbed Lagrangian, neohooke.py), which adds a P1 mass
block -c M to the tangent, c = (1 - 2 nu)/mu.  The same Taylor-Hood pair
serves both, so the compressible path tends to the incompressible one as
nu -> 1/2 without locking.

Taylor-Hood P2/P1 triangles.  scikit-fem supplies the elements, quadrature
and the basis functions at the quadrature points; the kernels below contract
them with the stress and the tangent for all cells and quadrature points at
once (a few batched matrix products per tangent), so a form is not evaluated once
per pair of basis functions.

Global unknowns: ``u_r`` at the P2 nodes ``[0, N2)``, ``u_z`` at
``[N2, 2 N2)``, ``p`` at the vertices ``[2 N2, 2 N2 + Nv)``.  The measure is
``dV = 2 pi r dr dz`` (reference configuration, total Lagrangian).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from skfem import Basis, ElementTriP1, ElementTriP2, MeshTri

from . import neohooke

QUADRATURE_ORDER = 4


class Bulk:
    """Precomputed basis data of the bulk integrals on one mesh."""

    def __init__(self, mesh: MeshTri, mu: float = 1.0, poisson: float = 0.5):
        self.mu = mu
        self.poisson = float(poisson)
        self.compliance = neohooke.volume_compliance(poisson, mu)
        ub = Basis(mesh, ElementTriP2(), intorder=QUADRATURE_ORDER)
        pb = Basis(mesh, ElementTriP1(), intorder=QUADRATURE_ORDER)
        self.ub, self.pb = ub, pb  # kept for field transfer (Basis.probes)
        self.n_nodes = ub.N
        self.n_vertices = pb.N
        self.n_dofs = 2 * ub.N + pb.N
        self.node_coords = ub.doflocs  # (2, N2) reference positions of P2 nodes

        r = np.asarray(ub.global_coordinates())[0]       # (E, Q)
        self.dV = 2.0 * np.pi * r * ub.dx                # (E, Q)
        phi = np.array([np.asarray(b[0]) for b in ub.basis])  # (6, E, Q)
        dphi = np.array([b[0].grad for b in ub.basis])   # (6, 2, E, Q)
        self.psi = np.array([np.asarray(b[0]) for b in pb.basis]).transpose(1, 2, 0)  # (E, Q, 3)

        E, Q = r.shape
        # B[e, q, i, a]: component i of dF for local displacement dof a
        # (a < 6: u_r of node a, a >= 6: u_z of node a - 6).
        B = np.zeros((E, Q, 5, 12))
        B[:, :, 0, :6] = dphi[:, 0].transpose(1, 2, 0)
        B[:, :, 1, :6] = dphi[:, 1].transpose(1, 2, 0)
        B[:, :, 4, :6] = (phi / r).transpose(1, 2, 0)
        B[:, :, 2, 6:] = dphi[:, 0].transpose(1, 2, 0)
        B[:, :, 3, 6:] = dphi[:, 1].transpose(1, 2, 0)
        # The tangent's kernels use B's non-zero blocks (local_tangents):
        # for u_r, the gradient (dN/dr, dN/dz) and the hoop term N/r; for
        # u_z, the gradient alone.
        self._Gr = np.ascontiguousarray(B[:, :, 0, :6])              # dN/dr (E, Q, 6)
        self._Gz = np.ascontiguousarray(B[:, :, 1, :6])              # dN/dz
        self._Nr = np.ascontiguousarray(B[:, :, 4, :6])              # N/r
        self._NrT = np.ascontiguousarray(self._Nr.transpose(0, 2, 1))
        self._grad = np.concatenate([self._Gr, self._Gz], axis=1)    # (E, 2Q, 6)
        # mu times the integral of B^T B: the part of K_uu that does not
        # depend on the state
        K0 = mu * np.einsum("eqia,eqib,eq->eab", B, B, self.dV)
        self._K0rr = np.ascontiguousarray(K0[:, :6, :6])
        self._K0zz = np.ascontiguousarray(K0[:, 6:, 6:])
        self._psi_dV = self.psi * self.dV[:, :, None]                 # (E, Q, 3)

        nd = ub.element_dofs  # (6, E)
        self.u_dofs = np.vstack([nd, nd + ub.N])          # (12, E)
        self.p_dofs = pb.element_dofs + 2 * ub.N          # (3, E)
        self.dofs = np.vstack([self.u_dofs, self.p_dofs])  # (15, E)

        # The same contractions as global sparse operators (only the non-zero
        # blocks of B): H = Bg x at all quadrature points, in the (i, e, q)
        # order, and q = Pg x; the residual is Bg^T (P dV) + Pg^T (...), the
        # scatter to the global dofs included.
        comp = [(0, slice(0, 6)), (1, slice(0, 6)), (4, slice(0, 6)),
                (2, slice(6, 12)), (3, slice(6, 12))]
        rows, cols, vals = [], [], []
        eq = np.arange(E * Q).reshape(E, Q)
        for i, a in comp:
            rows.append(np.repeat((i * E * Q + eq)[:, :, None], 6, axis=2).ravel())
            cols.append(np.repeat(self.u_dofs[a].T[:, None, :], Q, axis=1).ravel())
            vals.append(B[:, :, i, a].ravel())
        self._Bg = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows),
                                  np.concatenate(cols))), shape=(5 * E * Q, self.n_dofs))
        self._BgT = self._Bg.T.tocsr()
        self._Pg = sp.csr_matrix((self.psi.ravel(), (np.repeat(eq.ravel(), 3),
                                  np.repeat(self.p_dofs.T[:, None, :], Q, axis=1).ravel())),
                                 shape=(E * Q, self.n_dofs))
        self._PgT = self._Pg.T.tocsr()
        # K_pp = -c times the P1 mass matrix (E, 3, 3): state-independent
        self._Kpp = (-self.compliance * np.einsum("eqi,eqj,eq->eij", self.psi, self.psi, self.dV)
                     if self.compliance else None)

    # -- kinematics -----------------------------------------------------------
    def fields(self, x: np.ndarray):
        """H = F - I (5, E, Q) and q = p - mu (E, Q) at the quadrature points."""
        E, Q = self.dV.shape
        return (self._Bg @ x).reshape(5, E, Q), (self._Pg @ x).reshape(E, Q)

    # -- energy, residual, tangent ---------------------------------------------
    def stored_energy(self, x: np.ndarray) -> float:
        """U_E at a discrete solution: the integral of mu/2 (I1 - 3) - mu (J - 1)
        + c q^2/2, which is the mixed energy there (the pressure equation
        makes the integral of q (J - 1) equal to -c times that of q^2)."""
        H, q = self.fields(x)
        psi = neohooke.strain_energy_density(H, self.mu)
        if self.compliance:
            psi = psi + 0.5 * self.compliance * q * q
        return float(np.sum(psi * self.dV))

    def constraint_energy(self, x: np.ndarray) -> float:
        """integral of q (J - 1) dV; zero at a discrete solution."""
        H, q = self.fields(x)
        return float(np.sum(q * neohooke.volume_change(H) * self.dV))

    def cell_min_jacobian(self, x: np.ndarray) -> np.ndarray:
        """min J over the quadrature points of every cell (E,)."""
        H, _ = self.fields(x)
        return 1.0 + neohooke.volume_change(H).min(axis=1)

    def min_jacobian(self, x: np.ndarray) -> float:
        return float(self.cell_min_jacobian(x).min())

    def nodal_jacobian(self, x: np.ndarray) -> np.ndarray:
        """In-plane det(dx/dX) (E, 6) at the six P2 nodes of every cell.

        The guard in solve_state looks at J at the quadrature points only; a
        P2 cell can fold at a corner while its quadrature points are fine.
        At the nodes J is the in-plane determinant times the hoop stretch
        x_r / X_r, which is positive wherever the cell is not folded, so the
        in-plane factor is the one to watch."""
        if not hasattr(self, "_dphi_nodes"):
            from skfem import Basis, ElementTriP2
            ref = np.array([[0.0, 1.0, 0.0, 0.5, 0.5, 0.0], [0.0, 0.0, 1.0, 0.0, 0.5, 0.5]])
            nb = Basis(self.ub.mesh, ElementTriP2(), quadrature=(ref, np.full(6, 1 / 12)))
            self._dphi_nodes = np.array([b[0].grad for b in nb.basis])  # (6, 2, E, 6)
            self._nodes_dofs = nb.element_dofs
        d = self._dphi_nodes
        ur = x[self._nodes_dofs]                      # (6, E)
        uz = x[self._nodes_dofs + self.n_nodes]
        g = lambda u, i: np.einsum("ae,aeq->eq", u, d[:, i])
        return (1 + g(ur, 0)) * (1 + g(uz, 1)) - g(ur, 1) * g(uz, 0)

    def nodal_volume_ratio(self, x: np.ndarray) -> np.ndarray:
        """J = det(in-plane) x_r / X_r (E, 6) at the P2 nodes of every cell
        (the hoop factor taken as 1 on the axis, where X_r = 0)."""
        Jp = self.nodal_jacobian(x)
        X_r = self.node_coords[0, self._nodes_dofs].T           # (E, 6)
        u_r = x[self._nodes_dofs].T
        off = X_r > 0
        return Jp * np.where(off, 1 + u_r / np.where(off, X_r, 1.0), 1.0)

    def cell_min_nodal_jacobian(self, x: np.ndarray) -> np.ndarray:
        """min over the P2 nodes off the axis of J = det(in-plane) x_r / X_r,
        for every cell (E,)."""
        J = self.nodal_volume_ratio(x)  # builds the nodal basis on first use
        return np.where(self.node_coords[0, self._nodes_dofs].T > 0, J, np.inf).min(axis=1)

    def min_nodal_jacobian(self, x: np.ndarray) -> float:
        return float(self.cell_min_nodal_jacobian(x).min())

    def residual(self, x: np.ndarray) -> np.ndarray:
        H, q = self.fields(x)
        P = neohooke.stress(H, q, self.mu) * self.dV           # (5, E, Q)
        R = self._BgT @ P.ravel()
        g = neohooke.volume_change(H)
        if self.compliance:
            g = g + self.compliance * q
        R -= self._PgT @ (g * self.dV).ravel()
        return R

    def local_tangents(self, x: np.ndarray):
        """Element matrices: K_uu (E, 12, 12) and K_up (E, 12, 3) (K_pp, if
        compressible, does not depend on the state: made in __init__), as
        views of the packed block tangent_values reads (element_block).

        K_uu = integral of B^T A B, A = d2psi/dF2 = mu I - p d2J/dF2
        (neohooke.tangent).  Its mu I part is the constant mu B^T B; of
        d2J/dF2 only six pairs of components are non-zero, and B's rows
        touch u_r or u_z only, so the state enters through three products
        of (6 x Q) blocks per cell instead of the dense 12 x 5Q ones: the
        u_z-u_z block is the constant one alone."""
        block = self.element_block(x)
        E = block.shape[0]
        return block[:, :144].reshape(E, 12, 12), block[:, 144:180].reshape(E, 12, 3)

    def element_block(self, x: np.ndarray) -> np.ndarray:
        """Every cell's K_uu, K_up and K_pu = K_up^T, flattened side by side
        (E, 216): the entries in the order of pattern(), written where they
        are computed rather than packed afterwards (a copy of the whole
        tangent, a fifth of its cost)."""
        H, q = self.fields(x)
        p = (self.mu + q) * self.dV
        # -p d2J/dF2 dV for the pairs (i, j) of components, as in neohooke.tangent
        c03, c12 = -p * (1 + H[4]), p * (1 + H[4])
        c04, c34 = -p * (1 + H[3]), -p * (1 + H[0])
        c14, c24 = p * H[2], p * H[1]
        Gr, Gz, Nr = self._Gr, self._Gz, self._Nr
        E = q.shape[0]
        block = np.empty((E, 216))
        Kuu = block[:, :144].reshape(E, 12, 12)
        Kup = block[:, 144:180].reshape(E, 12, 3)
        Kpu = block[:, 180:].reshape(E, 3, 12)
        # u_r-u_r: the pairs (0, 4) and (1, 4), H_rr and H_rz with the hoop term
        M = np.matmul(self._NrT, c04[..., None] * Gr + c14[..., None] * Gz)
        # u_r-u_z: the pairs (1, 2), (4, 2) with dN/dr of u_z; (0, 3), (4, 3) with dN/dz
        Y = np.concatenate([c12[..., None] * Gz + c24[..., None] * Nr,
                            c03[..., None] * Gr + c34[..., None] * Nr], axis=1)
        Krz = np.matmul(Y.transpose(0, 2, 1), self._grad)
        Kuu[:, :6, :6] = self._K0rr + M + M.transpose(0, 2, 1)
        Kuu[:, :6, 6:] = Krz
        Kuu[:, 6:, :6] = Krz.transpose(0, 2, 1)
        Kuu[:, 6:, 6:] = self._K0zz
        cof = neohooke.cofactor(H)
        dJ = np.concatenate([cof[0][..., None] * Gr + cof[1][..., None] * Gz
                             + cof[4][..., None] * Nr,
                             cof[2][..., None] * Gr + cof[3][..., None] * Gz], axis=2)
        Kup[:] = np.matmul(dJ.transpose(0, 2, 1), self._psi_dV)
        np.negative(Kup, out=Kup)
        Kpu[:] = Kup.transpose(0, 2, 1)
        return block

    def dense_tangents(self, x: np.ndarray):
        """K_uu and K_up as local_tangents gives them, by the dense products
        B^T A B and B^T cof(F) psi with A = neohooke.tangent: the plain form
        the structured kernel is checked and timed against
        (benchmarks/kernels.py)."""
        if not hasattr(self, "_B"):
            E, Q = self.dV.shape
            B = np.zeros((E, Q, 5, 12))
            B[:, :, 0, :6], B[:, :, 1, :6], B[:, :, 4, :6] = self._Gr, self._Gz, self._Nr
            B[:, :, 2, 6:], B[:, :, 3, 6:] = self._Gr, self._Gz
            self._B = B
        H, q = self.fields(x)
        A = neohooke.tangent(H, q, self.mu).transpose(2, 3, 0, 1)  # (E, Q, 5, 5)
        E, Q = q.shape
        AB = np.matmul(A * self.dV[:, :, None, None], self._B)      # (E, Q, 5, 12)
        Bt = self._B.transpose(0, 3, 1, 2).reshape(E, 12, Q * 5)
        Kuu = np.matmul(Bt, AB.reshape(E, Q * 5, 12))
        dJB = np.einsum("ieq,eqia->eqa", neohooke.cofactor(H), self._B)
        return Kuu, -np.matmul(dJB.transpose(0, 2, 1), self._psi_dV)

    def tangent_values(self, x: np.ndarray) -> np.ndarray:
        """Entries of the bulk tangent in the order of pattern()."""
        values = self.element_block(x).ravel()
        if self.compliance:
            values = np.concatenate([values, self._Kpp.ravel()])
        return values

    def pattern(self):
        if not hasattr(self, "_pattern"):
            u, pd = self.u_dofs.T, self.p_dofs.T                  # (E, 12), (E, 3)
            rows = [np.repeat(u, 12, axis=1), np.repeat(u, 3, axis=1), np.repeat(pd, 12, axis=1)]
            cols = [np.tile(u, 12), np.tile(pd, 12), np.tile(u, 3)]
            rows, cols = np.hstack(rows).ravel(), np.hstack(cols).ravel()
            if self.compliance:
                # the p-p block last, so the u-p entries keep their places
                rows = np.concatenate([rows, np.repeat(pd, 3, axis=1).ravel()])
                cols = np.concatenate([cols, np.tile(pd, 3).ravel()])
            self._pattern = (rows, cols)
        return self._pattern
