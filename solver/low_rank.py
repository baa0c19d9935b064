"""A factorisation of the bordered tangent carried across new bonds.

Bonding a node changes the march's bordered tangent A (equilibrium.
_MarchPattern) only in the rows and columns of that node's dofs and of
delta: the node's dofs become identity rows, and its u_z couplings move to
delta's row and column (u_z = -delta + const).  With S those indices (the
new bonded dofs, delta last), O = A[S, :], and P the projection off S, the
new rows satisfy N P = Q O P, Q being the identity of delta's row less the
new u_z rows.  So, at the same state,

    A' = A + E_S G E_S^T A + A E_S G^T E_S^T + E_S H E_S^T,
    G = Q - I,   H = O_S - Q O_S - O_S Q^T + N_S,

a change of rank 2m through E_S and A E_S.  Woodbury's identity then needs
A's factorisation only for Y = A^-1 E_S, m back-substitutions once (A^-1 A
E_S = E_S is free), and one per solve after that, instead of a new
factorisation.  Every solve is refined against A' itself (linalg's
residual check), so the update cannot hand back a wrong answer silently.
"""

from __future__ import annotations

import numpy as np

from .linalg import LinearSolveError, _refined_solve

# How tightly Y = A^-1 E_S is solved.  Its error adds to that of each solve
# through A's factorisation (single precision: about 1e-6), which the
# refinement against A' removes anyway.
COLUMNS_RTOL = 1e-6


class BondUpdate:
    """A' = the bordered tangent A with the dofs `r` (u_r) and `z` (u_z) of
    newly bonded nodes bonded, delta at index `D`: a matrix (A' @ x) and
    solves through A's factorisation.

    `A` is symmetric with a matvec and rows() (linalg.SymmetricUpper);
    `factor.solve(b, rtol)` solves with A (refined against it)."""

    def __init__(self, A, factor, r: np.ndarray, z: np.ndarray, D: int):
        self.A, self.factor = A, factor
        r, z = np.asarray(r, dtype=np.int64), np.asarray(z, dtype=np.int64)
        self.S = S = np.concatenate([r, z, [D]])
        m = S.size
        self.shape = A.shape
        self._O = O = A.rows(S)                           # (m, n): A's rows S
        O_S = O[:, S]
        iz = np.arange(r.size, m - 1)                     # the u_z rows in S
        Q = np.zeros((m, m))
        Q[-1, -1] = 1.0
        Q[-1, iz] = -1.0
        N_S = np.eye(m)                                   # bonded dofs: identity rows
        N_S[-1, -1] = O_S[-1, -1] - 2.0 * O_S[-1, iz].sum() + O_S[np.ix_(iz, iz)].sum()
        self._G = G = Q - np.eye(m)
        self._H = H = O_S - Q @ O_S - O_S @ Q.T + N_S
        E = np.zeros((A.shape[0], m))
        E[S, np.arange(m)] = 1.0
        self._Y = Y = factor.solve(E, COLUMNS_RTOL)       # A^-1 E_S
        M = np.block([[H, G], [G.T, np.zeros((m, m))]])
        K = np.block([[Y[S], np.eye(m)], [np.eye(m), O_S]])  # U^T A^-1 U, U = [E_S, A E_S]
        try:
            self._W = np.linalg.solve(np.eye(2 * m) + M @ K, M)
        except np.linalg.LinAlgError as err:
            raise LinearSolveError(f"singular bond update: {err}") from err
        if not np.all(np.isfinite(self._W)):
            raise LinearSolveError("non-finite bond update")

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        S, w = self.S, self.A @ x
        xS = x[S]
        out = w + self._O.T @ (self._G.T @ xS)
        out[S] += self._G @ w[S] + self._H @ xS
        return out

    def _solve1(self, b: np.ndarray, rtol) -> np.ndarray:
        S, m = self.S, self.S.size
        y = self.factor.solve(b, rtol)
        c = self._W @ np.concatenate([y[S], b[S]], axis=0)
        x = y - self._Y @ c[:m]
        x[S] -= c[m:]
        return x

    def solve(self, b: np.ndarray, rtol=1e-6, refinements: int = 3) -> np.ndarray:
        # the inner solves need only the outer tolerance: the refinement
        # against A' makes up the rest
        return _refined_solve(self, lambda res: self._solve1(res, rtol), b, rtol, refinements)
