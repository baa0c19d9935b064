"""Current-configuration remesh of the contact-line tip ("pull-back remeshing").

Why (issue 6, docs/past-equator-notes.md, section 9).  Past the equator the
free surface just ahead of the contact line is stretched several-fold, so
cells that are isotropic in the reference are slivers in the current
configuration, and one rolled edge covers 8-14 deg of phi.  Refining the
reference (refine.py) only squeezes more slivers into the wedge.  Here the
cells are made where the deformation is: in the current configuration.

A state is the map X -> x = X + u(X) (P2 on straight reference cells) and
the pressure (P1).  For a patch of cells around the contact line:

1. the patch's boundary (old vertices and edges, so the rest of the mesh is
   untouched and stays conforming) is drawn in the current configuration,
   and the free-surface edges inside the patch ahead of the contact line are
   split at points chosen by current arc length (their reference positions
   by the old surface edge's own quadratic map: exactly on z = 0);
2. Triangle meshes the patch in the current configuration, graded from
   size h at the contact line;
3. every new interior vertex gets its reference position by inverting the
   old map: Newton in the curved P2 image of each old patch cell
   (`invert`), the cell whose local coordinates come out inside wins;
4. the new reference mesh (straight cells: skinny in the reference, good in
   the current configuration) is checked (all cells positively oriented in
   the reference) and handed to HalfSpace(arrays=...) unchanged: the
   total-Lagrangian machinery does not know it was remeshed;
5. u and p are transferred by evaluating the old fields at the new nodes'
   reference positions (`transfer`): nodes that already existed keep their
   values bit for bit; a new cell that lies inside one old cell reproduces
   the old field exactly (P2 restricted to a sub-triangle is P2), one that
   straddles old edges interpolates it.

The bonded set is kept: the bonded surface edges are patch boundary that is
never split, so the bonded nodes keep their reference positions and their
offsets on the sphere.  Triangle is the optional extra `remesh`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .contact import sphere_centre
from .halfspace import HalfSpace


@dataclass(frozen=True)
class RemeshOptions:
    """Options of the tip remesh (lengths in R, in the current configuration).

    max_tries:  remeshes per contact step after a failed roll (back to the
                last accepted state, remesh, roll again).
    radius:     the patch: cells with a vertex within this distance of the
                contact line.
    h:          target edge length at the contact line.
    grade:      the target length grows as h + grade * distance.
    min_angle:  Triangle's quality bound (deg).
    j_trigger:  remesh before a roll when the accepted state's min nodal J in
                the patch is below this (None: never for that reason).
    edge_max:   remesh before a roll when the next free surface edge is
                longer than this (None: never for that reason).
    fan:        0, or the number of cells forced into the fan of the next
                surface vertex (the one rolled next: its fan is squeezed
                from 180 deg to the gel's wedge angle by the roll): points on
                a half circle around it (radius fan_radius times its shorter
                surface edge), and as many per degree in the contact line's
                own wedge.
    split_bonded: split the bonded surface edges in the patch too (the
                last rolled edges are long: a small cell on a long edge that
                may not be split is a sliver).  The new nodes are bonded
                where they are (on the old P2 edge, which is on the sphere
                to the P2 chord error).
    space:      'current' (the above), or 'reference': a polar mesh about
                the contact line in the reference (rings from h_ref, ratio
                ring_ratio, n_angles angles clustered at the free surface
                and at the bond), for a map that varies fast in the
                reference angle there.
    """

    max_tries: int = 2
    radius: float = 0.3
    h: float = 0.03
    grade: float = 0.5
    min_angle: float = 28.0
    j_trigger: float | None = 0.3
    edge_max: float | None = 0.06
    fan: int = 0
    fan_radius: float = 0.5
    split_bonded: bool = True
    space: str = "current"
    h_ref: float = 0.004
    ring_ratio: float = 1.5
    n_angles: int = 12


# --- P2 / P1 on the reference triangle (skfem's node order: vertices, then
# the edges (0, 1), (1, 2), (0, 2)) ---------------------------------------------

def p2_shape(xi: np.ndarray, eta: np.ndarray):
    """Values (6, ...) and derivatives d/dxi, d/deta (6, ...) of the P2 basis."""
    l0, l1, l2 = 1.0 - xi - eta, xi, eta
    N = np.array([l0 * (2 * l0 - 1), l1 * (2 * l1 - 1), l2 * (2 * l2 - 1),
                  4 * l0 * l1, 4 * l1 * l2, 4 * l0 * l2])
    zero = np.zeros_like(xi)
    dxi = np.array([-(4 * l0 - 1), 4 * l1 - 1, zero, 4 * (l0 - l1), 4 * l2, -4 * l2])
    deta = np.array([-(4 * l0 - 1), zero, 4 * l2 - 1, -4 * l1, 4 * l1, 4 * (l0 - l2)])
    return N, dxi, deta


def _cell_data(hs: HalfSpace, x: np.ndarray, cells: np.ndarray):
    """Current positions (2, 6, C) of the P2 nodes of `cells`, and the
    reference vertices (2, 3, C)."""
    ed = hs.bulk.ub.element_dofs[:, cells]                      # (6, C)
    n = hs.n_nodes
    cur = np.array([hs.X[0, ed] + x[ed], hs.X[1, ed] + x[ed + n]])
    ref = hs.mesh.p[:, hs.mesh.t[:, cells]]
    return cur, ref


def invert(hs: HalfSpace, x: np.ndarray, cells: np.ndarray, targets: np.ndarray,
           tol: float = 1e-9, iters: int = 30):
    """Reference positions (2, M) of the current points `targets` (2, M):
    for every point and every candidate old cell, Newton on the cell's P2 map
    x(xi, eta) = target; the cell whose local coordinates come out inside it
    (largest smallest barycentric) wins.  Points found in no cell (they lie
    between a curved old edge and its chord) take the best cell with their
    local coordinates clamped into it.  Returns X, the winning cell, and
    the amount by which each point was outside (0 when found)."""
    cur, ref = _cell_data(hs, x, cells)
    M, C = targets.shape[1], cells.size
    xi = np.full((M, C), 1 / 3)
    eta = np.full((M, C), 1 / 3)
    tx, tz = targets[0][:, None], targets[1][:, None]
    ok = np.ones((M, C), dtype=bool)
    for _ in range(iters):
        N, dxi, deta = p2_shape(xi, eta)                         # (6, M, C)
        fx = np.einsum("amc,ac->mc", N, cur[0]) - tx
        fz = np.einsum("amc,ac->mc", N, cur[1]) - tz
        a = np.einsum("amc,ac->mc", dxi, cur[0])
        b = np.einsum("amc,ac->mc", deta, cur[0])
        c = np.einsum("amc,ac->mc", dxi, cur[1])
        d = np.einsum("amc,ac->mc", deta, cur[1])
        det = a * d - b * c
        good = np.abs(det) > 1e-300
        det = np.where(good, det, 1.0)
        dxi_ = np.where(good, (d * fx - b * fz) / det, 0.0)
        deta_ = np.where(good, (-c * fx + a * fz) / det, 0.0)
        xi = np.clip(xi - dxi_, -2.0, 3.0)
        eta = np.clip(eta - deta_, -2.0, 3.0)
        if max(np.abs(dxi_).max(), np.abs(deta_).max()) < 1e-14:
            break
    N, _, _ = p2_shape(xi, eta)
    res = np.hypot(np.einsum("amc,ac->mc", N, cur[0]) - tx,
                   np.einsum("amc,ac->mc", N, cur[1]) - tz)
    ok &= res < tol * max(1.0, float(np.abs(targets).max()))
    lam = np.minimum(np.minimum(xi, eta), 1 - xi - eta)
    score = np.where(ok, lam, -np.inf)
    best = np.argmax(score, axis=1)
    rows = np.arange(M)
    outside = np.maximum(-score[rows, best], 0.0)
    found = np.isfinite(score[rows, best])
    if not found.all():
        raise ValueError(f"{np.sum(~found)} remesh points are in no patch cell")
    bxi, beta = xi[rows, best], eta[rows, best]
    # clamp the few that lie just outside (between a curved edge and its chord)
    bxi, beta = np.clip(bxi, 0, 1), np.clip(beta, 0, 1)
    s = bxi + beta
    over = s > 1
    bxi[over], beta[over] = bxi[over] / s[over], beta[over] / s[over]
    r = ref[:, :, best]                                          # (2, 3, M)
    X = r[:, 0] + bxi * (r[:, 1] - r[:, 0]) + beta * (r[:, 2] - r[:, 0])
    return X, cells[best], outside


def evaluate(hs: HalfSpace, x: np.ndarray, X: np.ndarray, cells: np.ndarray):
    """u (2, M) (P2) and p (M,) (P1) of the state x at the reference points
    X (2, M), each in the given cell (points on the cell's boundary are fine)."""
    p, t = hs.mesh.p, hs.mesh.t[:, cells]
    v0, v1, v2 = p[:, t[0]], p[:, t[1]], p[:, t[2]]
    e1, e2, w = v1 - v0, v2 - v0, X - v0
    det = e1[0] * e2[1] - e1[1] * e2[0]
    xi = (w[0] * e2[1] - w[1] * e2[0]) / det
    eta = (e1[0] * w[1] - e1[1] * w[0]) / det
    N, _, _ = p2_shape(xi, eta)                                  # (6, M)
    ed = hs.bulk.ub.element_dofs[:, cells]
    n = hs.n_nodes
    u = np.array([np.sum(N * x[ed], axis=0), np.sum(N * x[ed + n], axis=0)])
    pd = hs.bulk.pb.element_dofs[:, cells] + 2 * n
    L = np.array([1 - xi - eta, xi, eta])
    return u, np.sum(L * x[pd], axis=0)


def locate(hs: HalfSpace, cells: np.ndarray, X: np.ndarray):
    """The cell of `cells` that holds each reference point (largest smallest
    barycentric coordinate; a point on a shared edge takes either)."""
    p, t = hs.mesh.p, hs.mesh.t[:, cells]
    v0, v1, v2 = p[:, t[0]], p[:, t[1]], p[:, t[2]]           # (2, C)
    e1, e2 = v1 - v0, v2 - v0
    det = e1[0] * e2[1] - e1[1] * e2[0]
    w0 = X[0][:, None] - v0[0][None]
    w1 = X[1][:, None] - v0[1][None]
    xi = (w0 * e2[1] - w1 * e2[0]) / det
    eta = (e1[0] * w1 - e1[1] * w0) / det
    lam = np.minimum(np.minimum(xi, eta), 1 - xi - eta)
    best = np.argmax(lam, axis=1)
    worst = lam[np.arange(X.shape[1]), best]
    if worst.min() < -1e-9:
        raise ValueError(f"a new node lies outside the patch (barycentric {worst.min():.2e})")
    return cells[best]


def transfer(hs_old: HalfSpace, x_old: np.ndarray, hs_new: HalfSpace, patch: np.ndarray,
             tol: float = 1e-9) -> np.ndarray:
    """The state x_old of hs_old at the nodes of hs_new: copied where a node
    was there before (same reference position), else evaluated in the old
    patch cell that holds the node's reference position."""
    X_old, X_new = hs_old.X, hs_new.X
    n_old, n_new = hs_old.n_nodes, hs_new.n_nodes
    dist, idx = cKDTree(X_old.T).query(X_new.T)
    same = dist <= tol * np.maximum(1.0, np.hypot(*X_new))
    x = np.zeros(hs_new.n_dofs)
    x[:n_new][same] = x_old[idx[same]]
    x[n_new:2 * n_new][same] = x_old[n_old + idx[same]]
    new = np.nonzero(~same)[0]
    if new.size:
        cells = locate(hs_old, patch, X_new[:, new])
        u, _ = evaluate(hs_old, x_old, X_new[:, new], cells)
        x[new], x[n_new + new] = u[0], u[1]
    P_old, P_new = hs_old.mesh.p, hs_new.mesh.p
    dist, idx = cKDTree(P_old.T).query(P_new.T)
    same = dist <= tol * np.maximum(1.0, np.hypot(*P_new))
    x[2 * n_new:][same] = x_old[2 * n_old + idx[same]]
    new = np.nonzero(~same)[0]
    if new.size:
        cells = locate(hs_old, patch, P_new[:, new])
        _, pv = evaluate(hs_old, x_old, P_new[:, new], cells)
        x[2 * n_new + new] = pv
    x[hs_new.fixed_dofs] = 0.0
    return x


# --- the patch -------------------------------------------------------------------

def _edges_of(t: np.ndarray) -> np.ndarray:
    """(3C, 2) sorted vertex pairs of the cells' edges (local edges 01, 12, 20)."""
    e = np.concatenate([t[[0, 1]].T, t[[1, 2]].T, t[[2, 0]].T])
    return np.sort(e, axis=1)


def select_patch(hs: HalfSpace, x: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """Cells with a vertex within `radius` (current) of `centre`, closed so
    that the patch is a disc: cells with two edges on it are added, and so
    are the fans of vertices where the boundary pinches."""
    p, t = hs.mesh.p, hs.mesh.t
    nv = p.shape[1]
    pos = hs.positions(x, np.arange(nv))                       # vertices come first
    near = np.hypot(*(pos - centre).T) < radius
    mask = near[t].any(axis=0)
    cell_edges = _edges_of(t).reshape(3, -1, 2)                  # (3, E, 2)
    key = cell_edges[..., 0] * nv + cell_edges[..., 1]           # (3, E)
    for _ in range(20):
        keys_in = key[:, mask].ravel()
        u, c = np.unique(keys_in, return_counts=True)
        bnd = set(u[c == 1].tolist())
        # a cell outside with two of its edges on the boundary: add it
        hits = np.isin(key, list(bnd)) & ~mask[None]
        add = hits.sum(axis=0) >= 2
        # pinched boundary vertices (more than two boundary edges)
        b = np.array(sorted(bnd), dtype=np.int64)
        deg = np.bincount(np.concatenate([b // nv, b % nv]), minlength=nv)
        pinched = np.nonzero(deg > 2)[0]
        if pinched.size:
            add |= np.isin(t, pinched).any(axis=0) & ~mask
        if not add.any():
            break
        mask |= add
    return np.nonzero(mask)[0]


def _ccw(p: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The cells `t` (3, C) with their vertices in counter-clockwise order."""
    p0, p1, p2 = (p[:, t[k]] for k in range(3))
    cw = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]) < 0
    t = t.copy()
    t[1, cw], t[2, cw] = t[2, cw].copy(), t[1, cw].copy()
    return t


def _boundary_loop(t_patch: np.ndarray, nv: int) -> np.ndarray:
    """The patch boundary as one closed loop of vertex indices (counter-
    clockwise in the reference: the cells must be)."""
    directed = np.concatenate([t_patch[[0, 1]].T, t_patch[[1, 2]].T, t_patch[[2, 0]].T])
    und = np.sort(directed, axis=1)
    keys = und[:, 0] * nv + und[:, 1]
    u, c = np.unique(keys, return_counts=True)
    onb = np.isin(keys, u[c == 1])
    nxt = {int(a): int(b) for a, b in directed[onb]}
    if len(nxt) != int(onb.sum()):
        raise ValueError("the patch boundary is not a simple loop")
    start = next(iter(nxt))
    loop = [start]
    while True:
        v = nxt[loop[-1]]
        if v == start:
            break
        loop.append(v)
        if len(loop) > len(nxt):
            raise ValueError("the patch boundary is not a simple loop")
    if len(loop) != len(nxt):
        raise ValueError("the patch has holes or several pieces")
    return np.array(loop)


def _surface_split(hs: HalfSpace, x: np.ndarray, edge: np.ndarray, size, xc) -> tuple:
    """Split points of the surface edge (left, mid, right P2 nodes) by current
    arc length, with pieces of about `size(position)`, graded from the end
    nearer the contact line xc.  Returns the reference r and the current
    positions of the interior split points (in the edge's own order)."""
    xs = np.linspace(0.0, 1.0, 801)
    N = np.array([2 * (xs - 0.5) * (xs - 1), 4 * xs * (1 - xs), 2 * xs * (xs - 0.5)])
    pos = hs.positions(x, edge)                                 # (3, 2)
    curve = N.T @ pos                                           # (801, 2)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(curve, axis=0).T))])
    total = arc[-1]
    flip = np.hypot(*(pos[2] - xc)) < np.hypot(*(pos[0] - xc))
    if flip:                                                     # march from the near end
        curve, arc = curve[::-1], total - arc[::-1]
    cuts = [0.0]
    while True:
        here = curve[np.searchsorted(arc, cuts[-1]).clip(0, arc.size - 1)]
        step = float(size(here[None])[0])
        if cuts[-1] + 1.5 * step > total:
            break
        cuts.append(cuts[-1] + step)
    cuts = np.array(cuts[1:])       # the last piece is 0.5 to 1.5 times its size
    if cuts.size == 0:
        return np.zeros(0), np.zeros((0, 2))
    xi = np.interp(cuts, arc, xs if not flip else xs[::-1])
    if flip:
        xi = xi[::-1]
    r0, r1 = hs.X[0, edge[0]], hs.X[0, edge[2]]
    Nx = np.array([2 * (xi - 0.5) * (xi - 1), 4 * xi * (1 - xi), 2 * xi * (xi - 0.5)])
    return r0 + xi * (r1 - r0), Nx.T @ pos


def _triangulate(verts_cur, extra, seg, size, opts):
    """Triangle on the patch boundary (never split: -Y) and the extra points,
    refined to the size function."""
    import triangle
    q = f"q{opts.min_angle:g}Y"
    mesh = triangle.triangulate(dict(vertices=np.vstack([verts_cur, extra]), segments=seg),
                                "p" + q)
    for _ in range(6):
        V, T = mesh["vertices"], mesh["triangles"]
        cen = V[T].mean(axis=1)
        e1, e2 = V[T[:, 1]] - V[T[:, 0]], V[T[:, 2]] - V[T[:, 0]]
        area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
        amax = 0.433 * size(cen) ** 2
        if np.all(area <= 1.2 * amax):
            break
        mesh = triangle.triangulate(dict(vertices=V, segments=mesh["segments"], triangles=T,
                                         triangle_max_area=np.minimum(area, amax)), "rpa" + q)
    return mesh


def _fan_points(verts_cur, verts_ref, old_index, cl, r_cl, opts) -> np.ndarray:
    """Points (current) on half circles around the contact line and the next
    surface vertex, inside the gel (on the left of the loop, which runs
    along the top surface towards smaller r)."""
    nb = verts_cur.shape[0]
    i_cl = int(np.nonzero(old_index == cl)[0][0])
    out = []
    for i in (i_cl, (i_cl - 1) % nb):        # the contact line; the next vertex ahead
        if i != i_cl and not (verts_ref[i, 1] == 0.0 and verts_ref[i, 0] > r_cl):
            continue
        v = verts_cur[i]
        a_out = verts_cur[(i + 1) % nb] - v    # along the loop, onwards
        a_in = verts_cur[(i - 1) % nb] - v     # back along the loop
        rho = opts.fan_radius * min(np.hypot(*a_out), np.hypot(*a_in))
        ang0 = np.arctan2(a_out[1], a_out[0])
        span = (np.arctan2(a_in[1], a_in[0]) - ang0) % (2 * np.pi)  # the gel's side
        k = max(int(round(opts.fan * span / np.pi)), 1)
        for j in range(1, k):
            a = ang0 + span * j / k
            out.append(v + rho * np.array([np.cos(a), np.sin(a)]))
    return np.array(out).reshape(-1, 2)


def remesh_tip(hs: HalfSpace, x: np.ndarray, bonded: np.ndarray, opts: RemeshOptions):
    """The arrays (points, tri, far_vertices, L) of the remeshed half-space
    and the patch (old cell indices) and a log dict.  `bonded`: the bonded
    nodes, the contact line last.  Raises ValueError when the pulled-back
    mesh is not valid (a cell inverted in the reference)."""
    p, t = hs.mesh.p, hs.mesh.t
    nv = p.shape[1]
    cl = int(bonded[-1])
    xc = hs.positions(x, np.array([cl]))[0]
    patch = select_patch(hs, x, xc, opts.radius)
    loop = _boundary_loop(_ccw(p, t[:, patch]), nv)
    if opts.space == "reference":
        return _polar_tip(hs, patch, loop, cl, opts)
    pos_v = hs.positions(x, np.arange(nv))

    def size(at):
        return opts.h + opts.grade * np.hypot(*(np.atleast_2d(at) - xc).T)

    # The boundary in the current configuration, free-surface edges ahead of
    # the contact line split by current arc length.
    edge_of = {(int(e[0]), int(e[2])): e for e in hs.surface.edge_nodes}
    edge_of.update({(int(e[2]), int(e[0])): e for e in hs.surface.edge_nodes})
    bonded_set = set(int(b) for b in bonded)
    r_cl = hs.X[0, cl]
    verts_cur, verts_ref, old_index = [], [], []
    for i, v in enumerate(loop):
        w = loop[(i + 1) % loop.size]
        verts_cur.append(pos_v[v])
        verts_ref.append(p[:, v])
        old_index.append(int(v))
        e = edge_of.get((int(v), int(w)))
        if e is not None and (opts.split_bonded or (p[0, e[0]] >= r_cl
                                                     and int(e[2]) not in bonded_set)):
            r_new, x_new = _surface_split(hs, x, e, size, xc)
            if v == e[2]:  # the loop runs against the edge's direction
                r_new, x_new = r_new[::-1], x_new[::-1]
            for rr, xx in zip(r_new, x_new):
                verts_cur.append(xx)
                verts_ref.append(np.array([rr, 0.0]))
                old_index.append(-1)
    verts_cur = np.array(verts_cur)
    verts_ref = np.array(verts_ref)
    old_index = np.array(old_index)
    nb = verts_cur.shape[0]
    seg = np.column_stack([np.arange(nb), (np.arange(nb) + 1) % nb])
    extra = _fan_points(verts_cur, verts_ref, old_index, cl, r_cl, opts) if opts.fan \
        else np.zeros((0, 2))
    for attempt in range(6):
        mesh = _triangulate(verts_cur, extra, seg, size, opts)
        V, T = mesh["vertices"], mesh["triangles"]
        if V.shape[0] < nb or np.abs(V[:nb] - verts_cur).max() > 0:
            raise ValueError("Triangle changed the patch boundary")
        interior = V[nb:]
        X_int, _, outside = invert(hs, x, patch, interior.T) if interior.size else \
            (np.zeros((2, 0)), None, np.zeros(0))
        R = np.vstack([verts_ref, X_int.T])[T]                     # (M, 3, 2)
        e1, e2 = R[:, 1] - R[:, 0], R[:, 2] - R[:, 0]
        a = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        # A cell inverted or flat in the reference: three vertices on one
        # straight reference edge (a split surface edge: curved now,
        # straight in the reference), or a current triangle over a strongly
        # curved part of the old map.  A vertex at its current centroid,
        # and mesh again.
        bad = a <= 1e-9 * np.abs(a).max()
        if not bad.any():
            break
        extra = np.vstack([extra, V[T[bad]].mean(axis=1)])
    ref_all = np.vstack([verts_ref, X_int.T])
    arrays, log = _assemble(hs, patch, loop, old_index, ref_all, T)
    log.update(clamped=int(np.sum(outside > 1e-12)), max_outside=float(outside.max(initial=0.0)))
    return arrays, patch, log


def _assemble(hs, patch, loop, old_index, ref_all, T):
    """The new global mesh: the old one without the patch, plus the new
    cells T (indices into ref_all: the boundary loop's vertices first, with
    old_index >= 0 for old vertices), checked in the reference."""
    p, t = hs.mesh.p, hs.mesh.t
    nv = p.shape[1]
    nb = old_index.size
    interior = ref_all[nb:]
    # New global vertex numbering: old vertices outside the patch interior
    # keep their order, then the new ones.
    inner_old = np.setdiff1d(np.unique(t[:, patch]), loop)
    keep = np.ones(nv, dtype=bool)
    keep[inner_old] = False
    renum = np.full(nv, -1)
    renum[keep] = np.arange(keep.sum())
    local_to_global = np.empty(ref_all.shape[0], dtype=np.int64)
    is_old = np.concatenate([old_index >= 0, np.zeros(interior.shape[0], dtype=bool)])
    local_to_global[:nb][old_index >= 0] = renum[old_index[old_index >= 0]]
    n_added = int((~is_old).sum())
    local_to_global[~is_old] = keep.sum() + np.arange(n_added)
    added_ref = ref_all[~is_old]
    points = np.hstack([p[:, keep], added_ref.T])
    rest = np.setdiff1d(np.arange(t.shape[1]), patch)
    tri_new = local_to_global[T.T]
    tri = np.hstack([renum[t[:, rest]], tri_new])
    # the pulled-back cells must be positively oriented in the reference
    p0, p1, p2 = (points[:, tri_new[k]] for k in range(3))
    area_ref = 0.5 * ((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]))
    p0, p1, p2 = (p[:, t[k, patch]] for k in range(3))
    area_old = 0.5 * np.abs((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]))
    if area_ref.min() <= 1e-12 * area_old.sum():
        raise ValueError(f"a pulled-back cell is inverted in the reference "
                         f"(area {area_ref.min():.2e})")
    if abs(area_ref.sum() / area_old.sum() - 1) > 1e-9:
        raise ValueError("the pulled-back patch does not cover the old one")
    far = renum[hs.far_vertices]
    log = dict(patch_cells=int(patch.size), new_cells=int(T.shape[0]),
               new_vertices=int(n_added), boundary_vertices=int(nb),
               ref_aspect_min_area=float(area_ref.min()))
    return (points, tri, far, hs.domain_radius), log


def _inside_polygon(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd test of the points (M, 2) against the closed polygon (N, 2)."""
    a, b = poly, np.roll(poly, -1, axis=0)
    px, py = pts[:, 0:1], pts[:, 1:2]
    cross = (a[None, :, 1] > py) != (b[None, :, 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[None, :, 0] + (py - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) \
            / (b[None, :, 1] - a[None, :, 1])
    return np.sum(cross & (px < xs), axis=1) % 2 == 1


def _polar_tip(hs, patch, loop, cl, opts):
    """The patch remeshed in the reference: a polar mesh about the contact
    line (space='reference')."""
    import triangle
    p = hs.mesh.p
    Xc = p[:, cl]
    nb0 = loop.size
    on_top = p[1, loop] == 0.0
    inner = loop[~on_top]
    rho_max = 0.8 * np.min(np.hypot(*(p[:, inner].T - Xc).T)) if inner.size else 0.1
    rings = opts.h_ref * opts.ring_ratio ** np.arange(60)
    rings = rings[rings < rho_max]
    verts_ref, old_index = [], []
    for i, v in enumerate(loop):
        w = loop[(i + 1) % nb0]
        verts_ref.append(p[:, v])
        old_index.append(int(v))
        if p[1, v] == 0.0 and p[1, w] == 0.0:       # a top edge: split at the rings
            a, b = p[0, v], p[0, w]
            lo, hi = min(a, b), max(a, b)
            cand = np.concatenate([Xc[0] + rings, Xc[0] - rings])
            gap = 0.3 * (opts.ring_ratio - 1) * np.abs(cand - Xc[0])
            cand = cand[(cand > lo + gap) & (cand < hi - gap)]
            cand = np.sort(cand)[::-1] if b < a else np.sort(cand)
            for rr in cand:
                verts_ref.append(np.array([rr, 0.0]))
                old_index.append(-1)
    verts_ref = np.array(verts_ref)
    old_index = np.array(old_index)
    nb = verts_ref.shape[0]
    seg = np.column_stack([np.arange(nb), (np.arange(nb) + 1) % nb])
    K = opts.n_angles
    psi = 0.5 * np.pi * (1 - np.cos(np.pi * np.arange(1, K) / K))   # clustered at 0 and pi
    pts = (Xc[:, None, None] + rings[None, :, None]
           * np.array([np.cos(psi), -np.sin(psi)])[:, None, :]).reshape(2, -1).T
    # keep the points well inside the loop
    inside = _inside_polygon(pts, verts_ref)
    d_b = np.min(np.hypot(*(pts[:, None, :] - verts_ref[None]).transpose(2, 0, 1)), axis=1)
    rho = np.hypot(*(pts - Xc).T)
    pts = pts[inside & (d_b > 0.15 * rho)]
    mesh = triangle.triangulate(dict(vertices=np.vstack([verts_ref, pts]), segments=seg),
                                f"pq{opts.min_angle:g}Y")
    V, T = mesh["vertices"], mesh["triangles"]
    if V.shape[0] < nb or np.abs(V[:nb] - verts_ref).max() > 0:
        raise ValueError("Triangle changed the patch boundary")
    arrays, log = _assemble(hs, patch, loop, old_index, V, T)
    log.update(rings=int(rings.size))
    return arrays, patch, log


def tip_min_nodal_jacobian(hs: HalfSpace, x: np.ndarray, centre: np.ndarray,
                           radius: float) -> float:
    """min nodal J (in-plane det times hoop stretch) over the cells with a
    vertex within `radius` (current) of `centre`."""
    t = hs.mesh.t
    nv = hs.mesh.p.shape[1]
    pos = hs.positions(x, np.arange(nv))
    cells = np.hypot(*(pos - centre).T)[t].min(axis=0) < radius
    return float(np.min(hs.bulk.nodal_volume_ratio(x)[cells]))


def map_nodes(X_old: np.ndarray, X_new: np.ndarray, nodes_old: np.ndarray,
              tol: float = 1e-9, among: np.ndarray | None = None,
              allow_gone: bool = False) -> np.ndarray:
    """Indices in X_new of the nodes `nodes_old` of X_old (same reference
    position, to round-off).  With `among` (candidate new nodes), a node that
    is gone maps to the nearest candidate instead (the surface profile: the
    mid-side node of a split surface edge is gone).  With allow_gone, a node
    that is gone maps to -1."""
    if among is not None:
        dist, idx = cKDTree(X_new[:, among].T).query(X_old[:, nodes_old].T)
        return among[idx].astype(int)
    dist, idx = cKDTree(X_new.T).query(X_old[:, nodes_old].T)
    gone = dist > tol * np.maximum(1.0, np.hypot(*X_old[:, nodes_old]))
    if gone.any() and not allow_gone:
        raise ValueError("a node to be kept is gone from the remeshed mesh")
    return np.where(gone, -1, idx).astype(int)


def carried_bonds(hs_old: HalfSpace, hs_new: HalfSpace, x_new: np.ndarray, saved, delta: float):
    """The bonded set `saved` (nodes, offsets) of hs_old on the remeshed hs_new:
    the nodes that survive keep their offsets; the new surface nodes on bonded
    edges (split by the remesh) are bonded where they are in the transferred
    state x_new; the contact line stays last.  Returns (nodes, offsets, the
    number of nodes added); ValueError if the contact-line node is gone."""
    kept = map_nodes(hs_old.X, hs_new.X, saved[0], allow_gone=True)
    if kept[-1] < 0:
        raise ValueError("the contact line node is gone")
    off_kept = saved[1][kept >= 0]
    kept = kept[kept >= 0]  # the mid-side nodes of split bonded edges are gone
    sn = hs_new.surface_nodes
    added = np.setdiff1d(sn[hs_new.X[0, sn] < hs_new.X[0, kept[-1]]], kept)
    off = hs_new.positions(x_new, added) - sphere_centre(delta)
    return (np.concatenate([kept[:-1], added, kept[-1:]]),
            np.vstack([off_kept[:-1], off, off_kept[-1:]]), int(added.size))
