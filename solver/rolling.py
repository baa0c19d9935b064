"""Contact grown at zero load: the gel rolls onto the sphere node by node.

Why a second growth procedure.  The paper's (march.py) brings the next node
into contact by pushing the sphere in at fixed contact.  With surface tension
the unloaded contact line has a finite opening angle, so the next node
touches only under a large load (at s = 10, a/R = 0.98 the sphere is pushed
to 3.3 R for a contact whose unloaded depth is 0.76 R), and once the contact
line reaches the equator pushing no longer closes the gap at all: the gel
beyond it lies over the sphere's upper half, and moving the sphere down only
opens the wedge.  That, not the meshing, is why the paper stopped at a/R = 1.

Here the sphere stays at zero load throughout, as for a bead that sinks into
a gel by adhesion alone.  From the unloaded state at contact k, the next
surface node is attached to the sphere where it is (which changes nothing)
and then rolled onto it: the segment from the contact line (the last bonded
node) to the node is rotated about the contact line until the node lies on
the sphere, so the material arrives with the length it had, the way a
peeled strip is laid back down.  Every intermediate state is an equilibrium
at P = 0 with the sphere's position an unknown.  The work of the rolling
constraint, int R_n . d(offset), is integrated over the rotation (Simpson);
with P = 0 it is the only work done, so

    Gamma_work(k+1)  = Gamma_work(k) + W_roll(k -> k+1)
    Gamma_energy     = U_E + s (A_gel - A_gel,0)     of the state,

and G = dGamma/dA as before.  The contact is indexed by the contact line's
polar angle phi, which keeps growing past the equator.

Below the equator, at large s, both give the same unloaded states (s = 10,
q = 1.06: G to 1e-4 up to a/R = 0.5, 0.2% at 0.9).  Past it the rolled
segment must land ahead of the contact line (roll_angle): the other root,
which is the nearer one there, folds it back through the gel, and that was
what stopped the first version at 95 deg.  By default the nodes move on
straight lines to where they land (roll_path 'chord': the same end states
as the rigid rotation, which folds cell corners on the way) and a state
with a cell folded at a P2 node is refused (nodal_guard).  Reach on the
default mesh with r_fine = 3.5: phi = 83 deg at s = 1, 98 at s = 2, 118 at
s = 5, 131 at s = 10, 148 at s = 20, 128 at s = 100 (loading: 82-90 deg),
28-39 s per march; the stop is the gel's wedge at the contact line closing
(W/sigma 1.65-2.06 there).  Each sub-state is predicted along the roll and
no deep loaded states are visited (s = 10 to the equator: 69 s against
loading's 173 s, side by side).  Refinement on a failed roll (refine_max)
and the other experiment switches are off by default; see
docs/past-equator-notes.md.
"""

from __future__ import annotations

import time

import numpy as np

from .contact import BondedSet, polar_angle, sphere_centre
from .equilibrium import BorderedLU, ConvergenceError, LinearContext, State, solve_state
from .halfspace import HalfSpace
from .march import (MarchResult, SolverOptions, _check_no_penetration, _integrate,
                    _seed_state, finish)
from .refine import node_map, refine_cells, transfer


def roll_angle(b: np.ndarray, v: np.ndarray) -> float:
    """Signed rotation alpha of the segment v (from the contact point b on the
    unit sphere, centre at the origin) about b that puts b + R(alpha) v on
    the sphere *ahead of* the contact line (at a larger polar angle than b):
    the root of |b + R v|^2 = 1, i.e. b . R(alpha) v = -|v|^2/2, whose landed
    chord points from b in the direction of increasing polar angle.

    The other root lands the segment behind the contact line, folded back
    over the bonded part through the gel.  Past the equator it is the one
    nearer to alpha = 0 (at phi = 97 deg, s = 100, the free surface leaves
    horizontally: ahead is +103 deg, behind -89 deg); taking the nearer
    root there inverted the cells under the segment, which is what stopped
    the march at 94-98 deg before (benchmarks/past_equator/)."""
    lv = np.hypot(*v)
    if lv >= 2.0:
        raise ConvergenceError("the next node is farther than the sphere's diameter from the "
                               "contact line")
    beta_b = np.arctan2(b[1], b[0])
    beta_v = np.arctan2(v[1], v[0])
    target = np.arccos(-0.5 * lv)  # the angle between b and R v once on the sphere
    # Polar angle grows counter-clockwise in the (r, z) plane on the r > 0
    # side, so the chord to a point ahead is b's direction turned by +target.
    return float((beta_b + target - beta_v + np.pi) % (2 * np.pi) - np.pi)


