"""The sparse direct solvers behind one small interface.

Two back ends factorise the saddle-point tangent; a factorisation is then
reused for as many right-hand sides as Newton wants (chord steps):

- SuperLU (scipy, always there): a general LU with COLAMD ordering, the
  symbolic analysis redone at every factorisation;
- MKL PARDISO (optional extra ``fast``: the ``pypardiso`` wheel ships MKL),
  called directly for the symmetric-indefinite LDL^T (Bunch-Kaufman pivoting,
  weighted matching, the cheaper of two orderings) with the symbolic analysis done once per
  sparsity pattern and shared by up to ``MAX_FACTORS`` live numeric
  factorisations (the march keeps several: the loaded state's, the unloaded
  state's, ...).  The pattern of the bordered tangent changes only when a
  node is bonded.  By default the factor is computed and stored in single
  precision, and each solve is refined against the double-precision matrix.

Every solve's relative residual is checked against the matrix it was asked
about, with iterative refinement, so a bad pivot, a perturbed pivot of
PARDISO or a stale factorisation cannot hand Newton a wrong step silently.
Where PARDISO fails (an error code, or a solve that refinement cannot bring
to the tolerance) that matrix is factorised again by SuperLU.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import glob
import importlib.util
import os
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

BACKENDS = ("auto", "pardiso", "pardiso-double", "superlu")
PRECISIONS = ("single", "double")  # of PARDISO's factor; solves are refined in double
# PARDISO's fill-in orderings (iparm[1]): minimum degree and METIS nested
# dissection.  Each pattern is analysed with both and the one whose
# factorisation costs fewer flops is kept.  Which wins depends on the mesh:
# minimum degree on the default mesh's march tangent, nested dissection on
# the published table's mesh (fine zone to 3.5 R) and on the peer punch.
ORDERINGS = {"minimum degree": 0, "nested dissection": 2}
MAX_FACTORS = 32  # live numeric factorisations sharing one PARDISO analysis


class LinearSolveError(RuntimeError):
    pass


def _refined_solve(A, solve1, b: np.ndarray, rtol, refinements: int) -> np.ndarray:
    """x = A^-1 b (b a vector or a few columns), refined until every column's
    relative residual is below rtol (a number, or one per column)."""
    nb = np.linalg.norm(b, axis=0)
    try:
        rtol = np.broadcast_to(np.asarray(rtol, dtype=float), nb.shape)
    except ValueError:
        raise ValueError(f"rtol {rtol!r} does not fit {np.shape(b)} right-hand sides") from None
    x = solve1(b)

    def bad(r):
        return np.any(np.linalg.norm(r, axis=0) > rtol * nb)

    for _ in range(refinements):
        r = A @ x - b
        if not bad(r):
            break
        x -= solve1(r)
    else:
        r = A @ x - b
        if bad(r):
            rel = np.ravel(np.linalg.norm(r, axis=0) / np.where(nb > 0, nb, 1.0))
            tol = np.ravel(rtol)
            worst = int(np.argmax(rel / tol))
            raise LinearSolveError(f"linear solve residual {rel[worst]:.1e} > {tol[worst]:.0e}")
    if not np.all(np.isfinite(x)):
        raise LinearSolveError("non-finite solution of the linear system")
    return x


class SymmetricUpper:
    """A symmetric sparse matrix held as its upper triangle U (CSR):
    A x = U x + U^T x - diag(U) x."""

    def __init__(self, U: sp.csr_matrix):
        self.U = U
        self.shape = U.shape
        self._d = U.diagonal()

    def __matmul__(self, x: np.ndarray) -> np.ndarray:
        d = self._d if x.ndim == 1 else self._d[:, None]
        return self.U @ x + self.U.T @ x - d * x

    def rows(self, idx: np.ndarray) -> np.ndarray:
        """Rows idx of A, dense (len(idx), n): A's columns idx (A is
        symmetric), by one product with those unit vectors (slicing U's
        columns would scan all of U per column)."""
        idx = np.asarray(idx)
        E = np.zeros((self.shape[0], idx.size))
        E[idx, np.arange(idx.size)] = 1.0
        return np.ascontiguousarray((self @ E).T)

    def tocsc(self) -> sp.csc_matrix:
        return (self.U + sp.triu(self.U, k=1).T).tocsc()


class Factorization:
    """SuperLU (the reference back end)."""

    def __init__(self, A: sp.spmatrix):
        self.A = A.tocsc()
        try:
            self.lu = spla.splu(self.A, permc_spec="COLAMD")
        except RuntimeError as err:  # "Factor is exactly singular"
            raise LinearSolveError(f"singular tangent: {err}") from err

    def solve(self, b: np.ndarray, rtol=1e-6, refinements: int = 3) -> np.ndarray:
        return _refined_solve(self.A, self.lu.solve, b, rtol, refinements)


def solve(A: sp.spmatrix, b: np.ndarray, rtol: float = 1e-6) -> np.ndarray:
    return Factorization(A).solve(b, rtol)


# -- MKL PARDISO ---------------------------------------------------------------

_MKL = None  # the pardiso entry point, or False when MKL is not there


def _find_mkl_rt():
    """Candidate paths of MKL's runtime library: the user's choice
    (PYPARDISO_MKL_RT), the environment's own library folder (where the mkl
    wheel puts it: lib/, or Library/bin/ on Windows), else the system's,
    and last a search below the environment (a recursive listing of
    site-packages: a tenth of a second or more)."""
    chosen = os.environ.get("PYPARDISO_MKL_RT")
    if chosen:
        return [chosen]
    own = sorted(glob.glob(f"{sys.prefix}/[Ll]ib/*mkl_rt*")
                 + glob.glob(f"{sys.prefix}/Library/bin/*mkl_rt*"), key=len)
    if own:
        return own
    system = ctypes.util.find_library("mkl_rt")
    if system:
        return [system]
    return sorted(glob.glob(f"{sys.prefix}/[Ll]ib*/**/*mkl_rt*", recursive=True), key=len)


def _pardiso():
    """MKL's pardiso(), loaded once; None when it is not installed.  The
    optional extra ``fast`` installs MKL through the pypardiso wheel, which
    is looked up but not imported (its import searches for MKL itself)."""
    global _MKL
    if _MKL is None:
        _MKL = False
        if importlib.util.find_spec("pypardiso") is None:
            return None
        for path in _find_mkl_rt():
            try:
                fn = ctypes.CDLL(path).pardiso
            except (OSError, AttributeError):
                continue
            fn.restype = None
            fn.argtypes = [ctypes.c_void_p] * 16
            _MKL = fn
            break
    return _MKL or None


def pardiso_available() -> bool:
    return _pardiso() is not None


def _int(v: int):
    return ctypes.byref(ctypes.c_int32(v))


class PardisoAnalysis:
    """PARDISO's symbolic analysis of one symmetric sparsity pattern (upper
    triangle, CSR, sorted), shared by up to MAX_FACTORS numeric factors."""

    MTYPE = -2  # real symmetric indefinite

    def __init__(self, indptr: np.ndarray, indices: np.ndarray, data: np.ndarray,
                 precision: str = "single", ordering: int = 0):
        if precision not in PRECISIONS:
            raise ValueError(f"factor precision must be one of {PRECISIONS}, got {precision!r}")
        self.fn = _pardiso()
        self.precision = precision
        self.dtype = np.float32 if precision == "single" else np.float64
        self.n = indptr.size - 1
        self.ia = np.ascontiguousarray(indptr, dtype=np.int32) + 1  # one-based
        self.ja = np.ascontiguousarray(indices, dtype=np.int32) + 1
        self.pt = np.zeros(64, dtype=np.int64)
        self.iparm = np.zeros(64, dtype=np.int32)
        ip = self.iparm
        ip[0] = 1    # iparm set here, not defaults
        ip[1] = ordering  # ORDERINGS: minimum degree or METIS nested dissection
        ip[9] = 8    # pivot perturbation 1e-8 (refinement below repairs it)
        ip[10] = 1   # symmetric scaling  } weighted matching: the robust choice
        ip[12] = 1   # weighted matching  } for saddle-point matrices
        ip[17] = -1  # report nnz(L)
        ip[18] = -1  # report the factorisation's cost, Mflop
        ip[20] = 1   # Bunch-Kaufman 1x1 and 2x2 pivots
        # single: the factor in float32, which halves the memory traffic of
        # the (memory-bound) factorisation and solves; _refined_solve's
        # residuals in float64 bring each solve to its tolerance
        ip[27] = 1 if precision == "single" else 0
        self.free_slots = list(range(MAX_FACTORS, 0, -1))
        self.live = True
        self._call(11, 1, self.values(data))

    @property
    def factor_mflop(self) -> int:
        """The numeric factorisation's cost as the analysis predicts it."""
        return int(self.iparm[18])

    def values(self, data: np.ndarray) -> np.ndarray:
        """The matrix values in the precision PARDISO was set up for."""
        return np.ascontiguousarray(data, dtype=self.dtype)

    def _call(self, phase: int, mnum: int, data: np.ndarray, b: np.ndarray | None = None):
        if b is None:
            b = x = np.zeros(1, dtype=self.dtype)
            nrhs = 1
        else:
            b = np.asfortranarray(b, dtype=self.dtype)
            x = np.zeros_like(b)
            nrhs = 1 if b.ndim == 1 else b.shape[1]
        err = ctypes.c_int32(0)
        self.fn(self.pt.ctypes.data, _int(MAX_FACTORS), _int(mnum), _int(self.MTYPE),
                _int(phase), _int(self.n), data.ctypes.data, self.ia.ctypes.data,
                self.ja.ctypes.data, None, _int(nrhs), self.iparm.ctypes.data, _int(0),
                b.ctypes.data, x.ctypes.data, ctypes.byref(err))
        if err.value != 0:
            raise LinearSolveError(f"PARDISO error {err.value} in phase {phase}")
        return x.astype(np.float64, copy=False)

    def acquire(self) -> int | None:
        return self.free_slots.pop() if self.free_slots else None

    def release(self, slot: int) -> None:
        if not self.live:
            return
        try:
            self._call(0, slot, np.zeros(1, dtype=self.dtype))  # free the numeric factor of this slot
        except LinearSolveError:
            pass
        self.free_slots.append(slot)

    def __del__(self):
        if getattr(self, "live", False) and _MKL:
            self.live = False
            try:
                self._call(-1, 1, np.zeros(1, dtype=self.dtype))
            except Exception:
                pass


