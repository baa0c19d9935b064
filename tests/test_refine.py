"""Mesh refinement near the contact line (solver/refine.py): conforming,
area-preserving, top surface untouched or halved, and the state transfer to
the refined mesh exact (nested P2/P1 spaces)."""

from collections import Counter

import numpy as np

from contactst.solver import MeshOptions
from contactst.solver.halfspace import HalfSpace
from contactst.solver.refine import bisect_fans, node_map, refine_cells, transfer

COARSE = MeshOptions(q=1.15)


def _edges(tri):
    c = Counter()
    for t in tri.T:
        for k in range(3):
            i, j = t[k], t[(k + 1) % 3]
            c[(min(i, j), max(i, j))] += 1
    return c


def _areas(p, t):
    p0, p1, p2 = (p[:, t[k]] for k in range(3))
    return 0.5 * ((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]))


def test_refinements_are_conforming_and_keep_the_domain():
    hs = HalfSpace(10.0, COARSE)
    p, t = hs.mesh.p, hs.mesh.t
    top = np.nonzero((p[1] == 0) & (p[0] > 1.0) & (p[0] < 2.0))[0]
    for P, T in (bisect_fans(p, t, top),
                 refine_cells(p, t, np.nonzero(np.isin(t, top[:2]).any(axis=0))[0])):
        assert np.all(_areas(P, T) > 0)
        np.testing.assert_allclose(_areas(P, T).sum(), np.abs(_areas(p, t)).sum(), rtol=1e-13)
        ce = _edges(T)
        assert max(ce.values()) == 2
        # boundary edges: the old ones, some of them halved
        assert sum(v == 1 for v in ce.values()) >= sum(v == 1 for v in _edges(t).values())
        np.testing.assert_array_equal(P[:, :p.shape[1]], p)  # old vertices keep their index


def test_transfer_to_a_refined_mesh_is_exact():
    hs = HalfSpace(10.0, COARSE)
    X = hs.X
    rng = np.random.default_rng(0)
    x = np.zeros(hs.n_dofs)
    # A smooth displacement (quadratic in r, z near the surface, zero on the
    # axis for u_r), and a pressure linear in r, z: both exact in P2 / P1.
    c = rng.normal(size=6) * 1e-2
    r, z = X
    damp = np.exp(-(r ** 2 + z ** 2) / 4)
    x[:hs.n_nodes] = (c[0] * r + c[1] * r * z) * damp
    x[hs.n_nodes:2 * hs.n_nodes] = (c[2] + c[3] * r ** 2 + c[4] * z) * damp
    x[hs.fixed_dofs] = 0.0
    p = hs.mesh.p
    x[2 * hs.n_nodes:] = c[5] * (p[0] - p[1])
    top = np.nonzero((p[1] == 0) & (p[0] > 1.0) & (p[0] < 2.0))[0]
    cells = np.nonzero(np.isin(hs.mesh.t, top[:3]).any(axis=0))[0]
    P, T = refine_cells(p, hs.mesh.t, cells)
    new = HalfSpace(10.0, COARSE, arrays=(P, T, hs.far_vertices, hs.domain_radius))
    y = transfer(hs, x, new)
    # the field is the same function: the same surface area, the same
    # stored energy up to quadrature (order 4 on a rational integrand)
    assert abs(new.area_change(y) / hs.area_change(x) - 1) < 1e-9
    assert abs(new.stored_energy(y) / hs.stored_energy(x) - 1) < 1e-6
    # old surface nodes are found again, with their displacements
    old = hs.surface_nodes
    idx = node_map(hs.X, new.X, old)
    np.testing.assert_allclose(y[idx], x[old], atol=1e-14)
    np.testing.assert_allclose(y[idx + new.n_nodes], x[old + hs.n_nodes], atol=1e-14)


def test_nodal_jacobian_of_a_homogeneous_stretch():
    # u_r = a r, u_z = b z: J = (1 + a)(1 + b)(1 + a) at every node,
    # (1 + a)(1 + b) in the plane.
    hs = HalfSpace(10.0, COARSE)
    a, b = 0.1, -0.3
    x = np.zeros(hs.n_dofs)
    x[:hs.n_nodes] = a * hs.X[0]
    x[hs.n_nodes:2 * hs.n_nodes] = b * hs.X[1]
    np.testing.assert_allclose(hs.bulk.nodal_jacobian(x), (1 + a) * (1 + b), rtol=1e-12)
    assert abs(hs.bulk.min_nodal_jacobian(x) - (1 + a) ** 2 * (1 + b)) < 1e-12
