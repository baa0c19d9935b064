"""Surface elasticity (solver/surface_stress.py) against geometry: the energy
of a known uniform stretch, and the law s lambda_s lambda_theta as the paper's
surface tension.  Residual and tangent as derivatives: tests/test_kernels.py."""

import numpy as np
import pytest

from contactst.solver.halfspace import HalfSpace
from contactst.solver.mesh import MeshOptions
from contactst.solver.surface_stress import SurfaceLaw

SMALL = MeshOptions(q=1.15, r_inner=0.01, domain_radius=20.0)
LAWS = [dict(areal_modulus=0.7), dict(skin=0.3), dict(areal_modulus=0.2, skin=0.5)]


@pytest.fixture(scope="module", params=LAWS, ids=lambda d: ",".join(d))
def elastic_surface(request):
    return HalfSpace(2.0, SMALL, surface_elasticity=request.param)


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


def test_cone_stretches_along_the_surface_only(elastic_surface):
    """A cone z = -c (r0 - r) for r < r0, flat beyond (exact for P2 edges):
    lambda_s = sqrt(1 + c^2), lambda_theta = 1 on the cone, so a law that
    swapped its two stretches would fail here."""
    hs = elastic_surface
    c, n = 0.8, hs.n_nodes
    nodes = hs.surface_nodes
    vertices = nodes[nodes < hs.mesh.p.shape[1]]
    r0 = hs.X[0, vertices][np.argmin(abs(hs.X[0, vertices] - 2.0))]
    x = hs.reference_state()
    x[n + nodes] = -c * np.clip(r0 - hs.X[0, nodes], 0, None)
    lam, law = np.sqrt(1 + c ** 2), hs.law
    psi = (hs.s * (lam - 1) + 0.5 * law.areal_modulus * (lam - 1) ** 2
           + 0.5 * law.skin * (lam ** 2 + lam ** -2 - 2))
    assert hs.surface_energy(x) == pytest.approx(np.pi * r0 ** 2 * psi, rel=1e-10)


def test_tension_through_the_law_path_is_the_area_path(small_halfspace):
    """psi = s lambda_s lambda_theta, run through the general stretch terms,
    gives the area terms of the paper's surface tension."""
    hs = small_halfspace
    x = 1e-2 * np.random.default_rng(3).standard_normal(hs.n_dofs)
    x[:hs.n_nodes] *= hs.X[0] / (1 + hs.X[0])
    g = hs.surface.law_gradient(x, SurfaceLaw(hs.s), hs.n_dofs)
    H = hs.surface.law_hessians(x, SurfaceLaw(hs.s))
    assert np.allclose(g, hs.s * hs.surface.area_gradient(x, hs.n_dofs), rtol=1e-10, atol=1e-12)
    assert np.allclose(H, hs.s * hs.surface.local_hessians(x), rtol=1e-10, atol=1e-12)
    e = SurfaceLaw(hs.s).energy(*hs.surface.strains(x))
    assert np.sum(hs.surface.reference_density() * e) == pytest.approx(hs.s * hs.surface.area_change(x),
                                                                       rel=1e-10)


@pytest.mark.parametrize("bad", [dict(areal_modulus=-0.1), dict(skin=float("nan"))])
def test_negative_or_nan_moduli_are_refused(bad):
    with pytest.raises(ValueError, match="must be >= 0"):
        HalfSpace(2.0, SMALL, surface_elasticity=bad)