class PardisoFactorization:
    """One numeric LDL^T of `A` (full symmetric CSR, for the residual check)
    whose upper triangle `upper_data` is in the pattern of `analysis`."""

    def __init__(self, A: sp.csr_matrix, analysis: PardisoAnalysis, slot: int,
                 upper_data: np.ndarray):
        self.A = A
        self.analysis = analysis
        self.slot = slot
        self.data = analysis.values(upper_data)
        try:
            analysis._call(22, slot, self.data)
        except LinearSolveError:
            analysis.release(slot)
            self.slot = None
            raise

    def _solve1(self, b: np.ndarray) -> np.ndarray:
        return self.analysis._call(33, self.slot, self.data, b)

    def solve(self, b: np.ndarray, rtol=1e-6, refinements: int = 3) -> np.ndarray:
        return _refined_solve(self.A, self._solve1, b, rtol, refinements)

    def __del__(self):
        if getattr(self, "slot", None) is not None:
            self.analysis.release(self.slot)
            self.slot = None


class _Fallback:
    """A PARDISO factorisation that falls back to SuperLU on the same matrix
    when one of its solves fails the residual check."""

    def __init__(self, A: sp.csr_matrix, fast: PardisoFactorization, owner: "LinearSolver"):
        self.A = A
        self.fast = fast
        self.slow = None
        self.owner = owner

    def solve(self, b: np.ndarray, rtol=1e-6, refinements: int = 3) -> np.ndarray:
        if self.fast is not None:
            try:
                return self.fast.solve(b, rtol, refinements)
            except LinearSolveError:
                self.fast = None  # free the slot
                self.owner.fallbacks += 1
        if self.slow is None:
            self.slow = Factorization(self.A)
        return self.slow.solve(b, rtol, refinements)


