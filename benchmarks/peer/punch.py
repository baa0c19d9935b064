"""Peer benchmark: a flat punch on an incompressible neo-Hookean
block, solved by contactst's kernels and by NGSolve side by side, one core.

    OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 python benchmarks/peer/punch.py \
        [--n 50] [--grading 1.05] [--repeat 5] [--out benchmarks/peer/punch-result.json]

Needs the optional extras `fast` (MKL PARDISO) and `bench` (NGSolve):
``pip install -e '.[test,fast,bench]'``.

The problem (both codes, the same mesh, the same quadrature, the same Newton)
------------------------------------------------------------------------------
- Domain: the axisymmetric (r, z) block [0, 1] x [-1, 0]; the solid is the
  body of revolution about r = 0, measure dV = 2 pi r dr dz (reference
  configuration, total Lagrangian).
- Mesh: n x n quadrilaterals (default n = 50), each split into two triangles
  (skfem.MeshTri.init_tensor).  The r lines are graded geometrically towards
  the punch edge r = a_p = 0.5 from both sides (n/2 cells on [0, a_p] and n/2
  on [a_p, 1], neighbouring cells in the ratio `--grading`, default 1.05, the
  smallest at r = a_p); the z lines are graded geometrically towards the top
  surface z = 0 (n cells, same ratio, the smallest at z = 0).  n = 50 gives
  2 n^2 = 5,000 triangles, 2,601 vertices, 10,201 P2 nodes and
  2 x 10,201 + 2,601 = 23,003 unknowns in all (22,600 after the 403 Dirichlet
  dofs are removed).  (A graded 30 x 30 mesh gives only
  8,403 unknowns; the cell count is chosen for about 23k unknowns: `--n 30`
  runs the 30 x 30 mesh.)
- Material: incompressible neo-Hookean, mixed (Taylor-Hood P2 displacement
  u = (u_r, u_z), P1 pressure),

      W(F, p) = mu/2 (I1 - 3) - p (J - 1),   mu = 1,

  F = I + H with the 2D gradient of (u_r, u_z) in (r, z) and the hoop stretch
  F_tt = 1 + u_r / r; I1 = tr F^T F (with F_tt^2), J = det F.  The
  reference state u = 0 is stress-free only with p = mu, so both codes use the
  unknown q = p - mu (contactst's kernels, solver/neohooke.py, are written in
  q; the NGSolve energy is written as mu/2 (I1 - 3) - (mu + q)(J - 1)); the
  initial state is u = 0, q = 0 in both.
- Boundary conditions: u_r = 0 on the axis r = 0; u = 0 on the bottom
  z = -1; the outer side r = 1 is traction-free; the top z = 0 is
  traction-free for r > a_p; a rigid flat punch of radius a_p, bonded (no
  slip), is pressed in by delta = 0.05: u_r = 0 and u_z = -0.05 at every P2
  node of the top with r <= a_p (the vertex at r = a_p included).  No surface
  tension.  The Dirichlet dofs are condensed out in both codes.
- Quadrature: the 6-point, degree-4 Dunavant rule that contactst's Bulk uses
  (scikit-fem intorder 4), passed to NGSolve as its integration rule, so the
  two codes assemble the same discrete equations.  (NGSolve's default
  rule for this form turns out to be the same 6 points: with
  `--ngsolve-default-rule` the forces agree to 5e-15 as well; a 12-point
  degree-6 rule moves the force by 3e-7 relative.)
- Newton, identical in both: from the reference state; the first step carries
  the whole Dirichlet increment (K_ff du_f = -(R_f + K_fd du_d)), so no
  element is distorted before the first solve; a full Newton step every
  iteration (one tangent, one residual, one numeric factorisation, one solve,
  no line search); stop after the step whose Newton decrement |R_f . du_f|
  (basis-independent, so the same criterion for contactst's nodal P2 basis
  and NGSolve's hierarchical one) is below 1e-24 (`--tol`; the first step's
  decrement is of order 1, the one before the last ~1e-17).
- Punch force: P = -(sum of the residual's u_z components at the punch dofs)
  = the reaction, i.e. the force the punch applies (positive in
  compression), in units of mu L^2 (L = 1, the block's height), the 2 pi
  of the measure included.  Both codes must give the same P to ~1e-6
  relative: that is the check that they solve the same problem.

What is timed (seconds, wall clock, `--repeat` repetitions, median; contactst
and NGSolve interleaved in the same loop so that both see the same load on
the shared machine): tangent assembly (contactst: Bulk.tangent_values and
the scatter into the condensed upper-triangle CSR; NGSolve:
BilinearForm.AssembleLinearization), residual (Bulk.residual; BilinearForm.
Apply), numeric factorisation (contactst: linalg.LinearSolver.factorize with
the symbolic analysis reused, the factor in single precision; the same in
double precision, `pardiso-double`, is timed in the same rounds; NGSolve: the pardiso inverse's Update(), which
also reuses its analysis), solve (contactst: the factorisation's solve with
the residual check and refinement of linalg, to a relative residual of
SOLVE_RTOL; NGSolve: inverse * vector), and
whole Newton solves from the reference state (total and per iteration,
the median of the runs; the best run's per-iteration time is printed too,
as the figure least disturbed by the other core's load).
The pieces are timed at the converged state.  The one-off set-up (element
data, sparsity patterns, the symbolic analysis) is reported but not in the
Newton times, for either code.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

for _v in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
from skfem import MeshTri  # noqa: E402
from skfem.quadrature import get_quadrature  # noqa: E402
from skfem.refdom import RefTri  # noqa: E402

from contactst.solver import linalg  # noqa: E402
from contactst.solver.assembly import Pattern  # noqa: E402
from contactst.solver.bulk import QUADRATURE_ORDER, Bulk  # noqa: E402

MU = 1.0
A_PUNCH = 0.5
DEPTH = 0.05
TOL = 1e-24
MAX_IT = 30
SOLVE_RTOL = 1e-10  # relative residual of contactst's solves (refined in double)


# -- the mesh -------------------------------------------------------------------

def geometric(length: float, n: int, q: float) -> np.ndarray:
    """n cells on [0, length], ratio q between neighbours, the smallest at 0."""
    h = q ** np.arange(n)
    return np.concatenate([[0.0], np.cumsum(h) / h.sum() * length])


def punch_mesh(n: int = 50, q: float = 1.05, a: float = A_PUNCH) -> MeshTri:
    """The graded n x n block [0, 1] x [-1, 0], quads split into triangles."""
    nl = n // 2
    left = a - geometric(a, nl, q)[::-1]            # [0, a], fine at a
    right = a + geometric(1.0 - a, n - nl, q)       # [a, 1], fine at a
    r = np.concatenate([left, right[1:]])
    z = -geometric(1.0, n, q)[::-1]                 # [-1, 0], fine at 0
    r[0], r[nl], r[-1], z[0], z[-1] = 0.0, a, 1.0, -1.0, 0.0
    m = MeshTri.init_tensor(r, z)
    # counter-clockwise triangles (netgen wants them so)
    p, t = m.p, m.t.copy()
    d = ((p[0, t[1]] - p[0, t[0]]) * (p[1, t[2]] - p[1, t[0]])
         - (p[0, t[2]] - p[0, t[0]]) * (p[1, t[1]] - p[1, t[0]]))
    t[[1, 2]] = np.where(d < 0, t[[2, 1]], t[[1, 2]])
    return MeshTri(p, t)


def boundary_segments(mesh: MeshTri, a: float = A_PUNCH) -> dict[str, np.ndarray]:
    """Boundary edges (k, 2) by name: axis, bottom, outer, punch, top."""
    f = mesh.facets[:, mesh.boundary_facets()]
    mid = mesh.p[:, f].mean(axis=1)
    eps = 1e-12
    names = {
        "axis": np.abs(mid[0]) < eps,
        "outer": np.abs(mid[0] - 1.0) < eps,
        "bottom": np.abs(mid[1] + 1.0) < eps,
        "punch": (np.abs(mid[1]) < eps) & (mid[0] < a),
        "top": (np.abs(mid[1]) < eps) & (mid[0] > a),
    }
    assert sum(v.sum() for v in names.values()) == f.shape[1]
    return {k: f[:, v].T.copy() for k, v in names.items()}


# -- contactst -----------------------------------------------------------------

class ContactstPunch:
    """The punch problem on contactst's kernels: Bulk (residual, element
    tangents, pattern), Pattern (CSR slots computed once), linalg (PARDISO
    LDL^T with the symbolic analysis reused, residual-checked solves, SuperLU
    fallback).  Dirichlet dofs are condensed out as in equilibrium.py's
    _MarchPattern: only the free rows and columns, upper triangle, every
    diagonal entry present."""

    def __init__(self, mesh: MeshTri, a: float = A_PUNCH, depth: float = DEPTH,
                 backend: str = "pardiso"):
        # 'pardiso': the factor in single precision, solves refined in double
        self.name = "contactst" if backend == "pardiso" else f"contactst ({backend})"
        t0 = time.perf_counter()
        self.bulk = b = Bulk(mesh, mu=MU)
        N = b.n_nodes
        X = b.node_coords
        eps = 1e-12
        axis = np.abs(X[0]) < eps
        bottom = np.abs(X[1] + 1.0) < eps
        punch = (np.abs(X[1]) < eps) & (X[0] <= a + eps)
        fixed = np.zeros(b.n_dofs, dtype=bool)
        fixed[:N] = axis | bottom | punch
        fixed[N:2 * N] = bottom | punch
        self.fixed = fixed
        self.free = np.nonzero(~fixed)[0]
        self.punch_z = N + np.nonzero(punch)[0]
        self.x_dirichlet = np.zeros(b.n_dofs)
        self.x_dirichlet[self.punch_z] = -depth
        nf = self.free.size
        g = np.full(b.n_dofs, -1, dtype=np.int64)
        g[self.free] = np.arange(nf)
        rows, cols = b.pattern()
        gr, gc = g[rows], g[cols]
        keep = (gr >= 0) & (gc >= 0) & (gr <= gc)       # free-free, upper triangle
        self.take = np.nonzero(keep)[0]
        diag = np.arange(nf)
        self.pattern = Pattern(np.concatenate([gr[self.take], diag]),
                               np.concatenate([gc[self.take], diag]), nf)
        self._zeros = np.zeros(nf)
        # free rows x fixed columns, for K_fd du_d in the first step
        fd = (gr >= 0) & (gc < 0)
        self.take_fd, self.row_fd, self.col_fd = np.nonzero(fd)[0], gr[fd], cols[fd]
        self.solver = linalg.LinearSolver(backend)
        self.n_total, self.n_free = b.n_dofs, nf
        self.nnz_upper = self.pattern.nnz
        self.setup_s = time.perf_counter() - t0
        self.fact = None

    # the pieces
    def tangent(self, x: np.ndarray):
        vals = self.bulk.tangent_values(x)
        U = self.pattern.csr(np.concatenate([vals[self.take], self._zeros]))
        self._vals = vals
        return U

    def residual(self, x: np.ndarray) -> np.ndarray:
        return self.bulk.residual(x)

    def factorize(self, U):
        self.fact = None  # frees its PARDISO slot
        self.fact = self.solver.factorize(linalg.SymmetricUpper(U), "punch",
                                          (U.indptr, U.indices, U.data))
        return self.fact

    def solve(self, b: np.ndarray) -> np.ndarray:
        # as accurate as NGSolve's double-precision solve, so that both
        # codes take the same Newton steps
        return self.fact.solve(b, rtol=SOLVE_RTOL)

    def force(self, R: np.ndarray) -> float:
        return -float(R[self.punch_z].sum())

    # Newton
    def newton(self, tol: float = TOL, max_it: int = MAX_IT) -> dict:
        t0 = time.perf_counter()
        x = np.zeros(self.n_total)
        dud = self.x_dirichlet - x                      # the Dirichlet increment
        R = self.residual(x)
        decrements = []
        for it in range(1, max_it + 1):
            U = self.tangent(x)
            rhs = -R[self.free]
            if it == 1:
                rhs -= np.bincount(self.row_fd, weights=self._vals[self.take_fd] * dud[self.col_fd],
                                   minlength=self.n_free)
            self.factorize(U)
            du = self.solve(rhs)
            dec = abs(float(rhs @ du))
            decrements.append(dec)
            x[self.free] += du
            if it == 1:
                x += dud
            R = self.residual(x)
            if dec < tol:
                break
        else:
            raise RuntimeError(f"contactst Newton: no convergence in {max_it} iterations")
        wall = time.perf_counter() - t0
        self.x = x
        return dict(iterations=it, newton_s=wall, force=self.force(R),
                    decrements=decrements, residual_inf=float(np.abs(R[self.free]).max()),
                    min_J=self.bulk.min_jacobian(x))

    def time_pieces(self) -> dict:
        x = self.x
        out = {}
        t = time.perf_counter(); U = self.tangent(x); out["tangent"] = time.perf_counter() - t
        t = time.perf_counter(); R = self.residual(x); out["residual"] = time.perf_counter() - t
        t = time.perf_counter(); self.factorize(U); out["factorisation"] = time.perf_counter() - t
        b = -R[self.free]
        b[0] += 1e-3  # a non-trivial right-hand side
        t = time.perf_counter(); self.solve(b); out["solve"] = time.perf_counter() - t
        return out

    def info(self) -> dict:
        return dict(unknowns_total=int(self.n_total), unknowns_free=int(self.n_free),
                    nonzeros_factorised_upper=int(self.nnz_upper),
                    nonzeros_factorised_full=int(2 * self.nnz_upper - self.n_free),
                    nonzeros_full_matrix_all_dofs=int(Pattern(*self.bulk.pattern(), self.n_total).nnz),
                    setup_s=self.setup_s, linear_solver=self.solver.backend,
                    symbolic_analyses=int(self.solver.analyses),
                    pardiso_fallbacks=int(self.solver.fallbacks))


# -- NGSolve -------------------------------------------------------------------

class NGSolvePunch:
    """The same problem in NGSolve: the mesh imported vertex by vertex and
    triangle by triangle, H1 order 2 for u_r and u_z, H1 order 1 for q, the
    energy as a Variation of the axisymmetric mixed neo-Hookean energy,
    Dirichlet dofs condensed by FreeDofs, MKL PARDISO through NGSolve's
    own inverse (symmetric indefinite, analysis reused by Update()), one
    thread."""

    name = "NGSolve"

    def __init__(self, mesh: MeshTri, a: float = A_PUNCH, depth: float = DEPTH,
                 inverse: str = "pardiso", compile_mode: str = "real",
                 default_rule: bool = False, matrix: str = "symmetric-storage"):
        import ngsolve as ngs
        import netgen.meshing as nm
        self.ngs = ngs
        ngs.SetNumThreads(1)
        t0 = time.perf_counter()
        m = nm.Mesh(dim=2)
        m.AddPoints(np.ascontiguousarray(mesh.p.T))
        dom = m.AddRegion("block", dim=2)
        m.AddElements(dim=2, index=dom, data=np.ascontiguousarray(mesh.t.T, dtype=np.int32), base=0)
        for name, seg in boundary_segments(mesh, a).items():
            idx = m.AddRegion(name, dim=1)
            m.AddElements(dim=1, index=idx, data=np.ascontiguousarray(seg, dtype=np.int32), base=0)
        self.mesh = M = ngs.Mesh(m)
        assert M.nv == mesh.p.shape[1] and M.ne == mesh.t.shape[1]
        Vr = ngs.H1(M, order=2, dirichlet="axis|bottom|punch")
        Vz = ngs.H1(M, order=2, dirichlet="bottom|punch")
        Q = ngs.H1(M, order=1)
        self.fes = fes = Vr * Vz * Q
        (ur, uz, q) = fes.TrialFunction()
        r = ngs.x
        Gr, Gz = ngs.grad(ur), ngs.grad(uz)
        F00, F01, F10, F11 = 1 + Gr[0], Gr[1], Gz[0], 1 + Gz[1]
        Ftt = 1 + ur / r
        I1 = F00 ** 2 + F01 ** 2 + F10 ** 2 + F11 ** 2 + Ftt ** 2
        J = (F00 * F11 - F01 * F10) * Ftt
        W = (MU / 2 * (I1 - 3) - (MU + q) * (J - 1)) * (2 * np.pi * r)
        self.compile_mode = compile_mode
        if compile_mode == "real":
            W = W.Compile(realcompile=True, wait=True)
        elif compile_mode == "tree":
            W = W.Compile()
        if default_rule:
            dX = ngs.dx
            self.rule = "NGSolve default"
        else:
            pts, wts = get_quadrature(RefTri, QUADRATURE_ORDER)
            ir = ngs.IntegrationRule([tuple(p) for p in pts.T], list(wts))
            dX = ngs.dx(intrules={ngs.TRIG: ir})
            self.rule = f"scikit-fem's degree-{QUADRATURE_ORDER} rule ({wts.size} points)"
        self.matrix = matrix
        self.a = ngs.BilinearForm(fes, symmetric=True,
                                  symmetric_storage=(matrix == "symmetric-storage"))
        self.a += ngs.Variation(W * dX)
        self.gfu = ngs.GridFunction(fes)
        self.res = self.gfu.vec.CreateVector()
        self.du = self.gfu.vec.CreateVector()
        self.tmp = self.gfu.vec.CreateVector()
        # the punch's u_z vertex dofs (hierarchical basis: the edge dofs of a
        # constant are zero), as a 0/1 vector
        e = ngs.GridFunction(fes)
        e.components[1].Set(1.0, definedon=M.Boundaries("punch"))
        self.e_punch = e.vec.CreateVector()
        self.e_punch.data = e.vec
        self.depth = depth
        self.inverse_type = inverse
        self.freedofs = fes.FreeDofs()
        self.n_total = fes.ndof
        self.n_free = int(sum(self.freedofs))
        self.a.AssembleLinearization(self.gfu.vec)
        if matrix == "symmetric-flag":
            from pyngcore import Flags
            self.a.mat.inverse_flags = Flags({"symmetric": True})
        self.nnz_stored = int(self.a.mat.nze)
        self.inv = None
        t = time.perf_counter()
        self._new_inverse()
        self.analysis_s = time.perf_counter() - t
        self.setup_s = time.perf_counter() - t0

    def _new_inverse(self):
        self.inv = self.a.mat.Inverse(self.freedofs, inverse=self.inverse_type)

    def tangent(self, x=None):
        self.a.AssembleLinearization(self.gfu.vec)

    def residual(self, x=None):
        self.a.Apply(self.gfu.vec, self.res)

    def factorize(self, U=None):
        self.inv.Update()

    def solve(self, b):
        self.du.data = self.inv * b

    def force(self) -> float:
        return -self.ngs.InnerProduct(self.res, self.e_punch)

    def newton(self, tol: float = TOL, max_it: int = MAX_IT) -> dict:
        ngs = self.ngs
        t0 = time.perf_counter()
        u = self.gfu.vec
        u[:] = 0.0
        self.residual()
        decrements = []
        for it in range(1, max_it + 1):
            self.tangent()
            if it == 1:  # the Dirichlet increment: rhs = -(R + K du_d)
                self.tmp.data = (-self.depth) * self.e_punch
                self.res.data += self.a.mat * self.tmp
            self.res.data *= -1.0
            self.factorize()
            self.solve(self.res)
            dec = abs(ngs.InnerProduct(self.du, self.res))
            decrements.append(dec)
            u.data += self.du
            if it == 1:
                u.data += self.tmp
            self.residual()
            if dec < tol:
                break
        else:
            raise RuntimeError(f"NGSolve Newton: no convergence in {max_it} iterations")
        wall = time.perf_counter() - t0
        r = self.res.FV().NumPy()
        fd = np.array(list(self.freedofs), dtype=bool)
        return dict(iterations=it, newton_s=wall, force=self.force(), decrements=decrements,
                    residual_inf_hierarchical_basis=float(np.abs(r[fd]).max()))

    def time_pieces(self) -> dict:
        out = {}
        t = time.perf_counter(); self.tangent(); out["tangent"] = time.perf_counter() - t
        t = time.perf_counter(); self.residual(); out["residual"] = time.perf_counter() - t
        t = time.perf_counter(); self.factorize(); out["factorisation"] = time.perf_counter() - t
        self.tmp.data = -1.0 * self.res
        self.tmp.FV().NumPy()[self._first_free()] += 1e-3
        t = time.perf_counter(); self.solve(self.tmp); out["solve"] = time.perf_counter() - t
        return out

    def _first_free(self):
        if not hasattr(self, "_ff"):
            self._ff = next(i for i, f in enumerate(self.freedofs) if f)
        return self._ff

    def info(self) -> dict:
        inv = self.inv
        return dict(unknowns_total=int(self.n_total), unknowns_free=int(self.n_free),
                    nonzeros_stored_matrix_all_dofs=self.nnz_stored,
                    matrix_storage="symmetric (lower triangle)"
                    if isinstance(self.a.mat, self.ngs.la.SparseMatrixSymmetricd) else "full",
                    setup_s=self.setup_s, symbolic_analysis_and_first_factor_s=self.analysis_s,
                    linear_solver=f"{self.inverse_type} ({type(inv).__module__}.{type(inv).__name__})",
                    pardiso_mtype=int(inv._matrixtype[0]) if hasattr(inv, "_matrixtype") else None,
                    pardiso_iparm=[int(inv._params[i]) for i in range(64)]
                    if hasattr(inv, "_params") else None,
                    energy_compile=self.compile_mode, matrix_option=self.matrix, quadrature=self.rule)


# -- the run -------------------------------------------------------------------

def median(xs):
    return float(statistics.median(xs))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=50, help="cells per side (default 50: 23,003 unknowns)")
    ap.add_argument("--grading", type=float, default=1.05)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--tol", type=float, default=TOL)
    ap.add_argument("--ngsolve-inverse", default="pardiso",
                    help="pardiso (default), sparsecholesky, or umfpack (which fails on the "
                         "symmetric storage: use it with --ngsolve-matrix unsymmetric)")
    ap.add_argument("--ngsolve-compile", default="real", choices=("real", "tree", "none"),
                    help="the energy's CoefficientFunction: compiled to C++ (default), "
                         "flattened, or as written")
    ap.add_argument("--ngsolve-matrix", default="symmetric-storage",
                    choices=("symmetric-storage", "symmetric-flag", "unsymmetric"),
                    help="lower triangle stored and PARDISO's symmetric indefinite LDL^T "
                         "(default), full storage flagged symmetric, or full storage and "
                         "PARDISO's unsymmetric LU (NGSolve's default for a full matrix)")
    ap.add_argument("--ngsolve-default-rule", action="store_true",
                    help="NGSolve's own quadrature instead of scikit-fem's rule")
    ap.add_argument("--profile", action="store_true",
                    help="also: cProfile of contactst's Newton solves and a breakdown of its "
                         "tangent assembly (stored under 'contactst_profile')")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()

    import ngsolve
    load_before = os.getloadavg()
    mesh = punch_mesh(args.n, args.grading)
    cst = ContactstPunch(mesh)
    ngs = NGSolvePunch(mesh, inverse=args.ngsolve_inverse, compile_mode=args.ngsolve_compile,
                       default_rule=args.ngsolve_default_rule, matrix=args.ngsolve_matrix)
    # the factor kept in double precision, timed in the same rounds
    cst_double = ContactstPunch(mesh, backend="pardiso-double")
    codes = (cst, ngs, cst_double)

    # warm-up solve (and the reference answer of each code)
    first = {c.name: c.newton(args.tol) for c in codes}
    # interleaved timings: Newton solves, then the pieces at the converged state
    newton = {c.name: [] for c in codes}
    pieces = {c.name: {k: [] for k in ("tangent", "residual", "factorisation", "solve")} for c in codes}
    loads = []
    for rep in range(args.repeat):
        for c in (codes if rep % 2 == 0 else codes[::-1]):
            newton[c.name].append(c.newton(args.tol))
        for c in (codes if rep % 2 == 0 else codes[::-1]):
            for k, v in c.time_pieces().items():
                pieces[c.name][k].append(v)
        loads.append(os.getloadavg()[0])

    results = {}
    for c in codes:
        runs = newton[c.name]
        its = {r["iterations"] for r in runs}
        assert len(its) == 1, its
        it = its.pop()
        row = {k: median(v) for k, v in pieces[c.name].items()}
        row["newton_total"] = median([r["newton_s"] for r in runs])
        row["newton_iteration"] = row["newton_total"] / it
        row["newton_iteration_best"] = min(r["newton_s"] for r in runs) / it
        row["newton_iterations"] = it
        row["newton_total_all_s"] = [r["newton_s"] for r in runs]
        row["pieces_all_s"] = pieces[c.name]
        row["punch_force"] = runs[-1]["force"]
        row["newton_decrements"] = runs[-1]["decrements"]
        row.update({k: v for k, v in runs[-1].items()
                    if k not in ("iterations", "newton_s", "force", "decrements")})
        row.update(c.info())
        results[c.name] = row

    C, N, D = results["contactst"], results["NGSolve"], results[cst_double.name]
    keys = ("tangent", "residual", "factorisation", "solve",
            "newton_iteration", "newton_total", "newton_iteration_best")
    ratio = {k: C[k] / N[k] for k in keys}
    ratio_double = {k: D[k] / N[k] for k in keys}
    force_rel = abs(C["punch_force"] - N["punch_force"]) / abs(N["punch_force"])

    def fmt(v):
        return f"{v:.4f}" if isinstance(v, float) else f"{v:,}"

    rows = [("unknowns (all / free)", f"{C['unknowns_total']:,} / {C['unknowns_free']:,}",
             f"{N['unknowns_total']:,} / {N['unknowns_free']:,}", ""),
            ("nonzeros factorised (free, full / upper)",
             f"{C['nonzeros_factorised_full']:,} / {C['nonzeros_factorised_upper']:,}", "", ""),
            ("nonzeros of the assembled matrix (all dofs)",
             f"{C['nonzeros_full_matrix_all_dofs']:,} (no p-p block)",
             f"{N['nonzeros_stored_matrix_all_dofs']:,} ({N['matrix_storage']})", "")]
    for k, label in (("tangent", "tangent assembly [s]"), ("residual", "residual [s]"),
                     ("factorisation", "numeric factorisation [s]"), ("solve", "solve [s]"),
                     ("newton_iteration", "per Newton iteration [s]"),
                     ("newton_total", "Newton total [s]"),
                     ("newton_iteration_best", "per Newton iteration, best of the runs [s]")):
        rows.append((label, fmt(C[k]), fmt(N[k]), f"{ratio[k]:.2f}"))
        if k in ("factorisation", "solve", "newton_iteration"):
            rows.append(("  " + label + ", factor in double", fmt(D[k]), "",
                         f"{ratio_double[k]:.2f}"))
    rows.append(("Newton iterations", str(C["newton_iterations"]), str(N["newton_iterations"]), ""))
    rows.append(("punch force P / mu", f"{C['punch_force']:.12f}", f"{N['punch_force']:.12f}",
                 f"rel. diff {force_rel:.1e}"))
    w = [max(len(r[i]) for r in rows) for i in range(4)]
    head = ("", "contactst", "NGSolve " + ngsolve.__version__, "contactst / NGSolve")
    w = [max(w[i], len(head[i])) for i in range(4)]
    print("  ".join(h.ljust(w[i]) for i, h in enumerate(head)))
    for r in rows:
        print("  ".join(s.ljust(w[i]) for i, s in enumerate(r)))
    print(f"NGSolve: {N['linear_solver']}, energy compile = {N['energy_compile']}, "
          f"quadrature = {N['quadrature']}; contactst: {C['linear_solver']}, "
          f"{C['symbolic_analyses']} symbolic analysis")
    print(f"load average (1 min) before {load_before[0]:.2f}, during {min(loads):.2f}-{max(loads):.2f}")

    report = {
        "command": "python " + " ".join(sys.argv),
        "problem": dict(n=args.n, grading=args.grading, a_punch=A_PUNCH, depth=DEPTH, mu=MU,
                        block="[0,1]x[-1,0] (r, z)", outer_side="traction-free",
                        triangles=int(mesh.t.shape[1]), vertices=int(mesh.p.shape[1]),
                        newton_tolerance_decrement=args.tol),
        "repeat": args.repeat,
        "contactst": C, "NGSolve": N, "ratio_contactst_over_ngsolve": ratio,
        "contactst_double_factor": D, "ratio_double_factor_over_ngsolve": ratio_double,
        "punch_force_relative_difference": force_rel,
        "first_solve": {k: {kk: vv for kk, vv in v.items() if kk != "decrements"}
                        for k, v in first.items()},
        "machine": dict(host=platform.node(), cpu=_cpu(), cores=os.cpu_count(),
                        threads=dict(OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS"),
                                     MKL_NUM_THREADS=os.environ.get("MKL_NUM_THREADS"),
                                     ngsolve=ngsolve.GetNumThreads()),
                        load_average_before=list(load_before), load_average_1min_during=loads,
                        uptime=_run(["uptime"])),
        "versions": dict(python=platform.python_version(), numpy=np.__version__,
                         scipy=__import__("scipy").__version__,
                         scikit_fem=__import__("skfem").__version__, ngsolve=ngsolve.__version__,
                         contactst_commit=_run(["git", "rev-parse", "--short", "HEAD"])),
        "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
    }
    if args.profile:
        report["contactst_profile"] = profile_contactst(cst, args.repeat)
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(report, fh, indent=2)


def profile_contactst(c: ContactstPunch, repeat: int) -> dict:
    """Where contactst's Newton time goes: cProfile of `repeat` Newton solves
    (top functions by own time) and the tangent assembly split into its
    steps (median of `repeat`, at the converged state)."""
    import cProfile
    import io
    import pstats
    prof = cProfile.Profile()
    prof.enable()
    its = sum(c.newton()["iterations"] for _ in range(repeat))
    prof.disable()
    st = pstats.Stats(prof)
    top = []
    for (fn, line, name), (cc, nc, tt, ct, _) in sorted(st.stats.items(), key=lambda kv: -kv[1][2])[:15]:
        top.append(dict(function=f"{os.path.basename(fn)}:{line}({name})", calls=nc,
                        own_s_per_iteration=tt / its, cumulative_s_per_iteration=ct / its))
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(15)
    print(buf.getvalue())
    b, x = c.bulk, c.x
    # element_block computes H, q itself: its element matrices are its
    # time less that of fields()
    steps = {k: [] for k in ("fields H, q (sparse B x)",
                             "element matrices in pattern order (Bulk.element_block less fields)",
                             "scatter (take + bincount + CSR)")}
    for _ in range(repeat):
        t0 = time.perf_counter(); b.fields(x)
        t1 = time.perf_counter(); vals = b.element_block(x).ravel()
        t2 = time.perf_counter(); c.pattern.csr(np.concatenate([vals[c.take], c._zeros]))
        t3 = time.perf_counter()
        for k, v in zip(steps, (t1 - t0, (t2 - t1) - (t1 - t0), t3 - t2)):
            steps[k].append(v)
    split = {k: median(v) for k, v in steps.items()}
    print("contactst tangent assembly, by step [s]:",
          ", ".join(f"{k} {v:.4f}" for k, v in split.items()))
    return dict(newton_iterations_profiled=its, top_own_time=top, tangent_steps_s=split)


def _run(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True,
                              cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    except OSError:
        return None


def _cpu():
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    main()