def _rot(alpha: float, v: np.ndarray) -> np.ndarray:
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _roll(hs: HalfSpace, bonds: BondedSet, nodes: np.ndarray, state: State, samples: int,
          solve_kw: dict, max_halvings: int = 6, path: str = "rigid"):
    """Bond `nodes` (a surface edge's mid-side node and its far vertex, or one
    node) and roll them onto the sphere at zero load, as one rigid segment
    about the contact line, until the last lies on the sphere.  Rolling them
    together keeps the P2 edge straight: a mid-side node rolled alone folds
    its edge at the midpoint by the whole opening angle of the contact line
    (90 deg at the equator), which inverts the cell.  Returns the final
    state, the work done, Newton iterations and factorisations."""
    centre = sphere_centre(state.delta)
    b = bonds.offsets[-1].copy()  # the contact line: the last node bonded
    v = hs.positions(state.x, nodes) - centre - b  # (m, 2)
    alpha = roll_angle(b, v[-1])
    # The segment's other nodes land a little inside the sphere (chord, not
    # arc) when the last one touches: they are lifted onto it radially
    # along the way, in proportion to t.
    u1 = b + _rot(alpha, v.T).T
    lift = 1.0 / np.hypot(u1[:, 0], u1[:, 1]) - 1.0
    lift[-1] = 0.0

    def offsets(t):
        if path == "chord":  # straight from where the nodes are to where they land
            return (1 - t) * (b + v) + t * u1 * (1.0 + lift)[:, None]
        u = b + _rot(t * alpha, v.T).T
        return u * (1.0 + t * lift)[:, None]

    def doffsets(t):
        if path == "chord":
            return u1 * (1.0 + lift)[:, None] - (b + v)
        u = b + _rot(t * alpha, v.T).T
        du = alpha * _rot(t * alpha + 0.5 * np.pi, v.T).T
        return du * (1.0 + t * lift)[:, None] + u * lift[:, None]

    bonds.bond(nodes, offsets(0.0))
    m, n = nodes.size, hs.n_nodes

    def rate(st: State, t: float) -> float:
        # dPi/dt = sum R_n . d(offset_n)/dt (the sphere's own work P d(delta) is 0)
        R = hs.residual(st.x)
        Rn = np.column_stack([R[nodes], R[nodes + n]])
        return float(np.sum(Rn * doffsets(t)))

    def predict(st: State, lu: BorderedLU, t0: float, t1: float):
        # Euler step along the path b(y, t) = 0: dy/dt = -M^-1 db/dt, with
        # db/dt = T^T K dx/dt from a difference of residuals (dx/dt lives on
        # the rolled nodes only).
        dx = np.zeros(hs.n_dofs)
        d = doffsets(t0)
        dx[nodes], dx[nodes + n] = d[:, 0], d[:, 1]
        eps = 1e-7
        db = bonds.Tt @ ((hs.residual(st.x + eps * dx) - hs.residual(st.x)) / eps)
        y = bonds.restrict(st.x, st.delta) - (t1 - t0) * lu.solve("load", db)
        bonds.offsets[-m:] = offsets(t1)
        return bonds.expand(y, st.x), float(y[-1])

    ts = np.linspace(0.0, 1.0, samples + 2)
    rates, its = [rate(state, 0.0)], 0
    lu = BorderedLU(hs, bonds, state.x, solve_kw.get("linear"))  # the new bonded set's
    n_fact = 1
    t_now = 0.0
    for t in ts[1:]:
        sub = [t]
        halvings = 0
        while sub:
            t_try = sub[-1]
            try:
                x_guess, d_guess = predict(state, lu, t_now, t_try)
                st = solve_state(hs, bonds, x_guess, d_guess, mode="load", load=0.0,
                                 lu=lu, **solve_kw)
            except ConvergenceError:
                halvings += 1
                if halvings > max_halvings:
                    raise
                sub.append(0.5 * (t_now + t_try))
                continue
            state, t_now = st, t_try
            lu = st.lu if st.lu is not None else lu
            its += st.iterations
            n_fact += st.factorizations
            sub.pop()
        rates.append(rate(state, t))
    work = _integrate(ts, np.asarray(rates))
    return state, work, its, n_fact


