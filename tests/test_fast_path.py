"""The fast linear-algebra path (MKL PARDISO, one symbolic analysis per
march, the bordered tangent assembled into a march-wide pattern) gives the
results of the reference path (SuperLU on T^T K T) to round-off."""

import numpy as np
import pytest

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.linalg import pardiso_available

COARSE = dict(mesh=MeshOptions(q=1.08), a_seed=0.02)
PHI_DEG = 6.0  # about 22 contact sizes: the fit behind G and d/R is exercised
FIELDS = ("a_over_R", "d_over_R", "G", "Gamma", "Gamma_work", "load_P", "unload_P")


@pytest.fixture(scope="module")
def reference():
    return run_march(1.0, PHI_DEG, SolverOptions(**COARSE, linear_solver="superlu"))


@pytest.mark.skipif(not pardiso_available(), reason="optional extra 'fast' not installed")
def test_fast_path_matches_superlu(reference):
    fast = run_march(1.0, PHI_DEG, SolverOptions(**COARSE, linear_solver="pardiso"))
    assert fast.failure is None and reference.failure is None
    assert fast.phi.size == reference.phi.size >= 15
    for name in FIELDS:
        np.testing.assert_allclose(getattr(fast, name), getattr(reference, name),
                                   rtol=1e-8, atol=0, err_msg=name)


def test_default_is_fast_when_available():
    from contactst.solver.linalg import LinearSolver
    assert LinearSolver("auto").backend == ("pardiso" if pardiso_available() else "superlu")
    assert LinearSolver("superlu").backend == "superlu"
    with pytest.raises(ValueError):
        LinearSolver("nonsense")


def test_auto_falls_back_to_superlu_without_mkl(monkeypatch):
    from contactst.solver import linalg
    monkeypatch.setattr(linalg, "_MKL", False)  # as if pypardiso were not installed
    assert not linalg.pardiso_available()
    assert linalg.LinearSolver("auto").backend == "superlu"
    with pytest.raises(ValueError):
        linalg.LinearSolver("pardiso")
