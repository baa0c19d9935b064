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
what stopped the first version at 95 deg.  The nodes move on straight
lines to where they land (the same end states as the rigid rotation, which
folds cell corners on the way), and a state with a cell folded at a P2 node
is refused.  Reach on the
default mesh with r_fine = 3.5: phi = 83 deg at s = 1, 98 at s = 2, 118 at
s = 5, 131 at s = 10, 148 at s = 20, 128 at s = 100 (loading: 82-90 deg),
28-39 s per march; the stop is the gel's wedge at the contact line closing
(W/sigma 1.65-2.06 there).  Each sub-state is predicted along the roll and
no deep loaded states are visited (s = 10 to the equator: 69 s against
loading's 173 s, side by side).  The experiments on the contact line's fold
(refinement, remeshing, other roll paths) are in
research/past-equator-notes.md.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .contact import BondedSet, polar_angle, sphere_centre
from .equilibrium import (BorderedLU, ConvergenceError, LinearContext, State, solve_state,
                          tangent_at)
from .gel import Gel
from .guard import Guard, Inadmissible, check_size
from .options import SolverOptions
from .records import ContactSize, MarchResult, assemble
from .steps import (check_no_penetration, march_options, seed_state, seeded_contact, simpson,
                    wedge_note)


# The states inside a roll give the rolling work's integrand and the next
# predictor only, not a recorded contact: their Newton steps stop at 1e-6 R
# instead of xtol (16% fewer iterations at s = 10 to 131 deg; the recorded
# states move by 1e-11 and the rolling work by 1e-9).
INTERIOR_XTOL = 1e-6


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
    the march at 94-98 deg before (research/past-equator-notes.md)."""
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


def _roll(gel: Gel, bonds: BondedSet, nodes: np.ndarray, state: State, samples: int,
          solve_kw: dict, max_halvings: int = 6):
    """Bond `nodes` (a surface edge's mid-side node and its far vertex, or one
    node) and roll them onto the sphere at zero load, as one rigid segment
    about the contact line, until the last lies on the sphere: each node on
    the chord from where it is to where the rotation lands it.  Rolling them
    together keeps the P2 edge straight: a mid-side node rolled alone folds
    its edge at the midpoint by the whole opening angle of the contact line
    (90 deg at the equator), which inverts the cell.  Returns the final
    state, the work done, Newton iterations and factorisations."""
    centre = sphere_centre(state.delta)
    b = bonds.offsets[-1].copy()  # the contact line: the last node bonded
    v = gel.positions(state.x, nodes) - centre - b  # (m, 2)
    alpha = roll_angle(b, v[-1])
    # The segment's other nodes land a little inside the sphere (chord, not
    # arc) when the last one touches: they are lifted onto it radially
    # along the way, in proportion to t.
    u1 = b + _rot(alpha, v.T).T
    lift = 1.0 / np.hypot(u1[:, 0], u1[:, 1]) - 1.0
    lift[-1] = 0.0

    def offsets(t):
        return (1 - t) * (b + v) + t * u1 * (1.0 + lift)[:, None]

    def doffsets(t):
        return u1 * (1.0 + lift)[:, None] - (b + v)

    bonds.bond(nodes, offsets(0.0))
    m, n = nodes.size, gel.n_nodes

    def residual(st: State) -> np.ndarray:
        return st.residual if st.residual is not None else gel.residual(st.x)

    def rate(st: State, t: float) -> float:
        # dPi/dt = sum R_n . d(offset_n)/dt (the sphere's own work P d(delta) is 0)
        R = residual(st)
        Rn = np.column_stack([R[nodes], R[nodes + n]])
        return float(np.sum(Rn * doffsets(t)))

    def predict(st: State, lu: BorderedLU, t0: float, t1: float):
        # Euler step along the path b(y, t) = 0: dy/dt = -M^-1 db/dt, with
        # db/dt = T^T K dx/dt from a difference of residuals (dx/dt lives on
        # the rolled nodes only).
        dx = np.zeros(gel.n_dofs)
        d = doffsets(t0)
        dx[nodes], dx[nodes + n] = d[:, 0], d[:, 1]
        eps = 1e-7
        db = bonds.Tt @ ((gel.residual(st.x + eps * dx) - residual(st)) / eps)
        y = bonds.restrict(st.x, st.delta) - (t1 - t0) * lu.solve("load", db)
        bonds.offsets[-m:] = offsets(t1)
        return bonds.expand(y, st.x), float(y[-1])

    ts = np.linspace(0.0, 1.0, samples + 2)
    interior_kw = solve_kw | {"xtol": max(solve_kw["xtol"], INTERIOR_XTOL)}
    rates, its = [rate(state, 0.0)], 0
    # the new bonded set's, carried from the last one's where it can be
    lu = tangent_at(gel, bonds, state, solve_kw.get("linear"), carry=state.lu)
    n_fact = int(lu.fresh)
    t_now = 0.0
    for t in ts[1:]:
        sub = [t]
        halvings = 0
        while sub:
            t_try = sub[-1]
            try:
                x_guess, d_guess = predict(state, lu, t_now, t_try)
                st = solve_state(gel, bonds, x_guess, d_guess, mode="load", load=0.0, lu=lu,
                                 **(solve_kw if t_try == 1.0 else interior_kw))
            except ConvergenceError:
                halvings += 1
                if halvings > max_halvings:
                    raise
                if not lu.fresh:  # a carried factorisation whose solves fail: a new one
                    lu = tangent_at(gel, bonds, state, solve_kw.get("linear"))
                    n_fact += 1
                sub.append(0.5 * (t_now + t_try))
                continue
            state, t_now = st, t_try
            lu = st.lu if st.lu is not None else lu
            its += st.iterations
            n_fact += st.factorizations
            sub.pop()
        rates.append(rate(state, t))
    work = simpson(ts, np.asarray(rates))
    return state, work, its, n_fact


@dataclass
class RollingStart:
    """Where a rolling march may start other than at the seed: an
    equilibrium at zero load (`state`, on `gel`'s mesh) with the surface
    nodes nodes[:k] bonded (`bonds`, in order from the axis; the last is
    the contact line, and the next surface node is a mid-side one) and the
    work done to make it (`work`, Gamma_work), e.g. a loading march's last
    unloaded size.  The hook for studies that continue one growth by
    another."""

    gel: Gel
    bonds: BondedSet
    k: int
    state: State
    work: float

    @classmethod
    def from_state(cls, gel: Gel, state: State, work: float) -> "RollingStart":
        """The start at an equilibrium whose bonded nodes are the surface
        nodes from the axis that lie on the sphere: a bonded node sits
        exactly at the sphere's centre plus its offset, a free one off the
        sphere (no penetration).  E.g. run_march's on_size state of a
        loading march, with that size's Gamma_work."""
        nodes = gel.surface_nodes
        offsets = gel.positions(state.x, nodes) - sphere_centre(state.delta)
        on = np.abs(np.hypot(offsets[:, 0], offsets[:, 1]) - 1.0) < 1e-9
        k = int(np.argmin(on))  # the first surface node off the sphere
        if k == 0 or on[k:].any() or nodes[k] < gel.mesh.p.shape[1]:
            raise ValueError("the state's contact is not a run of bonded surface nodes from the "
                             "axis ending at a vertex")
        bonds = BondedSet(gel.n_nodes, gel.n_dofs, gel.fixed_dofs, gel.X)
        bonds.bond(nodes[:k], offsets[:k])
        return cls(gel=gel, bonds=bonds, k=k, state=state, work=float(work))


def run_rolling_march(s: float, phi_max_deg: float, options: SolverOptions,
                      progress=None, on_size=None, *, thickness: float | None = None,
                      poisson: float = 0.5, start: RollingStart | None = None) -> MarchResult:
    """March the contact at zero load from the seed (or from `start`, whose
    gel then replaces s, the mesh options, thickness and poisson) to the
    contact angle phi_max_deg."""
    t_start = time.perf_counter()
    if start is None:
        gel = Gel(s, options.mesh, thickness=thickness, poisson=poisson)
        bonds, k = seeded_contact(gel, max(options.a_seed, 1e-12))
    else:
        gel, bonds, k = start.gel, start.bonds, start.k
    nodes = gel.surface_nodes
    profile_nodes = nodes[gel.X[0, nodes] <= options.profile_radius]
    n_vertices = gel.mesh.p.shape[1]
    linear = LinearContext(gel, options.linear_solver)
    guard = Guard(gel.bulk, gel.surface_nodes, nodal=True, tip_rings=options.tip_rings)
    solve_kw = dict(xtol=options.xtol, max_iter=options.max_newton, linear=linear, guard=guard)
    tip_seen = 0
    ns = max(options.unload_samples, 1)

    if start is None:
        seed = seed_state(gel, bonds, nodes[k], solve_kw)
        state = solve_state(gel, bonds, seed.x, seed.delta, mode="load", load=0.0, **solve_kw)
        work = gel.energy(state.x)  # the seed is bonded without history
    else:
        state, work = start.state, start.work
    sizes: list[ContactSize] = []
    failure = None
    phi_max = np.radians(phi_max_deg)
    no_curve = np.zeros(0)
    while k < nodes.size:
        # A surface edge at a time: its mid-side node and far vertex (the
        # surface nodes alternate vertex, mid-side, vertex, ...).
        group = nodes[k:k + 2] if nodes[k] >= n_vertices else nodes[k:k + 1]
        try:
            state, w, its, n_fact = _roll(gel, bonds, group, state, ns, solve_kw)
            check_no_penetration(gel, state, nodes[k + group.size:])
        except ConvergenceError as err:
            failure = (f"contact step {k} (node at r = {gel.X[0, group[-1]]:.4g} R): {err}"
                       + wedge_note(sizes, k))
            break
        work += w
        phi = polar_angle(bonds.offsets[-1])
        k += group.size
        if phi > phi_max:
            break
        gamma = gel.energy(state.x)
        if options.tip_rings:
            try:
                check_size(sizes[-1].phi if sizes else None, phi, gamma, work)
            except Inadmissible as err:
                failure = (f"contact step {k - group.size} "
                           f"(node at r = {gel.X[0, group[-1]]:.4g} R): {err}"
                           + wedge_note(sizes, k - group.size))
                break
        pr = gel.positions(state.x, profile_nodes)
        sizes.append(ContactSize(
            phi=phi, a_over_R=bonds.offsets[-1][0], d_raw=state.delta,
            Gamma=gamma, Gamma_work=work, load_delta=state.delta, load_P=0.0,
            unload_delta=no_curve, unload_P=no_curve, tension_delta=no_curve,
            tension_P=no_curve, profile_r=pr[:, 0], profile_z=pr[:, 1],
            newton_iterations=its, factorizations=n_fact,
            tip_states=guard.tip_states - tip_seen))
        tip_seen = guard.tip_states
        if on_size is not None:
            on_size(gel, state, sizes[-1])
        if progress is not None:
            progress(np.degrees(phi), phi_max_deg)
    return assemble(sizes, s=gel.s, thickness=gel.thickness, poisson=gel.poisson, n_dofs=gel.n_dofs,
                    options=march_options(gel, options.as_dict()), failure=failure,
                    wall_time=time.perf_counter() - t_start)
