"""Newton's method for one equilibrium state of the gel and the sphere.

Three kinds of state, differing only in the equation that closes the system
for the sphere's displacement delta:

- ``touch``:  a given free surface node lies on the sphere (gap = 0): the
              state of the loading step at which that node makes contact;
- ``load``:   the load on the sphere is prescribed, P = P0 (P0 = 0 is the
              unloaded state of the paper's step 3);
- ``fixed``:  delta is prescribed (points on an unloading curve).

All three are solved with one factorisation, that of the bordered tangent

    M = [[K_ff, K_fd],
         [K_df, K_dd]]      (y = (x_free, delta); last row: dP),

which is the ``load`` system itself; the other two differ from it in the last
row and are solved through it with one extra back-substitution,
z2 = M^-1 e_delta, computed once per factorisation.  z2 is also the
fixed-contact path tangent: dx_free/d(delta) = z2_f / z2_delta and the contact
stiffness dP/d(delta) = 1 / z2_delta.  A factorisation is kept (chord steps)
while it contracts the residual by CHORD_CONTRACTION per step, so one LU often
serves a state, its tangent, and the first iterations of the next state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import BondedSet, sphere_centre
from .gel import Gel
from .guard import Guard, Inadmissible
from .linalg import Factorization, LinearSolveError, LinearSolver, SymmetricUpper
from .low_rank import BondUpdate

CHORD_CONTRACTION = 0.2
# Relative residuals the linear solves must reach.  A Newton step needs
# little: an error of STEP_RTOL in it only adds that much to the step's
# contraction (a chord step contracts by up to CHORD_CONTRACTION anyway).
# Newton ends on a step below xtol, which an error of STEP_RTOL in that step
# leaves below about xtol.  Predictors (a load-mode solve in rolling.py) are initial
# guesses, loose too.  The path's tangent z2 = M^-1 e_delta gives the
# stiffness and the path rate (loading work, unloading predictor), so it is
# solved tightly.
STEP_RTOL = 1e-2
PATH_RTOL = 1e-6
# A factorisation is carried across at most this many new bonds (a rolled
# edge bonds two nodes): the update has rank 2 (2 k + 1) for k nodes.
MAX_CARRIED_NODES = 2
# ... and only from an iterate whose delta is within this fraction of the
# state's.  The stiffness of the carried factorisation is then within 1.4e-4
# of the state's own (about half the relative difference in delta; loading
# marches at s = 0.1 and 1), which moves the Hermite estimate of the loading
# work, the energy check's, by about 1e-5 of itself (its own error is
# 1e-4 - 1e-3 at large contacts).  Carried: 144 of the 166 bonds of the
# loading march at s = 1, 46 at s = 0.1 (where most touches converge on the
# factorisation they start with, so there is none to carry).
CARRY_DELTA_RTOL = 1e-3


class ConvergenceError(RuntimeError):
    pass


class _MarchPattern:
    """The bordered tangent of every bonded set of a march in one sparsity
    pattern, so that the direct solver's symbolic analysis is done once.

    The unknowns are all dofs that are not fixed, and delta (last).  A bonded
    node's dofs stay in the system as identity rows and columns (zero right-
    hand side, zero solution), and its u_z couplings go to the delta row and
    column (u_z = -delta + const), as in M = T^T K T; the delta row and column
    hold every dof coupled to a surface node that may ever be bonded.  Each
    assembly is then one bincount of the element matrices into this pattern.
    """

    def __init__(self, gel: Gel):
        rb, cb = gel.bulk.pattern()
        rs, cs = gel.surface.pattern()
        self.rows = rows = np.concatenate([rb, rs]).astype(np.int64)
        self.cols = cols = np.concatenate([cb, cs]).astype(np.int64)
        self.n_bulk = rb.size
        self.n_nodes = gel.n_nodes
        fixed = np.zeros(gel.n_dofs, dtype=bool)
        fixed[gel.fixed_dofs] = True
        self.fixed = fixed
        self.dofs = np.nonzero(~fixed)[0]                  # global order, delta last
        g = np.full(gel.n_dofs, -1, dtype=np.int64)
        g[self.dofs] = np.arange(self.dofs.size)
        self.g = g
        n = self.n = self.dofs.size + 1
        D = self.D = n - 1
        surf = np.zeros(gel.n_dofs, dtype=bool)
        surf[gel.surface_nodes] = True
        surf[gel.surface_nodes + gel.n_nodes] = True
        surf &= ~fixed
        surf_z = np.zeros(gel.n_dofs, dtype=bool)
        surf_z[gel.surface_nodes + gel.n_nodes] = True
        surf_z &= ~fixed
        both = ~fixed[rows] & ~fixed[cols]
        gr, gc = g[rows], g[cols]
        zc = both & surf_z[rows]
        diag = np.arange(n, dtype=np.int64)
        keys = np.unique(np.concatenate([
            gr[both] * n + gc[both],
            D * n + gc[zc], gc[zc] * n + D,
            diag * n + diag]))
        self.keys = keys
        self.nnz = keys.size
        self.indices = (keys % n).astype(np.int32)
        row_of = keys // n
        self.indptr = np.searchsorted(row_of, np.arange(n + 1)).astype(np.int32)
        up = np.nonzero(self.indices >= row_of)[0]
        self.upper_take = up
        self.upper_indices = self.indices[up]
        self.upper_indptr = np.searchsorted(row_of[up], np.arange(n + 1)).astype(np.int32)
        self.dummy = self.nnz                              # the bin of dropped entries
        slot_own = np.full(rows.size, self.dummy, dtype=np.int64)
        slot_own[both] = np.searchsorted(keys, gr[both] * n + gc[both])
        self.diag_slot = np.searchsorted(keys, diag * n + diag)
        # the entries that change with the bonded set
        self.S = S = np.nonzero(both & (surf[rows] | surf[cols]))[0]
        # Upper-triangle positions of march-wide slots (-1: below the
        # diagonal, or dropped), and those of every entry as if nothing
        # were bonded: for_bonds recomputes only the entries in S.
        self.up = np.full(self.nnz + 1, -1, dtype=np.int64)
        self.up[up] = np.arange(up.size)
        self.slot_up_own = self.up[slot_own]
        self._rS, self._cS = rows[S], cols[S]
        self._gS = (g[self._rS], g[self._cS])

    def for_bonds(self, bonds: BondedSet) -> dict:
        """Slots and signs of the element entries for one bonded set, in the
        upper triangle (all PARDISO needs; the matrix is symmetric)."""
        nd = self.fixed.size
        bz = np.zeros(nd, dtype=bool)
        bz[bonds.nodes + self.n_nodes] = True
        br = np.zeros(nd, dtype=bool)
        br[bonds.nodes] = True
        bz &= ~self.fixed
        br &= ~self.fixed
        S, up = self.S, self.up
        r, c = self._rS, self._cS
        R = np.where(bz[r], self.D, self._gS[0])
        C = np.where(bz[c], self.D, self._gS[1])
        sS = np.searchsorted(self.keys, R * self.n + C)
        sS[br[r] | br[c]] = self.dummy
        slot_up = self.slot_up_own.copy()
        slot_up[S] = up[sS]
        weight = np.ones(slot_up.size)
        weight[S] = np.where(bz[r] ^ bz[c], -1.0, 1.0)
        nb = self.n_bulk
        take_b = np.nonzero(slot_up[:nb] >= 0)[0]
        take_s = np.nonzero(slot_up[nb:] >= 0)[0]
        bonded = np.nonzero(bz | br)[0]
        return dict(take_b=take_b, slot_b=slot_up[take_b], w_b=weight[take_b],
                    take_s=take_s, slot_s=slot_up[nb + take_s], w_s=weight[nb + take_s],
                    diag=up[self.diag_slot[self.g[bonded]]], pos=self.g[bonds.free])

    def matrix(self, bulk_values: np.ndarray, surface_values: np.ndarray, m: dict):
        """The march-wide bordered tangent, as its upper triangle."""
        import scipy.sparse as sp
        nu = self.upper_take.size
        data = np.bincount(m["slot_b"], weights=bulk_values[m["take_b"]] * m["w_b"],
                           minlength=nu)
        np.add.at(data, m["slot_s"], surface_values[m["take_s"]] * m["w_s"])
        data[m["diag"]] += 1.0
        U = sp.csr_matrix((data, self.upper_indices, self.upper_indptr), shape=(self.n, self.n))
        return SymmetricUpper(U), (self.upper_indptr, self.upper_indices, data)


class _Embedded:
    """A factorisation of the march-wide system, used for one bonded set."""

    def __init__(self, fact, pos: np.ndarray, n: int):
        self.fact, self.pos, self.n = fact, pos, n

    def solve(self, b: np.ndarray, rtol=1e-6) -> np.ndarray:
        g = np.zeros((self.n,) + b.shape[1:])
        g[self.pos] = b[:-1]
        g[-1] = b[-1]
        x = self.fact.solve(g, rtol)
        return np.concatenate([x[self.pos], x[-1:]])


class LinearContext:
    """The linear algebra of one march: the back end (linalg.LinearSolver)
    and, for the fast one, the bordered tangent assembled straight into the
    march-wide pattern (one symbolic analysis per march)."""

    def __init__(self, gel: Gel, backend: str = "auto"):
        self.gel = gel
        self.solver = LinearSolver(backend)
        self._pattern = _MarchPattern(gel) if self.solver.fast else None
        self._maps: tuple | None = None

    def factorize(self, bonds: BondedSet, x: np.ndarray):
        gel = self.gel
        if not self.solver.fast:
            return Factorization((bonds.Tt @ gel.tangent(x) @ bonds.T).tocsr())
        key = (id(bonds), bonds.version)
        if self._maps is None or self._maps[0] != key:
            self._maps = (key, self._pattern.for_bonds(bonds))
        m = self._maps[1]
        M, upper = self._pattern.matrix(gel.bulk.tangent_values(x),
                                        gel.surface_hessian_values(x), m)
        return _Embedded(self.solver.factorize(M, "march", upper), m["pos"], self._pattern.n)


class BorderedLU:
    """LU of the bordered tangent M at one state, for one bonded set.

    z2 = M^-1 e_delta is computed at once on the reference path; on the fast
    path it waits for the first Newton step that needs it and is then solved
    together with it (two right-hand sides, one pass over the factor)."""

    def __init__(self, gel: Gel, bonds: BondedSet, x: np.ndarray,
                 linear: LinearContext | None = None):
        self._hold(bonds, fresh=True, delta=np.nan)
        try:
            if linear is None:
                self.lu = Factorization((bonds.Tt @ gel.tangent(x) @ bonds.T).tocsr())
            else:
                self.lu = linear.factorize(bonds, x)
            if linear is None or not linear.solver.fast:
                self._z2 = self.lu.solve(self._e(), PATH_RTOL)
        except LinearSolveError as err:
            raise ConvergenceError(f"tangent: {err}") from err

    def _hold(self, bonds: BondedSet, *, fresh: bool, delta: float) -> None:
        """What a factorisation records besides itself: the bonded set it is
        for, whether it is its own (fresh) or carried across a bond, and the
        depth of the state it was made at (NaN where not known)."""
        self.bonds = bonds
        self.version = bonds.version
        self.n_bonded = bonds.nodes.size
        self.delta = delta
        self.fresh = fresh
        self._z2 = None

    def carried(self, linear: LinearContext | None) -> "BorderedLU | None":
        """This factorisation carried to its bonded set's newly bonded
        nodes (bonded since it was made, the state unchanged), by a
        low-rank update (low_rank.BondUpdate) instead of a new
        factorisation; None where that does not apply (the reference back
        end, nothing or too much bonded since, a carried one already)."""
        bonds = self.bonds
        new = bonds.nodes[self.n_bonded:]
        if (linear is None or not linear.solver.fast or not self.fresh
                or not isinstance(self.lu, _Embedded) or not 0 < new.size <= MAX_CARRIED_NODES
                or not hasattr(self.lu.fact, "A") or not hasattr(self.lu.fact.A, "rows")):
            return None  # (a matrix PARDISO gave up on is SuperLU's, held whole)
        pattern = linear._pattern
        g = pattern.g
        r, z = g[new], g[new + pattern.n_nodes]
        try:
            update = BondUpdate(self.lu.fact.A, self.lu.fact, r[r >= 0], z[z >= 0], pattern.D)
        except LinearSolveError:
            return None
        lu = object.__new__(BorderedLU)  # not factorised: __init__ would
        lu._hold(bonds, fresh=False, delta=self.delta)
        lu.lu = _Embedded(update, g[bonds.free], pattern.n)
        return lu

    def _e(self) -> np.ndarray:
        e = np.zeros(self.bonds.n_unknowns)
        e[-1] = 1.0
        return e

    @property
    def z2(self) -> np.ndarray:
        if self._z2 is None:
            try:
                self._z2 = self.lu.solve(self._e(), PATH_RTOL)
            except LinearSolveError as err:
                raise ConvergenceError(f"tangent: {err}") from err
        return self._z2

    @property
    def stiffness(self) -> float:
        """dP/d(delta) at fixed contact."""
        return 1.0 / self.z2[-1]

    def path_rate(self, n_dofs: int, n_nodes: int) -> np.ndarray:
        """dx/d(delta) at fixed contact, as a full state vector."""
        bonds = self.bonds
        dx = np.zeros(n_dofs)
        dx[bonds.free] = self.z2[:-1] / self.z2[-1]
        dx[bonds.nodes + n_nodes] = -1.0
        return dx

    def solve(self, mode: str, b: np.ndarray, gap_row=None) -> np.ndarray:
        """Newton step: the solution of the mode's linearised system for the
        residual b (returned with the delta component, zero for 'fixed')."""
        try:
            if mode == "load":
                return self.lu.solve(b, STEP_RTOL)
            rhs = np.concatenate([b[:-1], [0.0]]) if mode == "touch" \
                else np.concatenate([b, [0.0]])
            if self._z2 is None:
                z = self.lu.solve(np.column_stack([rhs, self._e()]), [STEP_RTOL, PATH_RTOL])
                z1, self._z2 = z[:, 0].copy(), z[:, 1].copy()
            else:
                z1 = self.lu.solve(rhs, STEP_RTOL)
        except LinearSolveError as err:
            raise ConvergenceError(f"{mode} state: {err}") from err
        if mode == "fixed":
            alpha = -z1[-1] / self.z2[-1]
        else:  # touch: last equation is gap_row . z = b_last
            alpha = (b[-1] - gap_row @ z1) / (gap_row @ self.z2)
        return z1 + alpha * self.z2


@dataclass
class State:
    x: np.ndarray
    delta: float
    load: float        # P = dPi/d(delta), mu R^2
    iterations: int
    factorizations: int = 0
    lu: BorderedLU | None = None  # the last factorisation used (maybe of an earlier iterate)
    residual: np.ndarray | None = None  # the gel's residual R(x) (its reactions), if computed


def gap_and_gradient(gel: Gel, bonds: BondedSet, x: np.ndarray, delta: float, node: int):
    """Gap of `node` and its gradient with respect to y = (x_free, delta)."""
    pos = gel.positions(x, np.array([node]))[0]
    rel = pos - sphere_centre(delta)
    dist = np.hypot(*rel)
    row = np.zeros(bonds.n_unknowns)
    for comp, dof in enumerate((node, node + gel.n_nodes)):
        j = np.searchsorted(bonds.free, dof)
        if j < bonds.free.size and bonds.free[j] == dof:
            row[j] = rel[comp] / dist
    row[-1] = rel[1] / dist  # d(x_z - c_z)/d(delta) = +1
    return dist - 1.0, row


def _rhs(gel, bonds, x, delta, mode, node, load):
    """Residual of the closed system, the load P, (touch) the gap row, and
    the gel's own residual R(x) it came from."""
    R = gel.residual(x)
    Rr = bonds.Tt @ R
    P = Rr[-1]
    if mode == "fixed":
        return Rr[:-1], P, None, R
    if mode == "load":
        b = Rr.copy()
        b[-1] -= load
        return b, P, None, R
    g, row = gap_and_gradient(gel, bonds, x, delta, node)
    return np.concatenate([Rr[:-1], [g]]), P, row, R


