"""Newton's method for one equilibrium state of the gel and the sphere.

Three kinds of state, differing only in the equation that closes the system
for the sphere's displacement delta:

- ``touch``:  a given free surface node lies on the sphere (gap = 0): the
              state of the loading step at which that node makes contact;
- ``load``:   the load on the sphere is prescribed, P = P0 (P0 = 0 is the
              unloaded state of the paper's step 3);
- ``fixed``:  delta is prescribed (points on an unloading curve).

Newton uses the consistent tangent and a backtracking line search on the
residual norm; each linear solve is checked.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .contact import BondedSet, sphere_centre
from .halfspace import HalfSpace
from .linalg import Factorization, LinearSolveError


CHORD_CONTRACTION = 0.2


class ConvergenceError(RuntimeError):
    pass


@dataclass
class State:
    x: np.ndarray
    delta: float
    load: float        # P = dPi/d(delta), mu R^2
    iterations: int
    factorizations: int = 0


def _touch_row(hs: HalfSpace, bonds: BondedSet, x: np.ndarray, delta: float, node: int):
    """Gap of `node` and its gradient with respect to y = (x_free, delta)."""
    pos = hs.positions(x, np.array([node]))[0]
    rel = pos - sphere_centre(delta)
    dist = np.hypot(*rel)
    g = dist - 1.0
    nf = bonds.free.size
    cols, vals = [], []
    for comp, dof in enumerate((node, node + hs.n_nodes)):
        j = np.searchsorted(bonds.free, dof)
        if j < nf and bonds.free[j] == dof:
            cols.append(j)
            vals.append(rel[comp] / dist)
    cols.append(nf)
    vals.append(rel[1] / dist)  # d(x_z - c_z)/d(delta) = +1
    row = sp.csr_matrix((vals, (np.zeros(len(cols), dtype=int), cols)), shape=(1, nf + 1))
    return g, row


def _rhs(hs, bonds, x, delta, mode, node, load):
    """Residual of the closed system and the load P on the sphere."""
    Rr = bonds.Tt @ hs.residual(x)
    P = Rr[-1]
    if mode == "fixed":
        return Rr[:-1], P
    if mode == "load":
        b = Rr.copy()
        b[-1] -= load
        return b, P
    g, _ = _touch_row(hs, bonds, x, delta, node)
    return np.concatenate([Rr[:-1], [g]]), P


def _matrix(hs, bonds, x, delta, mode, node):
    Kr = (bonds.Tt @ hs.tangent(x) @ bonds.T).tocsr()
    if mode == "fixed":
        return Kr[:-1, :-1]
    if mode == "load":
        return Kr
    _, row = _touch_row(hs, bonds, x, delta, node)
    return sp.vstack([Kr[:-1, :], row]).tocsr()


def fixed_contact_tangent(hs: HalfSpace, bonds: BondedSet, state: State):
    """Rate of the equilibrium path at fixed contact: dx/d(delta) (full
    vector) and the contact stiffness k = dP/d(delta), from the bordered
    tangent M = [[K_ff, K_fd], [K_df, K_dd]]: M [v; t] = [0; 1] gives
    dx_f/d(delta) = v/t and k = 1/t (the Schur complement)."""
    M = _matrix(hs, bonds, state.x, state.delta, "load", None)
    rhs = np.zeros(M.shape[0])
    rhs[-1] = 1.0
    try:
        z = Factorization(M).solve(rhs)
    except LinearSolveError as err:
        raise ConvergenceError(f"fixed-contact tangent: {err}") from err
    rate = z / z[-1]
    dx = np.zeros_like(state.x)
    dx[bonds.free] = rate[:-1]
    dx[bonds.nodes + hs.n_nodes] = -1.0
    return dx, 1.0 / z[-1]


def solve_state(hs: HalfSpace, bonds: BondedSet, x0: np.ndarray, delta0: float, *,
                mode: str, node: int | None = None, delta: float | None = None,
                load: float = 0.0, xtol: float = 1e-10, max_iter: int = 40,
                min_jacobian: float = 0.05) -> State:
    """Equilibrium state from the initial guess (x0, delta0).

    Newton with a factorisation that is kept while it contracts the residual
    by at least CHORD_CONTRACTION per step (chord steps cost one residual and
    one back-substitution) and refreshed otherwise; fresh Newton steps get a
    backtracking line search on the residual norm.
    """
    if mode == "fixed":
        delta0 = float(delta)
    y = bonds.restrict(x0, delta0)
    x = bonds.expand(y, x0)
    b, P = _rhs(hs, bonds, x, y[-1], mode, node, load)
    merit = np.linalg.norm(b)
    floor = hs.residual_floor
    fac, fresh, n_fact = None, False, 0
    for it in range(1, max_iter + 1):
        if fac is None:
            try:
                fac = Factorization(_matrix(hs, bonds, x, y[-1], mode, node))
            except LinearSolveError as err:
                raise ConvergenceError(f"{mode} state: {err}") from err
            fresh, n_fact = True, n_fact + 1
        try:
            dy = -fac.solve(b)
        except LinearSolveError as err:
            raise ConvergenceError(f"{mode} state: {err}") from err
        if mode == "fixed":
            dy = np.concatenate([dy, [0.0]])
        # Converged when the step is below xtol, or when the residual is at
        # round-off (pressure dofs of the tiny cells near the axis are
        # determined only to ~1e-9 by a residual of 1e-15).
        small = np.max(np.abs(dy)) <= xtol or merit < floor
        step = 1.0
        for _ in range(8 if fresh else 1):
            y_try = y + step * dy
            x_try = bonds.expand(y_try, x0)
            b_try, P_try = _rhs(hs, bonds, x_try, y_try[-1], mode, node, load)
            merit_try = np.linalg.norm(b_try)
            # Below the floor the residual is round-off (far-field cells are
            # large), so only the increment can tell convergence there.
            if np.isfinite(merit_try) and (small or merit_try < merit or merit_try < floor):
                break
            step *= 0.5
        else:
            if fresh:
                raise ConvergenceError(f"{mode} state: line search failed at iteration {it} "
                                       f"(residual {merit:.2e})")
            fac = None  # a chord step that does not descend: refresh and retry
            continue
        contraction = merit_try / merit if merit > 0 else 0.0
        y, x, b, P, merit = y_try, x_try, b_try, P_try, merit_try
        if small:
            jmin = hs.bulk.min_jacobian(x)
            if jmin < min_jacobian:
                raise ConvergenceError(f"elements nearly inverted (min J = {jmin:.3f})")
            return State(x=x, delta=float(y[-1]), load=float(P), iterations=it,
                         factorizations=n_fact)
        fresh = False
        if contraction > CHORD_CONTRACTION and merit > floor:
            fac = None
    raise ConvergenceError(f"{mode} state: no convergence in {max_iter} Newton iterations "
                           f"(last step {np.max(np.abs(dy)):.1e}, residual {merit:.1e})")
