"""Equilibrium under load from the fixed-contact curves (solver/under_load.py),
against small-strain JKR under load at s = 0 and the liquid limit's pull-off
at large s.  Coarse meshes here; the converged-mesh check is slow."""

from __future__ import annotations

import numpy as np
import pytest

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.under_load import FixedContactCurves
from contactst.theory import (jkr_approach, jkr_load, jkr_pull_off_displacement,
                              jkr_pull_off_load, liquid_pull_off)

W_VALUES = (3e-4, 1e-3, 3e-3)  # W/(mu R): JKR contact radii a0/R = 0.10, 0.15, 0.22


def jkr_march(q):
    return run_march(0.0, 16.0, SolverOptions(mesh=MeshOptions(q=q), tension_samples=8))


@pytest.fixture(scope="module")
def coarse_jkr():
    return FixedContactCurves(jkr_march(1.15))


def relative_to_jkr(curve, w):
    """P and delta against JKR's at the same contact radius, each relative to
    the larger of the JKR value and its pull-off scale (P_c, delta_c): near
    P = 0 or delta = 0 a plain relative error means nothing."""
    a = curve.a_over_R
    P_c, _ = jkr_pull_off_load(w)
    _, _, delta_c = jkr_pull_off_displacement(w)
    P, d = jkr_load(a, w), jkr_approach(a, w)
    return (a, (curve.P - P) / np.maximum(np.abs(P), abs(P_c)),
            (curve.delta - d) / np.maximum(np.abs(d), abs(delta_c)))


def test_at_zero_load_the_curve_is_the_zero_load_table(coarse_jkr):
    """G(delta_0, A) is G_0 = dGamma/dA by construction (xi = 0)."""
    k = coarse_jkr.march.phi.size // 2
    assert coarse_jkr.release_rate(k, coarse_jkr.d0[k]) == pytest.approx(coarse_jkr.march.G[k],
                                                                          rel=1e-12)


@pytest.mark.parametrize("w", W_VALUES)
def test_pull_off_matches_jkr_on_a_coarse_mesh(coarse_jkr, w):
    curve = coarse_jkr.equilibrium_curve(w)
    P_c, a_c = jkr_pull_off_load(w)
    P_load, a_load = curve.pull_off_load_control()
    assert P_load / P_c - 1 == pytest.approx(0, abs=0.015)        # measured -0.5 to -0.7%
    assert a_load / a_c - 1 == pytest.approx(0, abs=0.03)
    _, a_d, delta_d = jkr_pull_off_displacement(w)
    delta_min, a_min, _ = curve.pull_off_displacement_control()
    assert delta_min / delta_d - 1 == pytest.approx(0, abs=0.015)  # measured -0.7 to -0.8%
    assert a_min / a_d - 1 == pytest.approx(0, abs=0.03)


@pytest.mark.parametrize("w", W_VALUES)
def test_small_contacts_follow_jkr_under_load(coarse_jkr, w):
    from contactst.theory import jkr_contact_radius

    a, eP, ed = relative_to_jkr(coarse_jkr.equilibrium_curve(w), w)
    # the retract branch to past the pull-off under load control; the coarse
    # mesh's error grows with a (its zero-load W is 2% above JKR at a/R = 0.05)
    small = (a <= 0.6 * jkr_contact_radius(w)) & (a <= 0.1)
    assert small.sum() >= 4
    assert np.max(np.abs(eP[small])) < 0.02 and np.max(np.abs(ed[small])) < 0.02


def test_liquid_like_pull_off_is_pi_W_R():
    """s = 100, W/sigma = 0.25: the sphere held by the gel's surface tension
    comes off at pi W R (the liquid's Young-Dupre bound), not JKR's 1.5."""
    r = run_march(100.0, 85.0, SolverOptions(mesh=MeshOptions(q=1.15), tension_samples=8))
    w = 0.25 * 100.0
    P, _ = FixedContactCurves(r).equilibrium_curve(w).pull_off_load_control()
    assert P / liquid_pull_off(w) - 1 == pytest.approx(0, abs=0.05)   # measured -0.1%


@pytest.mark.slow
def test_converged_mesh_follows_jkr_under_load():
    """q = 1.06 (90 s): P(a) and delta(a) within 2% of JKR for a/R <= 0.2 at
    W/(mu R) <= 1e-3 (1.6% measured) and 3% at 3e-3 (2.4% at a/R = 0.2, where
    the sphere is no longer a paraboloid); pull-offs within 0.5%."""
    fc = FixedContactCurves(jkr_march(1.06))
    for w, tol in zip(W_VALUES, (0.02, 0.02, 0.03)):
        curve = fc.equilibrium_curve(w)
        a, eP, ed = relative_to_jkr(curve, w)
        sel = a <= 0.2
        assert np.max(np.abs(eP[sel])) < tol and np.max(np.abs(ed[sel])) < tol
        P_load, _ = curve.pull_off_load_control()
        assert abs(P_load / jkr_pull_off_load(w)[0] - 1) < 0.005
        delta_min, _, _ = curve.pull_off_displacement_control()
        assert abs(delta_min / jkr_pull_off_displacement(w)[2] - 1) < 0.005


def test_tension_samples_leave_the_zero_load_march_as_it_is(coarse_jkr):
    """The load path only adds states: the march it rides on, and so the
    zero-load table (d, a, G), is the same to the bit."""
    plain = run_march(0.0, 16.0, SolverOptions(mesh=MeshOptions(q=1.15), energy_check_every=1))
    loaded = coarse_jkr.march
    for name in ("a_over_R", "d_over_R", "G", "Gamma", "Gamma_work"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(plain, name), err_msg=name)


@pytest.mark.parametrize("w", W_VALUES)
def test_work_along_the_equilibrium_curve_is_the_energy_change(coarse_jkr, w):
    """Along an equilibrium curve d(U - W A) = P d(delta) + (G - W) dA = P d(delta):
    the load's work matches the change in stored energy minus W times the
    change in contact area (U read from the curves themselves, G from the
    fits that placed the points)."""
    from scipy.interpolate import CubicSpline

    curve = coarse_jkr.equilibrium_curve(w)
    U = np.array([coarse_jkr.energy(k, d) for k, d in zip(curve.sizes, curve.delta)])
    A = coarse_jkr.A[curve.sizes]
    # int P d(delta) along the curve, both smooth in ln a (the points are 15% apart in a)
    t = np.log(curve.a_over_R)
    P, delta = CubicSpline(t, curve.P), CubicSpline(t, curve.delta)
    fine = np.linspace(t[0], t[-1], 4001)
    integrand = P(fine) * delta(fine, 1)
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (integrand[1:] + integrand[:-1])
                                                  * np.diff(fine))])
    work = np.interp(t, fine, cumulative)
    change = (U - w * A) - (U[0] - w * A[0])
    scale = np.max(np.abs(change))
    assert np.max(np.abs(work - change)) < 0.005 * scale


@pytest.mark.slow
def test_halving_the_mesh_moves_the_pull_off_by_less_than_one_percent():
    """q - 1 halved, 0.12 -> 0.06, at s = 0 and W/(mu R) = 1e-3."""
    w = 1e-3
    P = [FixedContactCurves(jkr_march(q)).equilibrium_curve(w).pull_off_load_control()[0]
         for q in (1.12, 1.06)]
    assert abs(P[1] / P[0] - 1) < 0.01