def solve_state(gel: Gel, bonds: BondedSet, x0: np.ndarray, delta0: float, *,
                mode: str, node: int | None = None, delta: float | None = None,
                load: float = 0.0, lu: BorderedLU | None = None, xtol: float = 1e-10,
                max_iter: int = 40, linear: LinearContext | None = None,
                guard: Guard | None = None) -> State:
    """Equilibrium state from the initial guess (x0, delta0).

    The converged state must pass `guard` (guard.Guard; None: J >= 0.05 at
    every quadrature point).

    `lu`, a factorisation for the same bonded set at a nearby state, is used
    for the first (chord) steps.  A factorisation is refreshed when it stops
    contracting the residual; fresh Newton steps get a backtracking line
    search on the residual norm.
    """
    if mode == "fixed":
        delta0 = float(delta)
    if lu is not None and (lu.bonds is not bonds or lu.version != bonds.version):
        lu = None
    y = bonds.restrict(x0, delta0)
    x = bonds.expand(y, x0)
    b, P, row, R = _rhs(gel, bonds, x, y[-1], mode, node, load)
    merit = np.linalg.norm(b)
    floor = gel.residual_floor
    fresh, n_fact = False, 0
    for it in range(1, max_iter + 1):
        if lu is None:
            lu = BorderedLU(gel, bonds, x, linear)
            lu.delta = float(y[-1])
            fresh, n_fact = True, n_fact + 1
        try:
            dy = -lu.solve(mode, b, row)
        except ConvergenceError:
            if fresh:
                raise
            lu = None  # a kept (or carried) factorisation that does not solve: refresh
            continue
        # Converged when the step is below xtol, or when the residual is at
        # round-off (pressure dofs of the tiny cells near the axis are
        # determined only to ~1e-9 by a residual of 1e-15).
        small = np.max(np.abs(dy)) <= xtol or merit < floor
        step = 1.0
        for _ in range(8 if fresh else 1):
            y_try = y + step * dy
            x_try = bonds.expand(y_try, x0)
            b_try, P_try, row_try, R_try = _rhs(gel, bonds, x_try, y_try[-1], mode, node, load)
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
            lu = None  # a chord step that does not descend: refresh and retry
            continue
        contraction = merit_try / merit if merit > 0 else 0.0
        y, x, b, P, row, R, merit = y_try, x_try, b_try, P_try, row_try, R_try, merit_try
        if small:
            try:
                (guard or Guard(gel.bulk, gel.surface_nodes)).check(x, bonds.nodes)
            except Inadmissible as err:
                raise ConvergenceError(str(err)) from None
            return State(x=x, delta=float(y[-1]), load=float(P), iterations=it,
                         factorizations=n_fact, lu=lu, residual=R)
        fresh = False
        if contraction > CHORD_CONTRACTION and merit > floor:
            lu = None
    raise ConvergenceError(f"{mode} state: no convergence in {max_iter} Newton iterations "
                           f"(last step {np.max(np.abs(dy)):.1e}, residual {merit:.1e})")


