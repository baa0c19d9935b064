"""The sparse direct solver behind one small interface.

SuperLU (scipy) factorises the saddle-point tangent; every solve's relative
residual is checked, so a bad pivot cannot hand Newton a wrong step silently.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


class LinearSolveError(RuntimeError):
    pass


def solve(A: sp.spmatrix, b: np.ndarray, rtol: float = 1e-8) -> np.ndarray:
    A = A.tocsc()
    try:
        lu = spla.splu(A, permc_spec="COLAMD", options={"SymmetricMode": False})
    except RuntimeError as err:  # "Factor is exactly singular"
        raise LinearSolveError(f"singular tangent: {err}") from err
    x = lu.solve(b)
    r = A @ x - b
    nb = np.linalg.norm(b)
    if nb > 0 and np.linalg.norm(r) > rtol * nb:
        x += lu.solve(r * -1.0)  # one step of iterative refinement
        r = A @ x - b
        if np.linalg.norm(r) > rtol * nb:
            raise LinearSolveError(
                f"linear solve residual {np.linalg.norm(r) / nb:.1e} > {rtol:.0e}")
    if not np.all(np.isfinite(x)):
        raise LinearSolveError("non-finite solution of the linear system")
    return x