class LinearSolver:
    """Factorisations for one march: SuperLU, or PARDISO with the symbolic
    analysis kept per sparsity pattern (key: any hashable that changes when
    the pattern does).

    Backends: 'pardiso' factorises in single precision and refines every
    solve in double to its tolerance (mixed precision: the factor, the
    memory-bound part, moves half the bytes); 'pardiso-double' keeps the
    factor in double; 'auto' is 'pardiso' when MKL is installed, else
    'superlu'.  The three give the same states to round-off."""

    def __init__(self, backend: str = "auto"):
        if backend not in BACKENDS:
            raise ValueError(f"linear solver must be one of {BACKENDS}, got {backend!r}")
        if backend.startswith("pardiso") and not pardiso_available():
            raise ValueError(f"linear_solver={backend!r} needs the optional extra 'fast' "
                             "(pip install 'contactst[fast]')")
        if backend == "superlu" or not pardiso_available():
            self.backend = "superlu"
        else:
            self.backend = "pardiso" if backend == "auto" else backend
        # of the factor: SuperLU's and pardiso-double's are double
        self.precision = "single" if self.backend == "pardiso" else "double"
        self._key = None
        self._analysis: PardisoAnalysis | None = None
        self.analyses = 0  # sparsity patterns analysed (each with every ORDERINGS entry)
        self.fallbacks = 0  # matrices handed to SuperLU after PARDISO failed on them

    @property
    def fast(self) -> bool:
        return self.backend != "superlu"

    def _cheapest_analysis(self, indptr, indices, data) -> "PardisoAnalysis":
        """The analysis of the pattern, with whichever ordering PARDISO can
        do that predicts the cheapest factorisation."""
        found, err = [], None
        for ordering in ORDERINGS.values():
            try:
                found.append(PardisoAnalysis(indptr, indices, data, self.precision, ordering))
            except LinearSolveError as e:
                err = e
        if not found:
            raise err
        return min(found, key=lambda an: an.factor_mflop)

    def factorize(self, A: sp.csr_matrix, key=None, upper=None):
        """Factorisation of the symmetric matrix A (CSR).  For PARDISO,
        `upper` = (indptr, indices, data) of A's upper triangle in a pattern
        that depends on `key` only (computed from A when not given)."""
        if not self.fast:
            return Factorization(A)
        if upper is None:
            U = sp.triu(A, format="csr")
            U.sort_indices()
            upper = (U.indptr, U.indices, U.data)
            key = ("pattern", A.shape, hash(U.indptr.tobytes()), hash(U.indices.tobytes()))
        indptr, indices, data = upper
        try:
            slot = None
            if self._analysis is not None and self._key == key:
                slot = self._analysis.acquire()
            if slot is not None:
                fast = PardisoFactorization(A, self._analysis, slot, data)
                if self._analysis.iparm[13] == 0:
                    return _Fallback(A, fast, self)
                # perturbed pivots: the ordering and matching of the analysis
                # no longer suit these values; analyse this matrix afresh
                del fast
            self._analysis = self._cheapest_analysis(indptr, indices, data)
            self._key = key
            self.analyses += 1
            slot = self._analysis.acquire()
            return _Fallback(A, PardisoFactorization(A, self._analysis, slot, data), self)
        except LinearSolveError:
            self.fallbacks += 1
            self._analysis, self._key = None, None
            return Factorization(A)
