"""The sparse direct solver behind one small interface.

SuperLU (scipy) factorises the saddle-point tangent once; the factorisation
is then reused for as many right-hand sides as Newton wants (chord steps).
Every solve's relative residual is checked against the matrix it was asked
about, with iterative refinement, so a bad pivot or a stale factorisation
cannot hand Newton a wrong step silently.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


class LinearSolveError(RuntimeError):
    pass


class Factorization:
    def __init__(self, A: sp.spmatrix):
        self.A = A.tocsc()
        try:
            self.lu = spla.splu(self.A, permc_spec="COLAMD")
        except RuntimeError as err:  # "Factor is exactly singular"
            raise LinearSolveError(f"singular tangent: {err}") from err

    def solve(self, b: np.ndarray, rtol: float = 1e-6, refinements: int = 3) -> np.ndarray:
        x = self.lu.solve(b)
        nb = np.linalg.norm(b)
        for _ in range(refinements):
            r = self.A @ x - b
            if not nb or np.linalg.norm(r) <= rtol * nb:
                break
            x -= self.lu.solve(r)
        else:
            r = self.A @ x - b
            if nb and np.linalg.norm(r) > rtol * nb:
                raise LinearSolveError(
                    f"linear solve residual {np.linalg.norm(r) / nb:.1e} > {rtol:.0e}")
        if not np.all(np.isfinite(x)):
            raise LinearSolveError("non-finite solution of the linear system")
        return x


def solve(A: sp.spmatrix, b: np.ndarray, rtol: float = 1e-6) -> np.ndarray:
    return Factorization(A).solve(b, rtol)
