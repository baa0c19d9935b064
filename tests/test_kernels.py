"""The discrete operators against calculus and geometry, not against themselves:
the residual is the derivative of the energy, the tangent the derivative of the
residual, surface areas those of known surfaces of revolution."""

import numpy as np
import pytest

from contactst.solver import MeshOptions, neohooke
from contactst.solver.halfspace import HalfSpace


@pytest.fixture(scope="module")
def any_halfspace(small_halfspace):
    return small_halfspace


def total_energy(hs, x):
    H, q = hs.bulk.fields(x)
    bulk = np.sum((neohooke.strain_energy_density(H) - q * neohooke.volume_change(H)) * hs.bulk.dV)
    return bulk + hs.s * hs.surface.area(x)


def random_state(hs, scale=1e-2, seed=0):
    return scale * np.random.default_rng(seed).standard_normal(hs.n_dofs)


@pytest.mark.parametrize("scale", [1e-2, 0.2])  # small, and large strain (surface stretches 0.07 to ~800)
def test_residual_is_energy_gradient(any_halfspace, scale):
    hs = any_halfspace
    x = random_state(hs, scale)
    v = np.random.default_rng(1).standard_normal(hs.n_dofs)
    h = 1e-6
    fd = (total_energy(hs, x + h * v) - total_energy(hs, x - h * v)) / (2 * h)
    assert hs.residual(x) @ v == pytest.approx(fd, rel=1e-8)


def test_tangent_is_residual_derivative_and_symmetric(any_halfspace):
    hs = any_halfspace
    x = random_state(hs)
    v = np.random.default_rng(2).standard_normal(hs.n_dofs)
    K = hs.tangent(x)
    errs = []
    for h in (1e-4, 1e-5):
        fd = (hs.residual(x + h * v) - hs.residual(x - h * v)) / (2 * h)
        errs.append(np.linalg.norm(fd - K @ v) / np.linalg.norm(K @ v))
    # central differences: error falls as h^2
    assert errs[1] < 1e-5 and errs[1] < errs[0] / 50
    assert abs(K - K.T).max() < 1e-10 * abs(K).max()


def test_reference_state_is_equilibrium(small_halfspace):
    """Flat surface under tension, no deformation: only the fixed far edge
    carries a reaction (the membrane pull 2 pi L s)."""
    hs = small_halfspace
    R = hs.residual(hs.reference_state())
    free = np.setdiff1d(np.arange(hs.n_dofs), hs.fixed_dofs)
    assert np.abs(R[free]).max() < 1e-10
    L = hs.domain_radius
    assert np.abs(R[hs.fixed_dofs]).sum() == pytest.approx(2 * np.pi * L * hs.s, rel=1e-10)


def test_area_of_flat_translated_and_cone_surfaces(small_halfspace):
    hs = small_halfspace
    n, L = hs.n_nodes, hs.domain_radius
    x = hs.reference_state()
    assert hs.surface.area(x) == pytest.approx(np.pi * L ** 2, rel=1e-12)
    x[n:2 * n] = -0.3  # rigid vertical translation: area unchanged
    assert hs.surface.area_change(x) == pytest.approx(0.0, abs=1e-9)
    # A cone z = -c (r0 - r) for r < r0, flat beyond: exact for P2 edges.
    c = 0.4
    nodes = hs.surface_nodes
    r = hs.X[0, nodes]
    vertices = nodes[nodes < hs.mesh.p.shape[1]]
    r0 = hs.X[0, vertices][np.argmin(abs(hs.X[0, vertices] - 2.0))]
    x = hs.reference_state()
    x[n + nodes] = -c * np.clip(r0 - r, 0, None)
    expected = np.pi * r0 ** 2 * (np.sqrt(1 + c ** 2) - 1)
    assert hs.surface.area_change(x) == pytest.approx(expected, rel=1e-10)


def test_neo_hooke_uniaxial_isochoric_stretch():
    """F = diag(l^-1/2, l, l^-1/2) in (r, z, theta): psi = mu/2 (l^2 + 2/l - 3)
    and, with p chosen so that P_rr = 0, the nominal stress P_zz = mu (l - l^-2)."""
    lam = 1.7
    H = np.array([lam ** -0.5 - 1, 0, 0, lam - 1, lam ** -0.5 - 1])
    assert neohooke.strain_energy_density(H) == pytest.approx(0.5 * (lam ** 2 + 2 / lam - 3))
    assert neohooke.volume_change(H) == pytest.approx(0.0, abs=1e-14)
    p = lam ** -1  # P_rr = mu F_rr - p F_zz F_tt = 0
    P = neohooke.stress(H, p - 1.0)
    assert P[0] == pytest.approx(0.0, abs=1e-14)
    assert P[3] == pytest.approx(lam - lam ** -2)