def _refine_ahead(hs: HalfSpace, saved, state: State, ahead: np.ndarray,
                  options: SolverOptions, solve_kw: dict):
    """Red-refine the cells that touch the next surface vertices `ahead`
    (with the top-surface edges: the rolled edges get shorter), transfer the
    last equilibrium and re-solve it at zero load on the refined mesh."""
    n_vertices = hs.mesh.p.shape[1]
    verts = ahead[ahead < n_vertices]
    cells = np.nonzero(np.isin(hs.mesh.t, verts).any(axis=0))[0]
    points, tri = refine_cells(hs.mesh.p, hs.mesh.t, cells)
    new = hs.on_mesh((points, tri, hs.far_vertices, hs.domain_radius))
    x = transfer(hs, state.x, new)
    bonds = BondedSet(new.n_nodes, new.n_dofs, new.fixed_dofs, new.X)
    bonds.bond(node_map(hs.X, new.X, saved[0]), saved[1])
    linear = LinearContext(new, options.linear_solver)
    kw = dict(solve_kw, linear=linear)
    e_old = hs.energy(state.x)
    e_transfer = new.energy(bonds.expand(bonds.restrict(x, state.delta), x))
    j_transfer = float(new.bulk.min_jacobian(x))
    if j_transfer < kw.get("min_jacobian", 0.05):
        # The old state was inverted between its quadrature points: the
        # guard there did not see it.  Say so.
        raise ConvergenceError(f"the last accepted state has min J = {j_transfer:.3f} between "
                               f"its quadrature points (seen on the refined mesh)")
    st = solve_state(new, bonds, x, state.delta, mode="load", load=0.0, **kw)
    entry = dict(min_J_transfer=j_transfer, cells=int(cells.size), n_dofs=int(new.n_dofs), energy_old=e_old,
                 energy_transfer=e_transfer, energy_new=float(new.energy(st.x)),
                 min_J=float(new.bulk.min_jacobian(st.x)), X_old=hs.X)
    return new, bonds, st, linear, entry


def _refined(hs: HalfSpace, saved, state: State, ahead: np.ndarray, options: SolverOptions,
             solve_kw: dict, profile_nodes: np.ndarray, step: int, reason: str):
    """_refine_ahead and the march's bookkeeping: the refined mesh, bonds,
    state, solve options (its linear context) and profile nodes renumbered
    on it, and the log entry."""
    new, bonds, st, linear, entry = _refine_ahead(hs, saved, state, ahead, options, solve_kw)
    entry.update(step=step, phi_deg=float(np.degrees(polar_angle(saved[1][-1]))), reason=reason)
    profile_nodes = node_map(entry.pop("X_old"), new.X, profile_nodes)
    return new, bonds, st, dict(solve_kw, linear=linear), profile_nodes, entry


def _remeshed(hs: HalfSpace, saved, state: State, options: SolverOptions, solve_kw: dict,
              profile_nodes: np.ndarray, step: int, reason: str):
    """Current-configuration remesh of the tip (solver/remesh.py) at the last
    equilibrium (bonded set `saved`), the state transferred and re-solved at
    zero load.  Returns what _refined does."""
    from .remesh import carried_bonds, map_nodes, remesh_tip, tip_min_nodal_jacobian
    from .remesh import transfer as pull_back
    ro = options.remesh
    try:
        arrays, patch, entry = remesh_tip(hs, state.x, saved[0], ro)
        new = hs.on_mesh(arrays)
        x = pull_back(hs, state.x, new, patch)
        bonds = BondedSet(new.n_nodes, new.n_dofs, new.fixed_dofs, new.X)
        nodes_b, offsets_b, entry_bonded = carried_bonds(hs, new, x, saved, state.delta)
        bonds.bond(nodes_b, offsets_b)
        profile_nodes = map_nodes(hs.X, new.X, profile_nodes, among=new.surface_nodes)
    except ValueError as err:
        raise ConvergenceError(f"remesh: {err}") from err
    x = bonds.expand(bonds.restrict(x, state.delta), x)
    linear = LinearContext(new, options.linear_solver)
    kw = dict(solve_kw, linear=linear)
    xc = sphere_centre(state.delta) + saved[1][-1]
    e_old = hs.energy(state.x)
    entry.update(step=step, reason=reason, bonded_added=entry_bonded, phi_deg=float(np.degrees(polar_angle(saved[1][-1]))),
                 energy_old=e_old, energy_transfer=new.energy(x),
                 min_J_nodes_old=float(tip_min_nodal_jacobian(hs, state.x, xc, ro.radius)),
                 min_J_nodes_transfer=float(tip_min_nodal_jacobian(new, x, xc, ro.radius)),
                 n_dofs=int(new.n_dofs))
    st = solve_state(new, bonds, x, state.delta, mode="load", load=0.0, **kw)
    entry.update(energy_new=float(new.energy(st.x)), delta_old=float(state.delta),
                 delta_new=float(st.delta),
                 min_J_nodes_new=float(tip_min_nodal_jacobian(new, st.x, xc, ro.radius)))
    return new, bonds, st, kw, profile_nodes, entry


