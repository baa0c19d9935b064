"""Angular refinement of the cells around chosen vertices (contact-line fans).

Why (issue 6, docs/past-equator-notes.md).  Near the contact line the
deformation is, to leading order, a map homogeneous of degree one about the
contact line: F depends on the polar angle around it, not on the distance.
The bonded side is not stretched along the sphere, the free side meets the
sphere at the Young angle, so the gel's half-plane wedge of the reference
is squeezed into a wedge of 180 deg - alpha (alpha the air wedge, ~90 deg at
the equator, ~140 deg at W/sigma = 1.8), non-uniformly in angle.  What a P2
element at the contact line must follow is therefore F's variation across
the angle it spans.  The graded mesh is self-similar: refining it (smaller
q) shrinks the cells but keeps the fan angles at every surface vertex (90,
45, 45 deg), so it cannot help.  Bisecting the fan can: every cell that has
the vertex is split from it to the midpoint of the opposite edge, halving
its angle there.

The split edges are interior, so the neighbours across them get the
midpoint too: a cell with one marked edge is bisected (green), with two is
split into three (blue), with three into four (red).  That closes the mesh
conformingly without propagating further.  The top surface (z = 0) is
never split: its nodes, their order and the bonded set stay as they are.

Transfer of a state to the refined mesh is exact: the spaces are nested
(straight-sided reference cells, every new cell inside an old one), so the
old P2 displacement and P1 pressure are reproduced by interpolation at the
new nodes (Basis.probes of the old basis).
"""

from __future__ import annotations

import numpy as np


def bisect_fans(points: np.ndarray, tri: np.ndarray, vertices) -> tuple[np.ndarray, np.ndarray]:
    """Points (2, N') and triangles (3, M') with the fans of `vertices` bisected.

    Old vertices keep their indices (new ones are appended), so boundary index
    sets built on the old mesh stay valid.  Triangles are counter-clockwise."""
    vertices = np.unique(np.atleast_1d(vertices))
    t = tri.T  # (M, 3)
    # Local edge k of a cell is opposite its vertex k: (t[(k+1)%3], t[(k+2)%3]).
    marked = set()
    for k in range(3):
        hit = np.isin(t[:, k], vertices)
        a, b = t[hit, (k + 1) % 3], t[hit, (k + 2) % 3]
        for i, j in zip(a, b):
            if not (points[1, i] == 0.0 and points[1, j] == 0.0):  # never split the surface
                marked.add((min(i, j), max(i, j)))
    return split_edges(points, tri, marked)


def refine_cells(points: np.ndarray, tri: np.ndarray, cells) -> tuple[np.ndarray, np.ndarray]:
    """Red refinement of `cells` (every edge halved, the top surface's too),
    closed conformingly by green/blue splits of their neighbours."""
    t = tri.T[np.atleast_1d(cells)]
    marked = {(min(c[k], c[(k + 1) % 3]), max(c[k], c[(k + 1) % 3])) for c in t for k in range(3)}
    return split_edges(points, tri, marked)


