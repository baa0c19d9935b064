"""The load/unload march of the paper, one s = sigma/(mu R) at a time.

With surface tension on and the surface flat (an equilibrium), the sphere is
pushed in.  The contact grows one surface node at a time: each loading state is
solved for the delta at which the next node touches the sphere (so contact
grows continuously, not by a guessed indentation), and the node is bonded
where it touched (no slip).  At every contact size the sphere is then unloaded
at fixed contact to zero load, delta being an unknown of that solve.  Per
contact size:

    Gamma_work   = int P_load d(delta) + int P_unload d(delta)   (eq 10)
    Gamma_energy = U_E + s (A_gel - A_gel,0)     of the unloaded state,

and G = dGamma/dA (eq 11) with A = 2 pi (1 - cos phi) the contact area on the
sphere, phi the contact line's polar angle.  Equilibrium W = G makes every
contact size a triad (a/R, W/(mu R), W/sigma), (d/R, W/(mu R), W/sigma).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, replace

import numpy as np

from .contact import BondedSet, gap, polar_angle, sphere_centre
from .equilibrium import (ConvergenceError, LinearContext, State, fixed_contact_tangent,
                          solve_state)
from .halfspace import HalfSpace
from .mesh import MeshOptions
from .remesh import RemeshOptions
from .release_rate import HALF_WINDOW, energy_release_rate, local_loglog_fit

MAX_PHI_DEG = 90.0  # the paper's reach: the contact line at the equator
MAX_PHI_ROLLING_DEG = 170.0  # zero-load growth (rolling.py) continues past it
GROWTH = ("loading", "rolling", "auto")
AUTO_ROLLING_FROM_S = 2.0  # growth 'auto': rolling from this s up, loading below


@dataclass(frozen=True)
class SolverOptions:
    """Options of one march (defaults are the mesh-converged ones of README).

    a_seed:       surface nodes within r <= a_seed start bonded on the sphere
                  at their own radius (linear theory of an incompressible
                  solid: no radial displacement); 0 starts from the single
                  node on the axis.
    unload_samples: interior points solved on each unloading curve; the
                  unloading work is integrated by Simpson's rule over them
                  (odd counts use composite Simpson).  At s = 10, a/R = 0.95
                  the sphere unloads from delta = 2.9 R to 0.65 R: work and
                  energy then agree to 5.4e-4 with 3 samples, 5.5e-3 with 1
                  (0: Hermite's rule on end values and slopes, 1% off).
    xtol:         Newton stops when its step is below xtol (in units of R).
                  Near equilibrium the energy is stationary, so Gamma and G
                  carry its square: 1e-8 (the default) and 1e-10 give the
                  s = 1 march to 9e-11 in a/R, d/R, G and Gamma, in 1,351
                  Newton iterations against 1,553 (8% faster).
    profile_radius: surface profiles are kept for r <= profile_radius R.
    linear_solver: 'auto' (MKL PARDISO when the optional extra 'fast' is
                  installed, else SuperLU), 'pardiso' or 'superlu'.  The
                  results agree to round-off (tests/test_fast_path.py).
    growth:       how the contact grows.  'loading' (the paper's): the sphere
                  is pushed in until the next node touches, and unloaded at
                  every contact size; it cannot pass the equator.  'rolling'
                  (solver/rolling.py): at zero load, each next node rolled
                  onto the sphere about the contact line; it reaches past the
                  equator and agrees with 'loading' to the mesh error below it.
                  'auto': rolling for s >= 2, loading below.  Reach on the
                  default mesh (r_fine 3.5), loading / rolling: s = 1 89.7 /
                  83.3 deg, s = 2 82.5 / 98.1, s = 5 86.1 / 118.0, s = 10
                  88.1 / 130.8, s = 100 85.4 / 128.3; rolling takes 28-39 s
                  a march.  At s = 1 rolling stops earlier, and its W is
                  1.0% above loading's at 60 deg and 1.9% at 80 deg on the
                  same mesh (1e-4 at s = 10): no-slip contact remembers
                  whether it was bonded under load or at zero load.
    record_every: unload (and record a contact size) at every n-th surface
                  vertex only (growth 'loading', and the loading marches of
                  'auto').  The contact still grows node by node; G comes
                  from a local fit over 7 recorded sizes.  At s = 1, q = 1.06,
                  every 2nd vertex changes G by < 6.3e-4 and d by < 1e-4 up to
                  a/R = 0.6, but d by up to 0.5% near the equator (where ln d
                  curves fast in ln A), for 35% fewer Newton iterations and
                  30% fewer factorisations.
    energy_check_every: growth 'loading' only: sample the unloading curve
                  (unload_samples interior states, for Gamma_work, the energy
                  check) at every n-th recorded contact size only; the others
                  have Gamma_work = NaN.  The states, G and d do not change
                  (the same equilibria, solved from other starts, equal to
                  1e-8).  The samples and their fresh factorisations are a
                  third of a march's work: at s = 1 on the default mesh,
                  every 4th (the default; 20 checks per march) takes the
                  march from 44.5 s to 27.9 s (2,373 to 1,553 Newton
                  iterations), with 1 (every size) the paper's full account.
    roll_path:    'rolling' only: 'chord' (the default) moves the segment's
                  nodes on straight lines from where they are to where the
                  rigid roll lands them; 'rigid' rotates it about the contact
                  line.  The end states are the same (equilibria; Gamma is a
                  state function), but the rigid path folds cell corners on
                  the way past the equator (benchmarks/past_equator/).
    roll_edges:   'rolling' only: surface edges rolled together per step (1).
    refine_max:   'rolling' only: when a roll fails (an element nearly
                  inverted, or no convergence), go back to the last
                  equilibrium, red-refine the cells at the next surface
                  vertices (solver/refine.py), transfer the state and try
                  again, up to refine_max times per contact step; then stop
                  with the reason.  0 (the default): stop at once.
    max_edge:     'rolling' only, with refine_max > 0: before a roll, refine
                  the same way while the edge to be rolled is longer than
                  max_edge R in the current configuration.
    admissible:   'rolling' only: Newton's line search rejects iterates
                  that fold a cell (min J <= 0 at a quadrature point).
    remesh:       'rolling' only: None (the default), or a
                  remesh.RemeshOptions: the tip is remeshed in the current
                  configuration (solver/remesh.py) when a roll fails (back to
                  the last equilibrium, then roll again), and before a roll
                  when the next edge is long or the tip cells are distorted
                  (an experiment for issue 6, docs/past-equator-notes.md).
    nodal_guard:  'rolling' only (on by default): a state is accepted only if
                  J > 0 at the P2 nodes too, besides J >= 0.05 at the
                  quadrature points: a P2 cell can fold at a corner while its
                  quadrature points look fine (at s = 100, 145.6 deg had
                  J = -0.19 at a node).
    """

    mesh: MeshOptions = MeshOptions()
    a_seed: float = 0.01
    unload_samples: int = 3
    xtol: float = 1e-8
    max_newton: int = 25
    profile_radius: float = 4.0
    linear_solver: str = "auto"
    growth: str = "loading"
    record_every: int = 1
    energy_check_every: int = 4
    roll_path: str = "chord"
    roll_edges: int = 1
    refine_max: int = 0
    max_edge: float | None = None
    admissible: bool = False
    nodal_guard: bool = True
    remesh: RemeshOptions | None = None

    def as_dict(self) -> dict:
        d = asdict(self)
        d["mesh"] = self.mesh.as_dict()
        if self.remesh is None:  # absent from files written before it existed
            del d["remesh"]
        return d


@dataclass
class MarchResult:
    s: float
    phi: np.ndarray            # contact-line polar angle on the sphere, rad
    a_over_R: np.ndarray
    area: np.ndarray           # contact area on the sphere / R^2
    d_over_R: np.ndarray       # depth of the sphere's lowest point, unloaded (local fit)
    d_raw: np.ndarray          # the same, node by node (alternates by ~0.5%)
    d_noise: np.ndarray        # rms relative node-to-node noise of d
    G_noise: np.ndarray        # rms relative noise of the ln Gamma fit behind G
    gamma_energy: np.ndarray   # Gamma from the stored energy, mu R^3
    gamma_work: np.ndarray     # Gamma from the load/unload work, mu R^3
    G: np.ndarray              # dGamma/dA = W/(mu R) at equilibrium
    load_delta: np.ndarray     # delta on the loading curve at each contact size
    load_P: np.ndarray         # P on the loading curve, mu R^2
    unload_delta: np.ndarray   # (n, unload_samples + 2): from loaded to unloaded
    unload_P: np.ndarray
    profiles_r: np.ndarray     # (n, m) unloaded surface profile, current r
    profiles_z: np.ndarray
    newton_iterations: np.ndarray  # per contact size: Newton iterations since the last one
    factorizations: np.ndarray     # per contact size: LU factorisations since the last one
    n_dofs: int
    options: dict
    wall_time: float
    failure: str | None = None

    @property
    def W_over_muR(self) -> np.ndarray:
        return self.G

    @property
    def W_over_sigma(self) -> np.ndarray:
        with np.errstate(divide="ignore"):
            return self.G / self.s if self.s > 0 else np.full_like(self.G, np.inf)


def validate(s: float, phi_max_deg: float, growth: str = "loading") -> None:
    if growth not in GROWTH:
        raise ValueError(f"growth must be one of {GROWTH}, got {growth!r}")
    if not np.isfinite(s) or s < 0:
        raise ValueError(f"s = sigma/(mu R) must be a finite number >= 0, got {s}")
    if s > 1e3:
        raise ValueError(f"s = {s} is beyond the supported range [0, 1000]")
    top = MAX_PHI_DEG if growth == "loading" else MAX_PHI_ROLLING_DEG
    if not np.isfinite(phi_max_deg) or not 0 < phi_max_deg <= top:
        hint = " (a/R <= 1; growth 'rolling' reaches past the equator)" if growth == "loading" else ""
        raise ValueError(f"largest contact angle phi must be in (0, {top:g}] degrees{hint}, "
                         f"got {phi_max_deg}")


def run_march(s: float, phi_max_deg: float = MAX_PHI_DEG,
              options: SolverOptions = SolverOptions(), progress=None,
              surface_elasticity: dict | None = None) -> MarchResult:
    """March the contact from the seed to the contact angle phi_max_deg.

    `surface_elasticity`: moduli of surface_stress.SurfaceLaw on top of s
    (areal_modulus, skin); None, the paper's model, is the default."""
    validate(s, phi_max_deg, options.growth)
    if options.growth == "auto":
        rolling = s >= AUTO_ROLLING_FROM_S
        result = run_march(s, phi_max_deg if rolling else min(phi_max_deg, MAX_PHI_DEG),
                           replace(options, growth="rolling" if rolling else "loading",
                                   record_every=1 if rolling else options.record_every),
                           progress, surface_elasticity)
        result.options = result.options | {"growth": "auto"}
        if not rolling and phi_max_deg > MAX_PHI_DEG and result.failure is None:
            result.failure = (f"growth 'auto' grows by loading below s = {AUTO_ROLLING_FROM_S:g}, "
                              "and loading stops at the equator (90 deg)")
        return result
    if not (isinstance(options.record_every, int) and options.record_every >= 1):
        raise ValueError(f"record_every must be an integer >= 1, got {options.record_every!r}")
    if not (isinstance(options.energy_check_every, int) and options.energy_check_every >= 1):
        raise ValueError("energy_check_every must be an integer >= 1, "
                         f"got {options.energy_check_every!r}")
    if options.record_every != 1 and options.growth == "rolling":
        # rolling records every edge: its cost is the roll, not an unloading
        # ('auto' applies record_every to its loading marches)
        raise ValueError("record_every applies to growth 'loading' (and auto's loading) only")
    if options.a_seed >= 0.5:
        raise ValueError("a_seed must be < 0.5 R")
    if options.growth == "rolling":
        from .rolling import run_rolling_march
        return run_rolling_march(s, phi_max_deg, options, progress, surface_elasticity)
    t_start = time.perf_counter()
    hs = HalfSpace(s, options.mesh, surface_elasticity=surface_elasticity)
    bonds = BondedSet(hs.n_nodes, hs.n_dofs, hs.fixed_dofs, hs.X)
    nodes = hs.surface_nodes
    Xr = hs.X[0, nodes]
    seed = nodes[Xr <= max(options.a_seed, 0.0)]
    bonds.bond(seed, np.column_stack([hs.X[0, seed], -np.sqrt(1 - hs.X[0, seed] ** 2)]))
    k = seed.size
    profile_nodes = nodes[Xr <= options.profile_radius]
    n_vertices = hs.mesh.p.shape[1]  # P2 numbering: vertices first, then edges
    linear = LinearContext(hs, options.linear_solver)
    solve_kw = dict(xtol=options.xtol, max_iter=options.max_newton, linear=linear)

    rec = {key: [] for key in ("phi", "a", "area", "d", "ge", "gw", "ld", "lp", "ud", "up",
                               "pr", "pz", "it", "nf")}
    failure = None
    # The seed is bonded without a loading history: its first state's energy
    # stands in for the work done to reach it (zero when a_seed = 0).
    w_load = None
    prev: tuple | None = None  # (loaded state after bonding, its path rate, stiffness, LU)
    phi_max = np.radians(phi_max_deg)
    carry_its = carry_fact = 0  # work of the mid-side steps, booked on the next record
    vertices_bonded = 0
    while k < nodes.size:
        node = nodes[k]
        try:
            if prev is None:
                start = _seed_state(hs, bonds, node, solve_kw)
                loaded = _touch(hs, bonds, node, start, None, None, solve_kw)
            else:
                start, rate, _, lu = prev
                target = _predicted_touch_depth(hs, start, rate, node)
                guess = (start.x + (target - start.delta) * rate, target) \
                    if np.isfinite(target) else None
                loaded = _touch(hs, bonds, node, start, guess, lu, solve_kw)
            pos = hs.positions(loaded.x, np.array([node]))[0]
            offset = pos - sphere_centre(loaded.delta)
            phi = polar_angle(offset)
            if phi > phi_max:
                break
            if prev is None:
                w_load = hs.energy(loaded.x)
            else:
                # Loading at fixed contact between two touches: Hermite's rule
                # with the end slopes dP/d(delta) of that contact set.
                # A slope from a factorisation handed in from the previous state
                # would be stale; without a fresh one, the trapezoidal rule.
                if loaded.factorizations:
                    w_load += _hermite(start.delta, loaded.delta, start.load, loaded.load,
                                       prev[2], loaded.lu.stiffness)
                else:
                    w_load += 0.5 * (start.load + loaded.load) * (loaded.delta - start.delta)
            bonds.bond(node, offset)
            rate, k_load, lu = fixed_contact_tangent(hs, bonds, loaded, linear)
            if node < n_vertices:
                vertices_bonded += 1
            if node >= n_vertices or vertices_bonded % options.record_every:
                carry_its += loaded.iterations
                carry_fact += loaded.factorizations + 1
                # A mid-side node: bonded, but not a contact size of the
                # table.  Unloading with the contact edge inside a P2 edge
                # puts the edge singularity mid-element; with the edge on
                # vertices only, every recorded state sees the same local
                # discretisation (no vertex/mid-side alternation) and the
                # march does half the unloading work.  record_every > 1
                # skips vertices too (see SolverOptions).
                prev = (loaded, rate, k_load, lu)
                k += 1
                continue
            ns = options.unload_samples
            check = len(rec["phi"]) % options.energy_check_every == 0
            # The unload starts from a fresh factorisation at its predictor (a
            # chord step with the loaded state's rarely descends).  Not with
            # ns = 0: Hermite's rule then takes the unloaded stiffness from
            # the unload's factorisation, so its Newton path is kept as it was.
            unloaded = _unload(hs, bonds, loaded, rate, k_load,
                               lu if ns == 0 and check else None, solve_kw)
            _check_no_penetration(hs, unloaded, nodes[k + 1:])
            its = carry_its + loaded.iterations + unloaded.iterations
            n_fact = carry_fact + loaded.factorizations + unloaded.factorizations + 1
            carry_its = carry_fact = 0
            # Unloading curve at fixed contact, loaded -> unloaded: Hermite's
            # rule on the end slopes, or Simpson's on interior samples.
            deltas = np.linspace(loaded.delta, unloaded.delta, ns + 2)
            loads = [loaded.load]
            # Interior samples: predicted by the cubic Hermite interpolant of
            # the unloading path between its ends (path rates from the loaded
            # state's tangent and from the unload's last factorisation), and
            # solved from a fresh factorisation there: chord steps with the
            # factorisation of either end contract only 2-3 fold per step,
            # so each sample needs one anyway.
            if check and ns > 0:
                rate_un = unloaded.lu.path_rate(hs.n_dofs, hs.n_nodes) \
                    if unloaded.lu is not None else rate
            for j, dj in enumerate(deltas[1:-1] if check else [], start=1):
                w = j / (ns + 1)
                guess = _hermite_path(w, loaded.delta, unloaded.delta, loaded.x, unloaded.x,
                                      rate, rate_un)
                st = _at_depth(hs, bonds, guess, dj, loaded, None, solve_kw)
                loads.append(st.load)
                its += st.iterations
                n_fact += st.factorizations
            if not check:  # no energy check at this size (energy_check_every)
                loads.extend([np.nan] * ns)
            loads.append(0.0)
            if not check:
                w_unload = np.nan
            elif ns == 0:
                if unloaded.factorizations:
                    k_un = unloaded.lu.stiffness
                else:
                    k_un = fixed_contact_tangent(hs, bonds, unloaded, linear)[1]
                    n_fact += 1
                w_unload = _hermite(loaded.delta, unloaded.delta, loaded.load, 0.0, k_load, k_un)
            else:
                w_unload = _integrate(deltas, np.asarray(loads))
        except ConvergenceError as err:
            failure = f"contact step {k} (node at r = {hs.X[0, node]:.4g} R): {err}"
            break
        pr = hs.positions(unloaded.x, profile_nodes)
        rec["phi"].append(phi)
        rec["a"].append(offset[0])
        rec["area"].append(2 * np.pi * (1 - np.cos(phi)))
        rec["d"].append(unloaded.delta)
        rec["ge"].append(hs.energy(unloaded.x))
        rec["gw"].append(w_load + w_unload)
        rec["ld"].append(loaded.delta)
        rec["lp"].append(loaded.load)
        rec["ud"].append(deltas)
        rec["up"].append(loads)
        rec["pr"].append(pr[:, 0])
        rec["pz"].append(pr[:, 1])
        rec["it"].append(its)
        rec["nf"].append(n_fact)
        # Bonding a node where it touches leaves the loaded state in
        # equilibrium: the next loading step follows the path from there.
        prev = (loaded, rate, k_load, lu)
        if progress is not None:
            progress(np.degrees(phi), phi_max_deg)
        k += 1

    return finish(hs, s, options, rec, failure, t_start)


def finish(hs: HalfSpace, s: float, options: SolverOptions, rec: dict, failure: str | None,
           t_start: float) -> MarchResult:
    """The march's records as a MarchResult, with G and the fitted depth."""
    n = len(rec["phi"])
    if n == 0:
        raise ConvergenceError(failure or "the first contact step did not converge")
    arr = {key: np.asarray(v, dtype=float) for key, v in rec.items()}
    if n >= 2 * HALF_WINDOW + 1:
        G, G_noise = energy_release_rate(arr["area"], arr["ge"])
        d_fit, _, d_noise = local_loglog_fit(arr["area"], arr["d"])
    else:
        G = G_noise = d_fit = d_noise = np.full(n, np.nan)
        failure = failure or f"only {n} contact sizes reached: too few to compute G"
    return MarchResult(
        s=float(s), phi=arr["phi"], a_over_R=arr["a"], area=arr["area"], d_over_R=d_fit, d_raw=arr["d"],
        d_noise=d_noise, G_noise=G_noise,
        gamma_energy=arr["ge"], gamma_work=arr["gw"], G=G,
        load_delta=arr["ld"], load_P=arr["lp"],
        unload_delta=arr["ud"].reshape(n, -1), unload_P=arr["up"].reshape(n, -1),
        profiles_r=arr["pr"].reshape(n, -1), profiles_z=arr["pz"].reshape(n, -1),
        newton_iterations=arr["it"].astype(int), factorizations=arr["nf"].astype(int),
        n_dofs=hs.n_dofs,
        options=options.as_dict() | {"domain_radius": hs.domain_radius}
        | ({"surface_elasticity": dict(hs.surface_elasticity)} if hs.surface_elasticity else {}),
        wall_time=time.perf_counter() - t_start, failure=failure)


def _seed_guess(hs: HalfSpace, bonds: BondedSet):
    """First guess of the first loaded state: the sphere at the depth that
    puts the rim of the seeded patch (radius a_b) at the level of the flat
    surface, and every node within distance a_b of the origin lowered onto the
    sphere's shape as a function of that distance.  The surface kink then sits
    on a bonded node, which passes the tension to the sphere; a kink on a free
    node would take a force ~ s a that no cell can resist when s is large."""
    a = float(np.max(hs.X[0, bonds.nodes]))
    delta = 1.0 - np.sqrt(1.0 - a * a)
    rho = np.hypot(hs.X[0], hs.X[1])
    x = hs.reference_state()
    inside = rho <= a
    x[hs.n_nodes + np.nonzero(inside)[0]] = (1.0 - delta) - np.sqrt(1.0 - rho[inside] ** 2)
    return x, delta


def _seed_state(hs: HalfSpace, bonds: BondedSet, node: int, solve_kw: dict) -> State:
    """Equilibrium of the seeded contact at a shallow depth: where the path
    following of the first loading step starts."""
    x, delta = _seed_guess(hs, bonds)
    delta = max(delta, 1e-3 * hs.X[0, node] ** 2)
    return solve_state(hs, bonds, x, delta, mode="fixed", delta=delta, **solve_kw)


def _touch(hs: HalfSpace, bonds: BondedSet, node: int, start: State, guess, lu,
           solve_kw: dict, max_substeps: int = 60) -> State:
    """The loading state at which `node` touches the sphere.

    First from `guess` (predicted along the fixed-contact path), with `lu`
    for the first chord steps; if
    that fails, or there is no guess, by path following at fixed contact from
    the equilibrium `start` (bonding a node where it touches leaves a state in
    equilibrium, so the previous loading state qualifies): Euler predictors
    along the fixed-contact tangent, the step doubled after a success and
    halved after a failure, until the predicted touching depth is within
    reach.  (With strong surface tension the sphere goes much deeper than the
    geometric depth before the next node touches: too far for one Newton
    solve from a flat guess.)"""
    last = None
    if guess is not None:
        try:
            return solve_state(hs, bonds, guess[0], guess[1], mode="touch", node=node, lu=lu,
                               **solve_kw)
        except ConvergenceError as err:
            last = err
    state, step = start, None
    for _ in range(max_substeps):
        dxdd, _, lu = fixed_contact_tangent(hs, bonds, state, solve_kw.get("linear"))
        target = _predicted_touch_depth(hs, state, dxdd, node)
        if step is None:
            step = max(state.delta, 1e-12)
        if target - state.delta <= step:
            try:
                return solve_state(hs, bonds, state.x + (target - state.delta) * dxdd, target,
                                   mode="touch", node=node, lu=lu, **solve_kw)
            except ConvergenceError as err:
                last, step = err, 0.5 * (target - state.delta)
                continue
        d_new = state.delta + step
        try:
            state = solve_state(hs, bonds, state.x + step * dxdd, d_new, mode="fixed",
                                delta=d_new, lu=lu, **solve_kw)
            step *= 2.0
        except ConvergenceError as err:
            last, step = err, step * 0.5
    raise ConvergenceError(f"loading: node at r = {hs.X[0, node]:.4g} R not brought into "
                           f"contact in {max_substeps} sub-steps (last: {last})")


def _predicted_touch_depth(hs, state: State, dxdd: np.ndarray, node: int) -> float:
    g = _gap_of(hs, state, node)
    h = 1e-7 * max(state.delta, 1e-12)
    trial = State(x=state.x + h * dxdd, delta=state.delta + h, load=0.0, iterations=0)
    rate = (_gap_of(hs, trial, node) - g) / h
    return state.delta - g / rate if rate < 0 else np.inf


def _at_depth(hs: HalfSpace, bonds: BondedSet, guess_x: np.ndarray, delta: float,
              start: State, lu, solve_kw: dict, max_substeps: int = 40) -> State:
    """The fixed-contact state at depth `delta`: from `guess_x`, or where that
    fails by path following from the equilibrium `start`."""
    try:
        return solve_state(hs, bonds, guess_x, delta, mode="fixed", delta=delta, lu=lu,
                           **solve_kw)
    except ConvergenceError as err:
        last = err
    state, step = start, abs(delta - start.delta) / 2
    for _ in range(max_substeps):
        dxdd, _, lu = fixed_contact_tangent(hs, bonds, state, solve_kw.get("linear"))
        d_new = delta if abs(delta - state.delta) <= step else \
            state.delta + np.sign(delta - state.delta) * step
        try:
            state = solve_state(hs, bonds, state.x + (d_new - state.delta) * dxdd, d_new,
                                mode="fixed", delta=d_new, lu=lu, **solve_kw)
        except ConvergenceError as err:
            last, step = err, step * 0.5
            continue
        if d_new == delta:
            return state
    raise ConvergenceError(f"fixed-contact state at delta = {delta:.4g} R not reached "
                           f"in {max_substeps} sub-steps (last: {last})")


def _unload(hs: HalfSpace, bonds: BondedSet, loaded: State, rate: np.ndarray, k: float,
            lu, solve_kw: dict, max_substeps: int = 40) -> State:
    """Unload at fixed contact to P = 0.

    Predicted along the fixed-contact tangent at the loaded state (rate,
    stiffness k and its factorisation lu: linear unloading); where the
    unloading is too nonlinear for that, by path following in delta with the
    step halved after each failure.  (Extrapolating earlier unloaded states
    instead would put the new bond where it sat under load while its
    neighbours sit unloaded: a kink that inverts cells when s is large.)"""
    state, step, last = loaded, np.inf, None
    for _ in range(max_substeps):
        target = state.delta - state.load / k
        if abs(target - state.delta) <= step:
            try:
                return solve_state(hs, bonds, state.x + (target - state.delta) * rate, target,
                                   mode="load", load=0.0, lu=lu, **solve_kw)
            except ConvergenceError as err:
                last, step = err, 0.5 * abs(target - state.delta)
                continue
        d_new = state.delta + np.sign(target - state.delta) * step
        try:
            state = solve_state(hs, bonds, state.x + (d_new - state.delta) * rate, d_new,
                                mode="fixed", delta=d_new, lu=lu, **solve_kw)
            rate, k, lu = fixed_contact_tangent(hs, bonds, state, solve_kw.get("linear"))
        except ConvergenceError as err:
            last, step = err, step * 0.5
    raise ConvergenceError(f"unloading did not reach P = 0 in {max_substeps} sub-steps "
                           f"(last: {last})")


def _gap_of(hs: HalfSpace, state: State, node: int) -> float:
    return gap(hs.positions(state.x, np.array([node]))[0], state.delta)


def _hermite(d0: float, d1: float, p0: float, p1: float, k0: float, k1: float) -> float:
    """int_{d0}^{d1} P d(delta) from end values and slopes (exact for cubics)."""
    h = d1 - d0
    return 0.5 * h * (p0 + p1) + h * h / 12.0 * (k0 - k1)


def _hermite_path(w, d0, d1, x0, x1, r0, r1):
    """State at fraction w of the way from (d0, x0) to (d1, x1) on the cubic
    Hermite interpolant with end rates dx/d(delta) r0, r1."""
    h = d1 - d0
    h00, h10 = 2 * w**3 - 3 * w**2 + 1, w**3 - 2 * w**2 + w
    h01, h11 = -2 * w**3 + 3 * w**2, w**3 - w**2
    return h00 * x0 + h01 * x1 + h * (h10 * r0 + h11 * r1)


def _integrate(x: np.ndarray, y: np.ndarray) -> float:
    """int y dx over equally spaced samples: Simpson where the count allows."""
    n = x.size
    h = (x[-1] - x[0]) / (n - 1)
    if n % 2 == 1:
        w = np.ones(n)
        w[1:-1:2], w[2:-1:2] = 4, 2
        return float(h / 3 * np.dot(w, y))
    return float(np.trapezoid(y, x))


def _check_no_penetration(hs: HalfSpace, state: State, free_nodes: np.ndarray) -> None:
    ahead = free_nodes[:40]
    pos = hs.positions(state.x, ahead)
    gaps = np.hypot(pos[:, 0], pos[:, 1] - sphere_centre(state.delta)[1]) - 1.0
    if gaps.size and gaps.min() < -1e-6:
        raise ConvergenceError(f"a free surface node penetrates the sphere (gap {gaps.min():.2e} R)")
