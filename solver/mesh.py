"""Self-similar graded meshes of the axisymmetric half-space and of a layer.

The gel occupies the quarter disc ``r >= 0, z <= 0, r^2 + z^2 <= L^2`` of the
(r, z) half-plane, its free surface on ``z = 0``.  The mesh is built from rings
(arcs ``rho = rho_i`` from the surface to the axis) whose radii grow
geometrically, ``rho_{i+1} = q rho_i``, and from the same graded set of polar
angles on every ring, so each ring of the fine zone is a scaled copy of the
previous one.  Why: the contact line travels along the surface from tiny
contacts to a = R; on such a mesh the element size at the contact edge is the
same fraction of a at every contact size, so the discretisation error is the
same at every step and the energy release rate G = dGamma/dA comes out smooth.
Angles are finest at the surface (square elements there) and coarsen towards
the axis, where the field is smooth.  Past ``r_fine`` the radial ratio grows to
``q_far`` and the angles relax to a uniform spacing, which makes a far boundary
at thousands of sphere radii cheap.

Inside the innermost ring a fan of triangles meets the origin; the contact
march starts outside it.
"""

from __future__ import annotations

from dataclasses import dataclass, asdict

import numpy as np

from . import retired


@dataclass(frozen=True)
class MeshOptions:
    """Parameters of the graded mesh (lengths in units of the sphere radius R).

    q:        ratio of consecutive ring radii in the fine zone; the element
              size at the contact edge is about (q - 1) a.
    r_inner:  radius of the innermost ring (the fan of triangles is inside).
    r_fine:   outer radius of the self-similar fine zone.
    domain_radius: radius L of the domain; None picks max(200, 50 s) R so the
              far boundary sits well beyond the elastocapillary length s R
              (a layer's lateral extent: layer_extent).
    q_far:    largest ratio of ring radii in the far field.
    angle_growth: ratio of consecutive angular divisions, surface to axis.
    q_outer:  None (the default): the ratio is q throughout the fine zone.
              Else the ratio rises smoothly (a smooth step in ln r) from q
              at r = grade_start to q_outer at r = grade_end.  Why: at
              s = 0 the strain in the cell at the contact edge grows like
              K/sqrt(h) ~ a^(3/2)/sqrt((q - 1) a), and that cell's inversion
              ends the march under the guard (SolverOptions.tip_rings = 0); larger cells
              where the contact is large reach further, and a smooth
              change of q keeps G smooth.  q_outer < q refines instead:
              past the equator the contact line's reference radius grows
              slowly (r ~ 1.4 R at 90 deg, ~1.8 R at 160 deg at s = 100)
              while phi grows fast, so one edge of ratio q covers many
              degrees there; the surface cells are then (q - 1)/(q_outer - 1)
              times longer in depth than wide.
    return_start, return_end: None (the default): q_outer holds from
              grade_end to the end of the fine zone.  Else the ratio goes
              back from q_outer to q by the same smooth step between these
              radii (grade_end <= return_start < return_end): a band of
              rings.  Why: the band's fine rings are needed only where the
              contact line goes; past that, cells of ratio 1.01 out to 3.5 R
              are a third of a march's unknowns.
    """

    q: float = 1.06
    r_inner: float = 2e-3
    r_fine: float = 1.6
    domain_radius: float | None = None
    q_far: float = 1.3
    angle_growth: float = 1.25
    q_outer: float | None = None
    grade_start: float = 0.35
    grade_end: float = 0.9
    return_start: float | None = None
    return_end: float | None = None

    def as_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "MeshOptions":
        """Options from as_dict's output (old files' retired switches dropped)."""
        d = retired.drop(d, retired.MESH, "mesh")
        return cls(**d)

    def resolved_domain_radius(self, s: float) -> float:
        if self.domain_radius is not None:
            return float(self.domain_radius)
        return float(max(200.0, 50.0 * s))


def ring_radii(opts: MeshOptions, L: float) -> np.ndarray:
    """Radii of the rings: geometric with ratio q up to r_fine, then a ratio
    that grows smoothly to q_far, the last ring exactly at L."""
    if not opts.q > 1.0:
        raise ValueError(f"mesh ratio q must be > 1, got {opts.q}")
    if not 0 < opts.r_inner < opts.r_fine < L:
        raise ValueError("need 0 < r_inner < r_fine < domain radius")
    if opts.q_outer is None:
        n_fine = int(np.ceil(np.log(opts.r_fine / opts.r_inner) / np.log(opts.q)))
        rho = list(opts.r_inner * opts.q ** np.arange(n_fine + 1))
        ratio = opts.q
    else:
        if not opts.q_outer > 1.0:
            raise ValueError(f"q_outer must be > 1, got {opts.q_outer}")
        if not 0 < opts.grade_start < opts.grade_end:
            raise ValueError("need 0 < grade_start < grade_end")
        if (opts.return_start is None) != (opts.return_end is None):
            raise ValueError("return_start and return_end go together")
        if opts.return_start is not None and \
                not opts.grade_end <= opts.return_start < opts.return_end:
            raise ValueError("need grade_end <= return_start < return_end")
        rho = [opts.r_inner]
        while rho[-1] < opts.r_fine:
            ratio = graded_ratio(opts, rho[-1])
            rho.append(rho[-1] * ratio)
    while rho[-1] * ratio < L:
        ratio = min(opts.q_far, ratio * 1.08)
        rho.append(rho[-1] * ratio)
    if L / rho[-1] < 1 + 0.3 * (ratio - 1):
        rho[-1] = L
    else:
        rho.append(L)
    return np.asarray(rho)


