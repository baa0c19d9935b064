"""Current-configuration remesh of the tip (solver/remesh.py): the inverse map
returns known reference points, and the transfer to the remeshed mesh
reproduces a field that lies in the space (quadratic u, linear p) exactly at
every new node, keeps the top surface on z = 0 and its current area, and
gives a conforming mesh that covers the old domain."""

from collections import Counter

import numpy as np
import pytest

from contactst.solver import MeshOptions
from contactst.solver.halfspace import HalfSpace
from contactst.solver.remesh import (RemeshOptions, invert, map_nodes, p2_shape, remesh_tip,
                                     select_patch, transfer)

pytest.importorskip("triangle")
COARSE = MeshOptions(q=1.15)


def _u(X):
    """A smooth large deformation, quadratic in (r, z): u_r = 0 on the axis."""
    r, z = X
    return np.array([0.1 * r + 0.05 * r * z, 0.1 * r * r - 0.05 * z * z + 0.2 * z])


def _setup():
    hs = HalfSpace(10.0, COARSE)
    n, p = hs.n_nodes, hs.mesh.p
    x = np.zeros(hs.n_dofs)
    x[:n], x[n:2 * n] = _u(hs.X)
    x[2 * n:] = 0.3 * p[0] - 0.2 * p[1]
    x[hs.fixed_dofs] = 0.0  # the axis and the far arc, far from the patch
    sv = hs.surface_nodes[hs.surface_nodes < p.shape[1]]
    cl = sv[np.argmin(np.abs(p[0, sv] - 1.5))]
    return hs, x, sv[p[0, sv] <= p[0, cl]]


def test_p2_shape_functions():
    rng = np.random.default_rng(0)
    xi, eta = rng.random(20) * 0.5, rng.random(20) * 0.5
    N, dxi, deta = p2_shape(xi, eta)
    np.testing.assert_allclose(N.sum(axis=0), 1.0, atol=1e-14)
    h = 1e-6
    np.testing.assert_allclose(dxi, (p2_shape(xi + h, eta)[0] - p2_shape(xi - h, eta)[0]) / (2 * h),
                               atol=1e-8)
    np.testing.assert_allclose(deta, (p2_shape(xi, eta + h)[0] - p2_shape(xi, eta - h)[0]) / (2 * h),
                               atol=1e-8)


def test_inverse_map_returns_known_reference_points():
    hs, x, bonded = _setup()
    xc = hs.positions(x, bonded[-1:])[0]
    cells = select_patch(hs, x, xc, 0.4)
    p, t = hs.mesh.p, hs.mesh.t[:, cells]
    lam = np.random.default_rng(1).dirichlet([2, 2, 2], size=cells.size).T
    X_true = sum(lam[k] * p[:, t[k]] for k in range(3))
    X, found, outside = invert(hs, x, cells, X_true + _u(X_true))
    np.testing.assert_allclose(X, X_true, atol=1e-12)
    np.testing.assert_array_equal(found, cells)
    assert outside.max() == 0.0


def test_transfer_to_the_remeshed_tip_is_exact_for_fields_in_the_space():
    hs, x, bonded = _setup()
    arrays, patch, log = remesh_tip(hs, x, bonded, RemeshOptions(radius=0.4, h=0.05, fan=6))
    new = HalfSpace(10.0, COARSE, arrays=arrays)
    assert log["new_cells"] > log["patch_cells"]
    P, T = new.mesh.p, new.mesh.t
    p0, p1, p2 = (P[:, T[k]] for k in range(3))
    area = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0])
    q0, q1, q2 = (hs.mesh.p[:, hs.mesh.t[k]] for k in range(3))
    area_old = (q1[0] - q0[0]) * (q2[1] - q0[1]) - (q1[1] - q0[1]) * (q2[0] - q0[0])
    np.testing.assert_allclose(np.abs(area).sum(), np.abs(area_old).sum(), rtol=1e-12)
    edges = Counter()
    for c in T.T:
        for k in range(3):
            edges[tuple(sorted((c[k], c[(k + 1) % 3])))] += 1
    assert max(edges.values()) == 2  # conforming
    xn = transfer(hs, x, new, patch)
    m = new.n_nodes
    free = np.ones(2 * m, dtype=bool)
    free[new.fixed_dofs[new.fixed_dofs < 2 * m]] = False
    u = _u(new.X)
    np.testing.assert_allclose(xn[:2 * m][free], np.concatenate(u)[free], atol=1e-12)
    np.testing.assert_allclose(xn[2 * m:], 0.3 * P[0] - 0.2 * P[1], atol=1e-12)
    # the top surface: still on z = 0 in the reference, more nodes on it,
    # and its current shape (area) unchanged
    assert np.all(new.X[1, new.surface_nodes] == 0.0)
    assert new.surface_nodes.size > hs.surface_nodes.size
    np.testing.assert_allclose(new.surface.area(xn), hs.surface.area(x), rtol=1e-12)
    # the bonded nodes are still there, at their reference positions
    kept = map_nodes(hs.X, new.X, bonded)
    np.testing.assert_array_equal(new.X[:, kept], hs.X[:, bonded])
