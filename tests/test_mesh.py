import numpy as np
import pytest

from contactst.solver.mesh import MeshOptions, graded_halfspace, ring_radii


def test_mesh_is_valid_and_self_similar():
    opts = MeshOptions(q=1.05)
    p, t, far, L = graded_halfspace(opts, s=0.0)
    a, b, c = (p[:, t[k]] for k in range(3))
    area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    assert area2.min() > 0
    # the cells tile the polygon inscribed in the quarter disc
    theta = np.arctan2(-p[1, far], p[0, far])
    polygon = 0.5 * L ** 2 * np.sum(np.sin(np.diff(np.sort(theta))))
    assert 0.5 * area2.sum() == pytest.approx(polygon, rel=1e-12)
    rho = ring_radii(opts, L)
    fine = rho[rho <= opts.r_fine]
    np.testing.assert_allclose(fine[1:] / fine[:-1], opts.q, rtol=1e-12)
    assert rho[-1] == L and np.all(np.diff(rho) > 0)
    assert np.all(p[1] <= 0) and np.all(p[0] >= 0)


def test_default_domain_radius_grows_with_s():
    assert MeshOptions().resolved_domain_radius(100.0) >= 50 * 100.0
    assert MeshOptions().resolved_domain_radius(0.0) >= 200.0


@pytest.mark.parametrize("bad", [dict(q=1.0), dict(q=0.9), dict(r_inner=0.0), dict(r_fine=1e5)])
def test_bad_mesh_options_are_refused(bad):
    with pytest.raises(ValueError):
        graded_halfspace(MeshOptions(**bad), 0.0)


def test_a_band_returns_to_q_past_its_end_and_keeps_its_rings_before():
    band = MeshOptions(q=1.06, r_fine=3.5, q_outer=1.01, grade_start=1.3, grade_end=1.7)
    back = MeshOptions(q=1.06, r_fine=3.5, q_outer=1.01, grade_start=1.3, grade_end=1.7,
                       return_start=1.9, return_end=2.3)
    L = band.resolved_domain_radius(0.0)
    rb, rr = ring_radii(band, L), ring_radii(back, L)
    # the same rings out to return_start: a march bonds the same surface nodes
    inside = rb[rb <= 1.9]
    np.testing.assert_array_equal(rr[:inside.size], inside)
    ratio = rr[1:] / rr[:-1]
    between = (rr[:-1] > 1.7) & (rr[:-1] < 1.9)
    np.testing.assert_allclose(ratio[between], 1.01, rtol=1e-12)
    past = (rr[:-1] >= 2.3) & (rr[1:] <= 3.5)
    np.testing.assert_allclose(ratio[past], 1.06, rtol=1e-12)
    assert np.all(np.abs(np.diff(ratio[(rr[:-1] > 1.9) & (rr[:-1] < 2.3)])) < 0.02)
    assert rr.size < rb.size - 40


@pytest.mark.parametrize("bad", [dict(return_start=1.9), dict(return_start=1.5, return_end=2.0),
                                 dict(return_start=2.3, return_end=1.9)])
def test_bad_band_returns_are_refused(bad):
    opts = MeshOptions(q_outer=1.01, grade_start=1.3, grade_end=1.7, **bad)
    with pytest.raises(ValueError):
        ring_radii(opts, 200.0)
