"""The discrete operators against calculus and geometry, not against themselves:
the residual is the derivative of the energy, the tangent the derivative of the
residual, surface areas those of known surfaces of revolution."""

import numpy as np
import pytest

from contactst.solver import MeshOptions, neohooke
from contactst.solver.gel import Gel


@pytest.fixture(scope="module", params=["half-space", "compressible", "layer",
                                        "compressible-layer"])
def any_gel(request, small_gel):
    """The coarse half-space, and coarse gels that differ from it: a
    compressible one, a layer on a rigid base, and both."""
    if request.param == "half-space":
        return small_gel
    h, nu = {"compressible": (None, 0.3), "layer": (2.0, 0.5),
             "compressible-layer": (2.0, 0.4)}[request.param]
    return Gel(2.0, MeshOptions(q=1.15, r_inner=0.01, domain_radius=20.0), thickness=h,
               poisson=nu)


def total_energy(gel, x):
    """The mixed (perturbed-Lagrangian) energy: mu/2 (I1 - 3) - mu (J - 1)
    - q (J - 1) - c q^2/2, c = (1 - 2 nu)/mu (0 when incompressible), plus
    the surface energy."""
    H, q = gel.bulk.fields(x)
    c = 1 - 2 * gel.poisson
    density = neohooke.strain_energy_density(H) - q * neohooke.volume_change(H) - 0.5 * c * q * q
    return np.sum(density * gel.bulk.dV) + gel.s * gel.surface.area(x)


def random_state(gel, scale=1e-2, seed=0):
    return scale * np.random.default_rng(seed).standard_normal(gel.n_dofs)


@pytest.mark.parametrize("scale", [1e-2, 0.2])  # small, and large strain (surface stretches 0.07 to ~800)
def test_residual_is_energy_gradient(any_gel, scale):
    gel = any_gel
    x = random_state(gel, scale)
    v = np.random.default_rng(1).standard_normal(gel.n_dofs)
    h = 1e-6
    fd = (total_energy(gel, x + h * v) - total_energy(gel, x - h * v)) / (2 * h)
    assert gel.residual(x) @ v == pytest.approx(fd, rel=1e-8)


def test_tangent_is_residual_derivative_and_symmetric(any_gel):
    gel = any_gel
    x = random_state(gel)
    v = np.random.default_rng(2).standard_normal(gel.n_dofs)
    K = gel.tangent(x)
    errs = []
    for h in (1e-4, 1e-5):
        fd = (gel.residual(x + h * v) - gel.residual(x - h * v)) / (2 * h)
        errs.append(np.linalg.norm(fd - K @ v) / np.linalg.norm(K @ v))
    # central differences: error falls as h^2
    assert errs[1] < 1e-5 and errs[1] < errs[0] / 50
    assert abs(K - K.T).max() < 1e-10 * abs(K).max()


@pytest.mark.parametrize("mu", [1.0, 3.7])
def test_structured_tangent_is_the_dense_product(any_gel, mu):
    """The element kernel that uses the zeros of B and of d2J/dF2 gives the
    dense B^T A B (and B^T cof psi) to round-off, cell by cell, at a
    strained state, for a shear modulus other than 1 too."""
    from contactst.solver.bulk import Bulk

    bulk = Bulk(any_gel.mesh, mu=mu, poisson=any_gel.poisson)
    x = random_state(any_gel, 5e-2)
    for fast, dense in zip(bulk.local_tangents(x), bulk.dense_tangents(x)):
        scale = np.abs(dense).max(axis=(1, 2), keepdims=True)
        assert np.all(np.abs(fast - dense) < 1e-13 * scale)


def test_reference_state_is_equilibrium(small_gel):
    """Flat surface under tension, no deformation: only the fixed far edge
    carries a reaction (the membrane pull 2 pi L s)."""
    gel = small_gel
    R = gel.residual(gel.reference_state())
    free = np.setdiff1d(np.arange(gel.n_dofs), gel.fixed_dofs)
    assert np.abs(R[free]).max() < 1e-10
    L = gel.domain_radius
    assert np.abs(R[gel.fixed_dofs]).sum() == pytest.approx(2 * np.pi * L * gel.s, rel=1e-10)


def test_area_of_flat_translated_and_cone_surfaces(small_gel):
    gel = small_gel
    n, L = gel.n_nodes, gel.domain_radius
    x = gel.reference_state()
    assert gel.surface.area(x) == pytest.approx(np.pi * L ** 2, rel=1e-12)
    x[n:2 * n] = -0.3  # rigid vertical translation: area unchanged
    assert gel.surface.area_change(x) == pytest.approx(0.0, abs=1e-9)
    # A cone z = -c (r0 - r) for r < r0, flat beyond: exact for P2 edges.
    c = 0.4
    nodes = gel.surface_nodes
    r = gel.X[0, nodes]
    vertices = nodes[nodes < gel.mesh.p.shape[1]]
    r0 = gel.X[0, vertices][np.argmin(abs(gel.X[0, vertices] - 2.0))]
    x = gel.reference_state()
    x[n + nodes] = -c * np.clip(r0 - r, 0, None)
    expected = np.pi * r0 ** 2 * (np.sqrt(1 + c ** 2) - 1)
    assert gel.surface.area_change(x) == pytest.approx(expected, rel=1e-10)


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
