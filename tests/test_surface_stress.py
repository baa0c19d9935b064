"""Surface elasticity (solver/surface_stress.py) against calculus and geometry:
the energy of known uniform stretches, residual and tangent as derivatives,
and the law s lambda_s lambda_theta as the paper's surface tension."""

import numpy as np
import pytest

from contactst.solver import neohooke
from contactst.solver.halfspace import HalfSpace
from contactst.solver.mesh import MeshOptions
from contactst.solver.surface_stress import SurfaceLaw

SMALL = MeshOptions(q=1.15, r_inner=0.01, domain_radius=20.0)
LAWS = [dict(areal_modulus=0.7), dict(skin=0.3), dict(areal_modulus=0.2, skin=0.5)]


@pytest.fixture(scope="module", params=LAWS, ids=lambda d: ",".join(d))
def elastic_surface(request):
    return HalfSpace(2.0, SMALL, surface_elasticity=request.param)


def regular_state(hs, seed):
    """A random state that is regular at the axis (u_r ~ r there): the skin
    has lambda_theta^2 in it, and a random u_r of 1e-2 at r = 1e-3 would
    turn the hoop stretch negative."""
    x = 1e-2 * np.random.default_rng(seed).standard_normal(hs.n_dofs)
    x[:hs.n_nodes] *= hs.X[0] / (1 + hs.X[0])
    return x


def total_energy(hs, x):
    H, q = hs.bulk.fields(x)
    bulk = np.sum((neohooke.strain_energy_density(H) - q * neohooke.volume_change(H)) * hs.bulk.dV)
    return bulk + hs.surface_energy(x)


def test_uniform_equibiaxial_stretch_has_the_law_energy(elastic_surface):
    """u_r = eps r on the surface stretches it by l = 1 + eps both ways, over
    the area pi L^2: psi = s (l^2 - 1) + L/2 (l^2 - 1)^2 + M/2 (2 l^2 + l^-4 - 3)."""
    hs = elastic_surface
    eps = 0.03
    x = hs.reference_state()
    x[hs.surface_nodes] = eps * hs.X[0, hs.surface_nodes]
    es, et = hs.surface.strains(x)
    assert np.allclose(es, eps, rtol=1e-12) and np.allclose(et, eps, rtol=1e-12)
    lam, law = 1 + eps, hs.law
    psi = (hs.s * (lam ** 2 - 1) + 0.5 * law.areal_modulus * (lam ** 2 - 1) ** 2
           + 0.5 * law.skin * (2 * lam ** 2 + lam ** -4 - 3))
    assert hs.surface_energy(x) == pytest.approx(np.pi * hs.domain_radius ** 2 * psi, rel=1e-10)


def test_residual_is_energy_gradient(elastic_surface):
    hs = elastic_surface
    x = regular_state(hs, 0)
    v = np.random.default_rng(1).standard_normal(hs.n_dofs)
    h = 1e-6
    fd = (total_energy(hs, x + h * v) - total_energy(hs, x - h * v)) / (2 * h)
    assert hs.residual(x) @ v == pytest.approx(fd, rel=1e-8)


def test_tangent_is_residual_derivative_and_symmetric(elastic_surface):
    hs = elastic_surface
    x = regular_state(hs, 0)
    v = np.random.default_rng(2).standard_normal(hs.n_dofs)
    K = hs.tangent(x)
    errs = []
    for h in (1e-5, 1e-6):  # the hoop terms near the axis are stiff: small h
        fd = (hs.residual(x + h * v) - hs.residual(x - h * v)) / (2 * h)
        errs.append(np.linalg.norm(fd - K @ v) / np.linalg.norm(K @ v))
    assert errs[1] < 1e-5 and errs[1] < errs[0] / 50
    assert abs(K - K.T).max() < 1e-10 * abs(K).max()


def test_tension_through_the_law_path_is_the_area_path(small_halfspace):
    """psi = s lambda_s lambda_theta, run through the general stretch terms,
    gives the area terms of the paper's surface tension."""
    hs = small_halfspace
    x = regular_state(hs, 3)
    g, H = hs.surface.law_terms(x, SurfaceLaw(hs.s), hs.n_dofs)
    assert np.allclose(g, hs.s * hs.surface.area_gradient(x, hs.n_dofs), rtol=1e-10, atol=1e-12)
    assert np.allclose(H, hs.s * hs.surface.local_hessians(x), rtol=1e-10, atol=1e-12)
    e = SurfaceLaw(hs.s).energy(*hs.surface.strains(x))
    assert np.sum(hs.surface.reference_density() * e) == pytest.approx(hs.s * hs.surface.area_change(x),
                                                                       rel=1e-10)


@pytest.mark.parametrize("bad", [dict(areal_modulus=-0.1), dict(skin=float("nan"))])
def test_negative_or_nan_moduli_are_refused(bad):
    with pytest.raises(ValueError, match="must be >= 0"):
        HalfSpace(2.0, SMALL, surface_elasticity=bad)
