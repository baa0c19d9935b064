"""Steps both growth procedures take: the seeded contact, the first
equilibrium, Simpson's rule, the penetration check and the wedge at the
contact line where a march stops."""

from __future__ import annotations

import numpy as np

from .contact import BondedSet, sphere_centre, wedge_angle
from .equilibrium import ConvergenceError, State, solve_state
from .gel import Gel


def seeded_contact(gel: Gel, a_seed: float) -> tuple[BondedSet, int]:
    """The bonded set with every surface node within r <= a_seed on the
    sphere at its own radius (linear theory of an incompressible solid: no
    radial displacement), and the index in gel.surface_nodes of the first
    free node."""
    bonds = BondedSet(gel.n_nodes, gel.n_dofs, gel.fixed_dofs, gel.X)
    nodes = gel.surface_nodes
    seed = nodes[gel.X[0, nodes] <= a_seed]
    bonds.bond(seed, np.column_stack([gel.X[0, seed], -np.sqrt(1 - gel.X[0, seed] ** 2)]))
    return bonds, seed.size


def seed_guess(gel: Gel, bonds: BondedSet):
    """First guess of the first loaded state: the sphere at the depth that
    puts the rim of the seeded patch (radius a_b) at the level of the flat
    surface, and every node within distance a_b of the origin lowered onto the
    sphere's shape as a function of that distance.  The surface kink then sits
    on a bonded node, which passes the tension to the sphere; a kink on a free
    node would take a force ~ s a that no cell can resist when s is large."""
    a = float(np.max(gel.X[0, bonds.nodes]))
    delta = 1.0 - np.sqrt(1.0 - a * a)
    rho = np.hypot(gel.X[0], gel.X[1])
    x = gel.reference_state()
    inside = rho <= a
    x[gel.n_nodes + np.nonzero(inside)[0]] = (1.0 - delta) - np.sqrt(1.0 - rho[inside] ** 2)
    return x, delta


def seed_state(gel: Gel, bonds: BondedSet, node: int, solve_kw: dict) -> State:
    """Equilibrium of the seeded contact at a shallow depth: where the path
    following of the first step starts."""
    x, delta = seed_guess(gel, bonds)
    delta = max(delta, 1e-3 * gel.X[0, node] ** 2)
    return solve_state(gel, bonds, x, delta, mode="fixed", delta=delta, **solve_kw)


def simpson(x: np.ndarray, y: np.ndarray) -> float:
    """int y dx over equally spaced samples: Simpson where the count allows."""
    n = x.size
    h = (x[-1] - x[0]) / (n - 1)
    if n % 2 == 1:
        w = np.ones(n)
        w[1:-1:2], w[2:-1:2] = 4, 2
        return float(h / 3 * np.dot(w, y))
    return float(np.trapezoid(y, x))


def check_no_penetration(gel: Gel, state: State, free_nodes: np.ndarray) -> None:
    """Refuse a state in which a free surface node ahead lies inside the sphere."""
    ahead = free_nodes[:40]
    pos = gel.positions(state.x, ahead)
    gaps = np.hypot(pos[:, 0], pos[:, 1] - sphere_centre(state.delta)[1]) - 1.0
    if gaps.size and gaps.min() < -1e-6:
        raise ConvergenceError(f"a free surface node penetrates the sphere (gap {gaps.min():.2e} R)")


def march_options(gel: Gel, options_dict: dict) -> dict:
    """What a result records of its options: the options and the domain radius."""
    return options_dict | {"domain_radius": gel.domain_radius}


def wedge_note(sizes: list, bonded: int) -> str:
    """Why a march may have ended, for its stop message: the gel's wedge at
    the contact line at the last recorded size (a records.ContactSize,
    `bonded` surface nodes on the sphere there; contact.wedge_angle).  At
    0 no state with a contact line is left; '' before any size."""
    if not sizes:
        return ""
    last = sizes[-1]
    points = np.column_stack([last.profile_r, last.profile_z])
    if points.shape[0] < bonded + 2:
        return ""
    theta = wedge_angle(points, last.d_raw, bonded)
    return (f"; at the last contact size (phi = {np.degrees(last.phi):.1f} deg) the gel's wedge "
            f"at the contact line was {theta:.0f} deg (at 0 the states with a contact line end; "
            "in the liquid limit it closes as W/sigma tends to 2)")