def split_edges(points: np.ndarray, tri: np.ndarray, marked: set) -> tuple[np.ndarray, np.ndarray]:
    """Halve the `marked` edges (pairs (i, j), i < j) and split every cell
    with 1, 2 or 3 halved edges into 2, 3 or 4 (no further propagation)."""
    t = tri.T
    mid = {}
    new_pts = [points]
    n = points.shape[1]
    for e in sorted(marked):
        mid[e] = n + len(mid)
        p = 0.5 * (points[:, e[0]] + points[:, e[1]])
        if points[0, e[0]] == 0.0 and points[0, e[1]] == 0.0:
            p[0] = 0.0  # exactly on the axis
        if points[1, e[0]] == 0.0 and points[1, e[1]] == 0.0:
            p[1] = 0.0  # exactly on the top surface
        new_pts.append(p[:, None])
    P = np.hstack(new_pts)
    out = []
    for c in t:
        m = [mid.get((min(c[(k + 1) % 3], c[(k + 2) % 3]), max(c[(k + 1) % 3], c[(k + 2) % 3])))
             for k in range(3)]  # m[k]: midpoint of the edge opposite local vertex k
        nm = sum(x is not None for x in m)
        if nm == 0:
            out.append(c)
        elif nm == 1:
            k = next(i for i in range(3) if m[i] is not None)
            v0, v1, v2 = c[k], c[(k + 1) % 3], c[(k + 2) % 3]
            out += [[v0, v1, m[k]], [v0, m[k], v2]]
        elif nm == 2:
            k = next(i for i in range(3) if m[i] is None)  # the unmarked edge is opposite c[k]
            v0, v1, v2 = c[k], c[(k + 1) % 3], c[(k + 2) % 3]
            m1, m2 = m[(k + 1) % 3], m[(k + 2) % 3]  # on edges (v2, v0) and (v0, v1)
            # corner at v0, then the quadrilateral (m2, v1, v2, m1) cut along
            # its shorter diagonal
            out.append([v0, m2, m1])
            d1 = np.hypot(*(P[:, m2] - P[:, v2]))
            d2 = np.hypot(*(P[:, v1] - P[:, m1]))
            if d1 <= d2:
                out += [[m2, v1, v2], [m2, v2, m1]]
            else:
                out += [[m2, v1, m1], [v1, v2, m1]]
        else:
            v0, v1, v2 = c
            out += [[v0, m[2], m[1]], [m[2], v1, m[0]], [m[1], m[0], v2], [m[0], m[1], m[2]]]
    T = np.array(out, dtype=np.int64).T
    p0, p1, p2 = (P[:, T[k]] for k in range(3))
    area2 = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0])
    flip = area2 < 0
    T[1, flip], T[2, flip] = T[2, flip].copy(), T[1, flip].copy()
    return P, T


def surface_vertices_between(points: np.ndarray, r0: float, r1: float) -> np.ndarray:
    """Indices of the top-surface vertices with r0 <= r <= r1."""
    return np.nonzero((points[1] == 0.0) & (points[0] >= r0) & (points[0] <= r1))[0]


def _evaluate_in_parents(basis, values: np.ndarray, pts: np.ndarray, parents: np.ndarray):
    """The old finite element function `values` of `basis` at the points
    `pts` (2, M), each evaluated in the given old cell (no point location at
    the points themselves: they may lie on the boundary)."""
    local = basis.mapping.invF(pts[:, :, None], tind=parents)
    out = np.zeros(pts.shape[1])
    for k in range(basis.Nbfun):
        phi = basis.elem.gbasis(basis.mapping, local, k, tind=parents)[0]
        out += np.asarray(phi).reshape(-1) * values[basis.element_dofs[k, parents]]
    return out


def transfer(hs_old, x_old: np.ndarray, hs_new) -> np.ndarray:
    """The state x_old of hs_old interpolated at the nodes of hs_new (exact
    when hs_new's mesh is a refinement of hs_old's: nested P2/P1 spaces).

    Each new cell is located in the old mesh by its centroid (strictly
    inside its parent), and its nodes are evaluated in that parent."""
    b_old, b_new = hs_old.bulk, hs_new.bulk
    n2, n2n = b_old.n_nodes, b_new.n_nodes
    mesh_new = hs_new.mesh
    centroids = mesh_new.p[:, mesh_new.t].mean(axis=1)          # (2, E)
    parents = hs_old.mesh.element_finder()(*centroids)
    ed = b_new.ub.element_dofs                                   # (6, E)
    pts = hs_new.X[:, ed].reshape(2, -1)
    par = np.tile(parents, ed.shape[0])
    x = np.empty(hs_new.n_dofs)
    for comp in range(2):
        vals = _evaluate_in_parents(b_old.ub, x_old[comp * n2:(comp + 1) * n2], pts, par)
        x[comp * n2n + ed.ravel()] = vals
    pd = b_new.pb.element_dofs                                   # (3, E)
    vals = _evaluate_in_parents(b_old.pb, x_old[2 * n2:], mesh_new.p[:, pd].reshape(2, -1),
                                np.tile(parents, pd.shape[0]))
    x[2 * n2n + pd.ravel()] = vals
    x[hs_new.fixed_dofs] = 0.0  # axis (u_r) and far arc: exactly zero
    return x


def node_map(X_old: np.ndarray, X_new: np.ndarray, nodes_old: np.ndarray) -> np.ndarray:
    """Indices in X_new of the nodes `nodes_old` of X_old (same coordinates)."""
    key = {(float(a), float(b)): i for i, (a, b) in enumerate(X_new.T)}
    return np.array([key[(float(X_old[0, n]), float(X_old[1, n]))] for n in nodes_old], dtype=int)