def graded_ratio(opts: MeshOptions, r: float) -> float:
    """The ring ratio at radius r: q, rising to q_outer by a smooth step in
    ln r (and back to q, with return_start)."""
    step = _smooth_step(r, opts.grade_start, opts.grade_end)
    if opts.return_start is not None:
        step -= _smooth_step(r, opts.return_start, opts.return_end)
    return float(opts.q + (opts.q_outer - opts.q) * step)


def _smooth_step(r: float, start: float, end: float) -> float:
    """0 below start, 1 above end, and C1 between, in ln r."""
    w = np.clip(np.log(r / start) / np.log(end / start), 0.0, 1.0)
    return float(w * w * (3 - 2 * w))


def surface_angles(opts: MeshOptions) -> np.ndarray:
    """Polar angles (0 at the surface, pi/2 on the axis) of the ring nodes,
    first division (q - 1) so surface elements are square."""
    d0, g = opts.q - 1.0, opts.angle_growth
    m = int(np.ceil(np.log(1 + 0.5 * np.pi * (g - 1) / d0) / np.log(g)))
    steps = d0 * g ** np.arange(m)
    theta = np.concatenate([[0.0], np.cumsum(steps)])
    return theta * (0.5 * np.pi / theta[-1])


def _ring_angles(opts: MeshOptions, rho: np.ndarray) -> np.ndarray:
    """Polar angles (n_rings, m + 1) of the ring nodes: graded in the fine
    zone, relaxing to uniform over one decade of radius past r_fine."""
    theta_graded = surface_angles(opts)
    theta_uniform = np.linspace(0.0, 0.5 * np.pi, theta_graded.size)
    w = np.clip(np.log(rho / opts.r_fine) / np.log(10.0), 0.0, 1.0)
    return (1 - w)[:, None] * theta_graded[None, :] + w[:, None] * theta_uniform[None, :]


def _ring_triangles(n_rings: int, m: int) -> np.ndarray:
    """Triangles (3, M) of the fan at the origin and the cells between rings,
    nodes numbered 1 + i (m + 1) + j (ring i, angle j; 0 is the origin)."""
    def node(i, j):
        return 1 + i * (m + 1) + j

    j = np.arange(m)
    fan = np.vstack([np.zeros(m, dtype=int), node(0, j), node(0, j + 1)])
    ii, jj = np.meshgrid(np.arange(n_rings - 1), j, indexing="ij")
    ii, jj = ii.ravel(), jj.ravel()
    # One diagonal direction everywhere keeps every ring a copy of the last.
    lower = np.vstack([node(ii, jj), node(ii + 1, jj), node(ii + 1, jj + 1)])
    upper = np.vstack([node(ii, jj), node(ii + 1, jj + 1), node(ii, jj + 1)])
    return np.hstack([fan, lower, upper])


def _counter_clockwise(points: np.ndarray, tri: np.ndarray) -> np.ndarray:
    p0, p1, p2 = (points[:, tri[k]] for k in range(3))
    area2 = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0])
    flip = area2 < 0
    tri[1, flip], tri[2, flip] = tri[2, flip].copy(), tri[1, flip].copy()
    return tri


def graded_halfspace(opts: MeshOptions, s: float = 0.0):
    """Points (2, N) and triangles (3, M) of the graded half-space mesh, plus
    the indices of the nodes on the far boundary."""
    L = opts.resolved_domain_radius(s)
    rho = ring_radii(opts, L)
    theta = _ring_angles(opts, rho)
    m = theta.shape[1] - 1
    r = rho[:, None] * np.cos(theta)
    z = -rho[:, None] * np.sin(theta)
    r[:, -1] = 0.0  # exactly on the axis
    z[:, 0] = 0.0   # exactly on the surface
    points = np.vstack([np.zeros((1, 2)), np.column_stack([r.ravel(), z.ravel()])]).T
    tri = _counter_clockwise(points, _ring_triangles(rho.size, m))
    far_nodes = 1 + (rho.size - 1) * (m + 1) + np.arange(m + 1)
    return points, tri, far_nodes, L


