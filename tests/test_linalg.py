"""The sparse direct solvers: every solve reaches the residual it was asked
for, measured in double precision against the matrix itself, whatever the
precision of the factor."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contactst.solver import linalg
from contactst.solver.linalg import LinearSolver, SymmetricUpper, pardiso_available

needs_mkl = pytest.mark.skipif(not pardiso_available(), reason="optional extra 'fast' not installed")


@pytest.fixture(scope="module")
def saddle(small_gel):
    """The gel's tangent (displacements and pressures: symmetric indefinite)
    at a deformed state, on its free dofs, and a right-hand side."""
    gel = small_gel
    rng = np.random.default_rng(3)
    x = gel.reference_state() + 1e-2 * rng.standard_normal(gel.n_dofs)
    x[gel.fixed_dofs] = gel.reference_state()[gel.fixed_dofs]
    free = np.setdiff1d(np.arange(gel.n_dofs), gel.fixed_dofs)
    K = gel.tangent(x)[free][:, free].tocsr()
    K.sort_indices()
    return K, rng.standard_normal((K.shape[0], 2))


def relative_residuals(K, x, b):
    return np.linalg.norm(K @ x - b, axis=0) / np.linalg.norm(b, axis=0)


@needs_mkl
@pytest.mark.parametrize("backend, precision", [("pardiso", "single"),
                                                ("pardiso-double", "double")])
def test_pardiso_solves_to_the_asked_residual(saddle, backend, precision):
    K, b = saddle
    solver = LinearSolver(backend)
    fact = solver.factorize(K)
    assert solver.precision == precision
    assert solver._analysis.iparm[27] == (precision == "single")
    x = fact.solve(b, rtol=1e-10)
    assert np.all(relative_residuals(K, x, b) <= 1e-10)
    exact = spla.spsolve(K.tocsc(), b)
    assert np.max(np.abs(x - exact)) <= 1e-7 * np.max(np.abs(exact))
    assert solver.fallbacks == 0


@needs_mkl
def test_single_precision_factor_is_refined_column_by_column(saddle):
    """A loose tolerance for one column does not loosen the other: a Newton
    step and the path's tangent are solved together."""
    K, b = saddle
    fact = LinearSolver("pardiso").factorize(K)
    x = fact.solve(b, rtol=[1e-2, 1e-11])
    res = relative_residuals(K, x, b)
    assert res[0] <= 1e-2 and res[1] <= 1e-11
    # unrefined, a single-precision factor is good to about 1e-7 cond: the
    # refinement is what brings the second column down
    first = fact.fast._solve1(b[:, 1])
    assert relative_residuals(K, first, b[:, 1]) > 1e-11


@needs_mkl
def test_a_solve_refinement_cannot_finish_goes_to_superlu(saddle):
    K, b = saddle
    solver = LinearSolver("pardiso")
    fact = solver.factorize(K)
    x = fact.solve(b[:, 0], rtol=1e-10, refinements=0)
    assert solver.fallbacks == 1
    assert relative_residuals(K, x, b[:, 0]) <= 1e-10


def test_symmetric_upper_applies_the_whole_matrix(saddle):
    K, b = saddle
    U = SymmetricUpper(sp.triu(K, format="csr"))
    np.testing.assert_allclose(U @ b, K @ b, rtol=0, atol=1e-12 * abs(K @ b).max())


def test_backends_and_their_names():
    assert LinearSolver("superlu").precision in linalg.PRECISIONS
    with pytest.raises(ValueError, match="linear solver must be one of"):
        LinearSolver("pardiso-single")
    if pardiso_available():
        assert LinearSolver("auto").backend == "pardiso"
        assert LinearSolver("pardiso-double").backend == "pardiso-double"
        assert LinearSolver("pardiso-double").fast


@needs_mkl
def test_the_ordering_with_the_cheaper_factorisation_is_kept(saddle):
    K, _ = saddle
    solver = LinearSolver("pardiso")
    solver.factorize(K)
    U = sp.triu(K, format="csr")
    U.sort_indices()
    costs = {o: linalg.PardisoAnalysis(U.indptr, U.indices, U.data, "single", o).factor_mflop
             for o in linalg.ORDERINGS.values()}
    kept = solver._analysis
    assert kept.factor_mflop == min(costs.values())
    assert costs[int(kept.iparm[1])] == kept.factor_mflop


def test_mkl_runtime_is_looked_for_in_the_environment_first(tmp_path, monkeypatch):
    """The user's PYPARDISO_MKL_RT, else the environment's own library
    folder (lib/ or Windows' Library/bin/), shortest name first."""
    from contactst.solver import linalg

    monkeypatch.delenv("PYPARDISO_MKL_RT", raising=False)
    monkeypatch.setattr(linalg.sys, "prefix", str(tmp_path))
    (tmp_path / "lib").mkdir()
    for name in ("libmkl_rt.so.2", "libmkl_rt.so"):
        (tmp_path / "lib" / name).touch()
    assert linalg._find_mkl_rt() == [str(tmp_path / "lib" / "libmkl_rt.so"),
                                     str(tmp_path / "lib" / "libmkl_rt.so.2")]
    win = tmp_path / "win"
    (win / "Library" / "bin").mkdir(parents=True)
    (win / "Library" / "bin" / "mkl_rt.2.dll").touch()
    monkeypatch.setattr(linalg.sys, "prefix", str(win))
    assert linalg._find_mkl_rt() == [str(win / "Library" / "bin" / "mkl_rt.2.dll")]
    monkeypatch.setenv("PYPARDISO_MKL_RT", "/opt/mkl/libmkl_rt.so")
    assert linalg._find_mkl_rt() == ["/opt/mkl/libmkl_rt.so"]
