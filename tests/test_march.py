"""Short marches on a coarse mesh (fast).  Oracles: JKR at s = 0, the liquid
limit at large s, and the energy balance work = stored energy.  On this
coarse mesh (q = 1.08) W is within 1% of JKR for a/R <= 0.15 (README, mesh
study); the tolerance here is 2%, as on the default mesh in
test_verification.py (slow)."""

import numpy as np
import pytest

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.theory import jkr_work, liquid_depth

COARSE = SolverOptions(mesh=MeshOptions(q=1.08), a_seed=0.02)


@pytest.fixture(scope="module")
def jkr_march():
    return run_march(0.0, 8.0, COARSE)


@pytest.fixture(scope="module")
def liquid_march():
    return run_march(100.0, 8.0, COARSE)


def test_s0_matches_jkr_on_coarse_mesh(jkr_march):
    r = jkr_march
    assert r.failure is None and r.phi.size >= 20
    sel = r.a_over_R > 0.05
    ratio = r.W_over_muR[sel] / jkr_work(r.a_over_R[sel])
    assert np.all(np.abs(ratio - 1) < 0.02), ratio


def test_work_integral_equals_stored_energy(jkr_march, liquid_march):
    for r in (jkr_march, liquid_march):
        # past the seed, whose energy has no work integral, where it is
        # computed (every 4th size: energy_check_every)
        sel = (r.a_over_R > 0.05) & np.isfinite(r.Gamma_work)
        assert sel.sum() >= 4
        np.testing.assert_allclose(r.Gamma_work[sel], r.Gamma[sel], rtol=5e-3)


def test_large_s_approaches_liquid_limit(liquid_march):
    r = liquid_march
    assert r.failure is None
    d_liquid = liquid_depth(r.W_over_sigma)
    sel = r.a_over_R > 0.05
    assert np.all(np.abs(r.d_over_R[sel] / d_liquid[sel] - 1) < 0.04)


def test_rows_have_the_query_names(jkr_march):
    row = jkr_march.rows()[-1]
    for key in ("a_over_R", "d_over_R", "W_over_muR", "W_over_sigma", "Gamma", "G"):
        assert key in row
    assert row["W_over_sigma"] is None  # infinite at s = 0
    # W/sigma is infinite at s = 0, Gamma_work not computed at 3 sizes of 4:
    # None (JSON null) then, every other value finite
    assert all(v is None or np.isfinite(v) for v in row.values())
    assert [r["Gamma_work"] is None for r in jkr_march.rows()[:4]] == [False, True, True, True]


def test_recording_every_second_vertex_keeps_the_same_states(jkr_march):
    """The unloading branches leave the loading path alone, so recording every
    2nd vertex must give exactly every 2nd state of the full march."""
    r2 = run_march(0.0, 8.0, SolverOptions(mesh=COARSE.mesh, a_seed=COARSE.a_seed, record_every=2))
    full = jkr_march
    idx = [int(np.argmin(np.abs(full.a_over_R - a))) for a in r2.a_over_R]
    np.testing.assert_allclose(r2.a_over_R, full.a_over_R[idx], rtol=1e-12)
    np.testing.assert_allclose(r2.Gamma, full.Gamma[idx], rtol=1e-9)
    assert r2.phi.size in (full.phi.size // 2, full.phi.size // 2 + 1)
    with pytest.raises(ValueError, match="record_every"):
        run_march(0.0, 8.0, SolverOptions(record_every=0))
    with pytest.raises(ValueError, match="record_every"):
        run_march(10.0, 8.0, SolverOptions(record_every=2, growth="rolling"))


def test_energy_check_every_fourth_size_keeps_the_states():
    """Skipping the unloading samples (the energy check) at 3 sizes of 4
    leaves every state, G and d as they were, and Gamma_work where it is
    still computed; it only saves Newton work."""
    r4 = run_march(0.0, 8.0, SolverOptions(mesh=COARSE.mesh, a_seed=COARSE.a_seed,
                                           energy_check_every=4))
    full = run_march(0.0, 8.0, SolverOptions(mesh=COARSE.mesh, a_seed=COARSE.a_seed,
                                             energy_check_every=1))
    assert np.isfinite(full.Gamma_work).all()
    assert r4.phi.size == full.phi.size
    for f in ("a_over_R", "d_over_R", "G", "Gamma"):
        np.testing.assert_allclose(getattr(r4, f), getattr(full, f), rtol=1e-8, err_msg=f)
    checked = np.isfinite(r4.Gamma_work)
    np.testing.assert_array_equal(np.flatnonzero(checked), np.arange(0, r4.phi.size, 4))
    np.testing.assert_allclose(r4.Gamma_work[checked], full.Gamma_work[checked], rtol=1e-8)
    assert r4.newton_iterations.sum() < 0.9 * full.newton_iterations.sum()
    with pytest.raises(ValueError, match="energy_check_every"):
        run_march(0.0, 8.0, SolverOptions(energy_check_every=0))