def layer_extent(opts: MeshOptions, s: float, h: float) -> float:
    """Lateral extent L of a layer of thickness h (over R) on its rigid base.

    An incompressible layer's displacements decay over a few h from the
    contact; surface tension carries a thin film's meniscus over
    l = (s h^3/3)^(1/4) R (the thin-film balance sigma lap^2 xi against the
    layer's stiffness 3 mu/h^3), and over the half-space's reach when h is
    larger.  L is 50 of the larger of the two, at most the half-space's
    domain and at least 2 h."""
    if opts.domain_radius is not None:
        return float(opts.domain_radius)
    reach = 50.0 * max(h, (s * h ** 3 / 3.0) ** 0.25)
    return float(max(2.0 * h, min(opts.resolved_domain_radius(s), reach)))


def graded_layer(opts: MeshOptions, s: float, h: float):
    """Points, triangles, far-boundary nodes and lateral extent of a layer of
    thickness h (over R) bonded to a rigid base at z = -h.

    Within r^2 + z^2 <= h^2 / 4 the mesh is the half-space's, node for node;
    from there its rings bend smoothly into the boundary of the square
    [0, h] x [-h, 0], so the surface nodes stay exactly where the
    half-space has them.  Past r = h the layer is columns of cells, the
    rows at the depths of the square's side, the columns' widths growing as
    the rings do but never past h (the field of a layer varies over h).
    The far boundary is the base z = -h and the side r = L."""
    if not (np.isfinite(h) and h >= 50 * opts.r_inner):
        raise ValueError(f"layer thickness h/R must be finite and >= {50 * opts.r_inner:g}, "
                         f"got {h}")
    L = layer_extent(opts, s, h)
    if not L > max(h, opts.r_fine):
        raise ValueError(f"lateral extent {L:g} R must exceed the thickness and r_fine")
    rho_all = ring_radii(opts, max(L, 2 * h))
    rho = rho_all[rho_all < h]
    ratio = rho[-1] / rho[-2]
    if h / rho[-1] < 1 + 0.3 * (ratio - 1):
        rho[-1] = h
    else:
        rho = np.append(rho, h)
    theta = _ring_angles(opts, rho)
    m = theta.shape[1] - 1

    # The square's boundary point of each angle, the node of the last ring
    # nearest 45 degrees sent to the corner (h, -h) so the base and the side
    # are both edges of the mesh.
    jc = int(np.clip(np.argmin(np.abs(theta[-1] - 0.25 * np.pi)), 1, m - 1))
    tc = theta[-1, jc]
    with np.errstate(divide="ignore"):
        side = theta <= tc
        sr = np.where(side, h, h * np.tan(0.5 * np.pi - theta) / np.tan(0.5 * np.pi - tc))
        sz = np.where(side, -h * np.tan(theta) / np.tan(tc), -h)
    u = np.clip(np.log(rho / (0.5 * h)) / np.log(2.0), 0.0, 1.0)
    w = (u * u * (3 - 2 * u))[:, None]
    scale = (rho / h)[:, None]
    r = (1 - w) * rho[:, None] * np.cos(theta) + w * scale * sr
    z = -(1 - w) * rho[:, None] * np.sin(theta) + w * scale * sz
    r[:, -1], r[:, 0] = 0.0, rho   # on the axis; the surface nodes exactly the half-space's
    z[:, 0] = 0.0
    r[-1, :jc + 1] = h
    z[-1, jc:] = -h

    cols = [h]
    while cols[-1] < L:
        x = cols[-1]
        if x < opts.r_fine:
            ratio = opts.q if opts.q_outer is None else graded_ratio(opts, x)
        else:
            ratio = min(opts.q_far, ratio * 1.08)
        cols.append(x + min((ratio - 1) * x, h))
    if L - cols[-2] < 0.3 * (cols[-2] - cols[-3]):
        cols.pop(-2)
    cols[-1] = L
    cols = np.asarray(cols[1:])
    depths = z[-1, :jc + 1]                      # 0 at the surface to -h

    n_core = 1 + rho.size * (m + 1)
    last_ring = 1 + (rho.size - 1) * (m + 1)     # its node at the surface
    core = np.vstack([np.zeros((1, 2)), np.column_stack([r.ravel(), z.ravel()])])
    grid = np.column_stack([np.repeat(cols, jc + 1), np.tile(depths, cols.size)])
    points = np.vstack([core, grid]).T

    def column_node(k, j):  # k = 0: the square's side
        return np.where(k == 0, last_ring + j, n_core + (k - 1) * (jc + 1) + j)

    kk, jj = np.meshgrid(np.arange(cols.size), np.arange(jc), indexing="ij")
    kk, jj = kk.ravel(), jj.ravel()
    lower = np.vstack([column_node(kk, jj), column_node(kk + 1, jj), column_node(kk + 1, jj + 1)])
    upper = np.vstack([column_node(kk, jj), column_node(kk + 1, jj + 1), column_node(kk, jj + 1)])
    tri = _counter_clockwise(points, np.hstack([_ring_triangles(rho.size, m), lower, upper]))

    base = np.concatenate([last_ring + np.arange(jc, m + 1),
                           column_node(np.arange(1, cols.size + 1), jc)])
    far_nodes = np.unique(np.concatenate([base, column_node(cols.size, np.arange(jc + 1))]))
    return points, tri, far_nodes, L