def fixed_contact_tangent(gel: Gel, bonds: BondedSet, state: State,
                          linear: LinearContext | None = None, carry: BorderedLU | None = None):
    """dx/d(delta) at fixed contact, the stiffness dP/d(delta) and the
    factorisation they came from (at this state, for this bonded set).

    `carry`, a factorisation for this bonded set before its latest bonds
    made on the way to this state (within the Newton solve that reached
    it), is carried across those bonds where it can be (BorderedLU.carried)
    instead of factorising afresh, if it was made where delta was within
    CARRY_DELTA_RTOL of this state's: the rate and stiffness are then the
    tangent's at that iterate."""
    lu = tangent_at(gel, bonds, state, linear, carry)
    try:
        return lu.path_rate(gel.n_dofs, gel.n_nodes), lu.stiffness, lu
    except ConvergenceError:
        if lu.fresh:
            raise
    # the carried factorisation's solve did not refine: factorise after all
    lu = tangent_at(gel, bonds, state, linear)
    return lu.path_rate(gel.n_dofs, gel.n_nodes), lu.stiffness, lu


def tangent_at(gel: Gel, bonds: BondedSet, state: State, linear: LinearContext | None = None,
               carry: BorderedLU | None = None) -> BorderedLU:
    """The factorisation of the bordered tangent at `state` for `bonds`:
    `carry` carried across the bonds made since it (BorderedLU.carried) if
    it was made where delta was within CARRY_DELTA_RTOL of the state's,
    else a new one."""
    if (carry is not None and carry.bonds is bonds
            and abs(state.delta - carry.delta) <= CARRY_DELTA_RTOL * abs(state.delta)):
        lu = carry.carried(linear)
        if lu is not None:
            return lu
    lu = BorderedLU(gel, bonds, state.x, linear)
    lu.delta = state.delta
    return lu
