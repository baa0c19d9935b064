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


@pytest.mark.skipif(not pardiso_available(), reason="optional extra 'fast' not installed")
@pytest.mark.parametrize("n_new", [1, 2])
def test_a_factorisation_carried_across_bonds_solves_as_a_new_one(n_new):
    """BorderedLU.carried (a low-rank update of the factorisation made before
    the bonds) against a factorisation made afresh after them, at the same
    state: the path tangent z2 and the solves of every mode agree."""
    from contactst.solver.contact import sphere_centre
    from contactst.solver.equilibrium import BorderedLU, LinearContext
    from contactst.solver.gel import Gel
    from contactst.solver.steps import seeded_contact

    gel = Gel(1.0, COARSE["mesh"])
    bonds, k = seeded_contact(gel, 0.1)
    rng = np.random.default_rng(3)
    x = 1e-2 * rng.standard_normal(gel.n_dofs)
    x[gel.fixed_dofs] = 0.0
    linear = LinearContext(gel, "pardiso")
    before = BorderedLU(gel, bonds, x, linear)
    nodes = gel.surface_nodes[k:k + n_new]
    bonds.bond(nodes, gel.positions(x, nodes) - sphere_centre(0.0))
    carried = before.carried(linear)
    fresh = BorderedLU(gel, bonds, x, linear)
    assert carried is not None and not carried.fresh and fresh.fresh
    assert carried.carried(linear) is None  # carried once, not again
    np.testing.assert_allclose(carried.z2, fresh.z2, rtol=0, atol=1e-7 * np.abs(fresh.z2).max())
    np.testing.assert_allclose(carried.stiffness, fresh.stiffness, rtol=1e-7)
    b = rng.standard_normal(bonds.n_unknowns)
    for mode in ("load", "fixed"):
        rhs = b if mode == "load" else b[:-1]
        want = fresh.solve(mode, rhs)
        np.testing.assert_allclose(carried.solve(mode, rhs), want, rtol=0,
                                   atol=3e-2 * np.abs(want).max(), err_msg=mode)
    # a step solve is asked for a relative residual of 1e-2 (STEP_RTOL): both
    # meet it against the new bonded set's own matrix
    M = fresh.lu.fact.A
    for lu in (carried, fresh):
        g = np.zeros(M.shape[0])
        pos = lu.lu.pos
        g[pos], g[-1] = b[:-1], b[-1]
        y = np.zeros_like(g)
        sol = lu.solve("load", b)
        y[pos], y[-1] = sol[:-1], sol[-1]
        assert np.linalg.norm(M @ y - g) <= 1e-2 * np.linalg.norm(g)