def _remesh_trigger(hs: HalfSpace, state: State, bonds: BondedSet, node: int, ro) -> str | None:
    """Why the accepted state should be remeshed before the next roll, if so."""
    from .remesh import tip_min_nodal_jacobian
    ends = hs.positions(state.x, np.array([bonds.nodes[-1], node]))
    length = float(np.hypot(*(ends[1] - ends[0])))
    if ro.edge_max is not None and length > ro.edge_max:
        return f"next edge {length:.3f} R long"
    if ro.j_trigger is not None:
        j = tip_min_nodal_jacobian(hs, state.x, ends[0], ro.radius)
        if j < ro.j_trigger:
            return f"min nodal J {j:.3f} at the tip"
    return None


def run_rolling_march(s: float, phi_max_deg: float = 150.0,
                      options: SolverOptions = SolverOptions(), progress=None,
                      surface_elasticity: dict | None = None) -> MarchResult:
    """March the contact at zero load from the seed to the contact angle phi_max_deg."""
    t_start = time.perf_counter()
    hs = HalfSpace(s, options.mesh, surface_elasticity=surface_elasticity)
    bonds = BondedSet(hs.n_nodes, hs.n_dofs, hs.fixed_dofs, hs.X)
    nodes = hs.surface_nodes
    Xr = hs.X[0, nodes]
    seed = nodes[Xr <= max(options.a_seed, 1e-12)]
    bonds.bond(seed, np.column_stack([hs.X[0, seed], -np.sqrt(1 - hs.X[0, seed] ** 2)]))
    k = seed.size
    profile_nodes = nodes[Xr <= options.profile_radius]
    n_vertices = hs.mesh.p.shape[1]
    linear = LinearContext(hs, options.linear_solver)
    solve_kw = dict(xtol=options.xtol, max_iter=options.max_newton, linear=linear,
                    admissible=options.admissible, nodal_guard=options.nodal_guard)
    ns = max(options.unload_samples, 1)

    start = _seed_state(hs, bonds, nodes[k], solve_kw)
    state = solve_state(hs, bonds, start.x, start.delta, mode="load", load=0.0, **solve_kw)
    work = hs.energy(state.x)  # the seed is bonded without history
    rec = {key: [] for key in ("phi", "a", "area", "d", "ge", "gw", "ld", "lp", "ud", "up",
                               "pr", "pz", "it", "nf")}
    failure = None
    phi_max = np.radians(phi_max_deg)
    remesh_log = []  # one entry per refinement (solver/refine.py)
    quality = []     # per recorded state: min J at the quadrature points, at the P2 nodes
    tries = 0        # refinements at the current contact step
    pre_remeshed = False  # the accepted state was looked at for a remesh (options.remesh)
    while k < nodes.size:
        # A surface edge at a time: its mid-side node and far vertex (the
        # surface nodes alternate vertex, mid-side, vertex, ...).
        width = 2 * options.roll_edges
        group = nodes[k:k + width] if nodes[k] >= n_vertices else nodes[k:k + 1]
        node = group[-1]
        saved = (bonds.nodes.copy(), bonds.offsets.copy())
        if options.remesh is not None and not pre_remeshed:
            pre_remeshed = True  # one look per accepted state
            why = _remesh_trigger(hs, state, bonds, node, options.remesh)
            if why is not None:
                try:
                    hs, bonds, state, solve_kw, profile_nodes, entry = _remeshed(
                        hs, saved, state, options, solve_kw, profile_nodes, k, why)
                except ConvergenceError as err2:
                    # keep the old mesh and roll on it
                    remesh_log.append(dict(step=k, reason=why, failed=str(err2)))
                else:
                    remesh_log.append(entry)
                    nodes, n_vertices = hs.surface_nodes, hs.mesh.p.shape[1]
                    k = int(np.nonzero(nodes == bonds.nodes[-1])[0][0]) + 1
                    continue
        if options.max_edge is not None and tries < options.refine_max:
            ends = hs.positions(state.x, np.array([bonds.nodes[-1], node]))
            if np.hypot(*(ends[1] - ends[0])) > options.max_edge:
                # The next edge is long where it is now (the free surface
                # ahead of the contact line is stretched several-fold past
                # the equator): refine before rolling it.
                tries += 1
                try:
                    hs, bonds, state, solve_kw, profile_nodes, entry = _refined(
                        hs, saved, state, nodes[k:k + 4], options, solve_kw, profile_nodes,
                        k, f"edge longer than {options.max_edge} R")
                except ConvergenceError as err2:
                    failure = (f"contact step {k} (node at r = {hs.X[0, node]:.4g} R): "
                               f"refinement of a long edge failed: {err2}")
                    break
                remesh_log.append(entry)
                nodes, n_vertices = hs.surface_nodes, hs.mesh.p.shape[1]
                continue
        try:
            new_state, w, its, n_fact = _roll(hs, bonds, group, state, ns, solve_kw,
                                              path=options.roll_path)
            _check_no_penetration(hs, new_state, nodes[k + group.size:])
        except ConvergenceError as err:
            if options.remesh is not None and tries < options.remesh.max_tries:
                # Back to the last equilibrium, remesh the tip in the current
                # configuration, roll again.
                tries += 1
                try:
                    hs, bonds, state, solve_kw, profile_nodes, entry = _remeshed(
                        hs, saved, state, options, solve_kw, profile_nodes, k, str(err))
                except ConvergenceError as err2:
                    failure = (f"contact step {k} (node at r = {hs.X[0, node]:.4g} R): {err}; "
                               f"remesh {tries} failed: {err2}")
                    break
                remesh_log.append(entry)
                nodes, n_vertices = hs.surface_nodes, hs.mesh.p.shape[1]
                k = int(np.nonzero(nodes == bonds.nodes[-1])[0][0]) + 1
                continue
            if tries < options.refine_max:
                # Never invert silently, never stop without trying: go back to
                # the last equilibrium (before this roll), refine the cells
                # around the next surface vertices, transfer the state
                # (exactly: nested spaces), re-solve and roll again.
                tries += 1
                try:
                    hs, bonds, state, solve_kw, profile_nodes, entry = _refined(
                        hs, saved, state, nodes[k:k + 4], options, solve_kw, profile_nodes,
                        k, str(err))
                except ConvergenceError as err2:
                    failure = (f"contact step {k} (node at r = {hs.X[0, node]:.4g} R): {err}; "
                               f"refinement {tries} failed: {err2}")
                    break
                remesh_log.append(entry)
                nodes, n_vertices = hs.surface_nodes, hs.mesh.p.shape[1]
                continue
            failure = f"contact step {k} (node at r = {hs.X[0, node]:.4g} R): {err}"
            if tries:
                failure += f" (after {tries} refinements or remeshes at this step)"
            break
        state = new_state
        tries = 0
        pre_remeshed = False
        work += w
        carry_its, carry_fact = its, n_fact
        phi = polar_angle(bonds.offsets[-1])
        k += group.size
        if phi > phi_max:
            break
        pr = hs.positions(state.x, profile_nodes)
        rec["phi"].append(phi)
        rec["a"].append(bonds.offsets[-1][0])
        rec["area"].append(2 * np.pi * (1 - np.cos(phi)))
        rec["d"].append(state.delta)
        rec["ge"].append(hs.energy(state.x))
        rec["gw"].append(work)
        rec["ld"].append(state.delta)
        rec["lp"].append(0.0)
        rec["ud"].append(np.full(ns + 2, state.delta))
        rec["up"].append(np.zeros(ns + 2))
        rec["pr"].append(pr[:, 0])
        rec["pz"].append(pr[:, 1])
        quality.append((float(hs.bulk.min_jacobian(state.x)),
                        float(hs.bulk.min_nodal_jacobian(state.x))))
        rec["it"].append(carry_its)
        rec["nf"].append(carry_fact)
        if progress is not None:
            progress(np.degrees(phi), phi_max_deg)
    result = finish(hs, s, options, rec, failure, t_start)
    result.remesh_log = remesh_log
    result.quality = np.asarray(quality).reshape(-1, 2)
    return result
