"""The Python API under load: a bead's force curve (`curve`), its states at a
load or an approach, and a heavy bead's weight.  SI units at this edge; the
physics is solver/under_load.py's, in the march's dimensionless units."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.options import MAX_PHI_DEG


class OffTheCurve(ValueError):
    """A load or an approach the force curve has no stable state for: past
    the pull-off (the sphere comes off) or beyond the contacts marched."""


@dataclass(frozen=True)
class ForceCurve:
    """The equilibrium force curve of a bead, SI units (m, N), one point per
    contact size of the march behind it, approach and retract alike.

    `stable_under_load` and `stable_under_displacement` say where a state is
    stable under that control (dP/da > 0, d delta/da > 0): a retract under
    load control jumps off at `pull_off_load` (the most tensile load), under
    displacement control at the smallest approach, `pull_off_delta`.  delta
    is the sphere's approach from first contact (positive: pushed in)."""

    a: np.ndarray
    delta: np.ndarray
    P: np.ndarray
    stable_under_load: np.ndarray
    stable_under_displacement: np.ndarray
    pull_off_load: float          # N
    pull_off_load_a: float        # m
    pull_off_delta: float         # m
    pull_off_delta_load: float    # N, the load where displacement control lets go
    pull_off_delta_a: float       # m
    s: float                      # sigma/(mu R), dimensionless
    W_over_muR: float             # dimensionless
    W: float
    sigma: float
    mu: float
    R: float

    @property
    def pull_off_over_piWR(self) -> float:
        """|P_c| / (pi W R): 1.5 for JKR, 1 in the liquid-like limit (dimensionless)."""
        return abs(self.pull_off_load) / (np.pi * self.W * self.R)

    def at_load(self, P: float) -> dict:
        """The equilibrium at load P (N; negative pulls) that is stable under
        load control: the contact radius a and the approach delta (m; delta
        is the depth of the sphere's lowest point), along the stable branch."""
        edge_delta = float(np.interp(self.pull_off_load_a, self.a, self.delta))
        a, delta = _stable_state(P, self.P, self.delta, self.a, self.pull_off_load_a,
                                 self.pull_off_load, edge_delta, "P", "N", "load")
        return {"P": float(P), "a": a, "delta": delta, "control": "load"}

    def at_displacement(self, delta: float) -> dict:
        """The equilibrium at approach delta (m) that is stable under
        displacement control: a (m) and the load P (N)."""
        a, P = _stable_state(delta, self.delta, self.P, self.a, self.pull_off_delta_a,
                             self.pull_off_delta, self.pull_off_delta_load, "delta", "m",
                             "displacement")
        return {"delta": float(delta), "a": a, "P": P, "control": "displacement"}


def _stable_state(value, x, y, a, a_edge, x_edge, y_edge, name, unit, control):
    """a and y at x = value on the branch stable under the control of x (the
    contacts from the pull-off at a_edge up, where x rises with a)."""
    keep = a >= a_edge
    xb, ab, yb = (np.append(x_edge, x[keep]), np.append(a_edge, a[keep]),
                  np.append(y_edge, y[keep]))
    if value < x_edge:
        raise OffTheCurve(f"{name} = {value:.4g} {unit} is past the pull-off under {control} "
                         f"control ({x_edge:.4g} {unit}): the sphere comes off")
    if value > xb[-1]:
        raise OffTheCurve(f"{name} = {value:.4g} {unit} is beyond the contacts marched (up to "
                         f"{xb[-1]:.4g} {unit} at a = {ab[-1]:.4g} m)")
    return float(np.interp(value, xb, ab)), float(np.interp(value, xb, yb))


@lru_cache(maxsize=8)
def _march_under_load(s: float, phi_max_deg: float, mesh_ratio: float, a_seed: float):
    """The march behind a force curve; kept, so that the curve, its states at
    a load and at an approach in one process take one march."""
    opts = SolverOptions(mesh=MeshOptions(q=mesh_ratio), a_seed=a_seed, tension_samples=8)
    return run_march(s, phi_max_deg, opts)


def _stored_march_under_load(path: Path, s: float):
    """The march at s of a sweep file, with its fixed-contact curves."""
    from contactst._sweep.store import StoreError, read_march, read_status

    if not path.is_file():
        raise ValueError(f"table {path} does not exist")
    try:
        status = read_status(path)
    except (OSError, StoreError) as err:
        raise ValueError(f"cannot read the sweep file {path}: {err}") from None
    marches = [r for r in status if r["role"] == "marches" and r["n_sizes"]]
    match = [r for r in marches if np.isclose(r["s"], s, rtol=1e-9, atol=1e-15)]
    if not match:
        raise ValueError(f"{path} has no march at s = {s:.6g} (its s: "
                         + ", ".join(f"{r['s']:g}" for r in marches) + ")")
    march = read_march(path, match[0]["label"])
    if march.tension_delta.shape[1] == 0:
        raise ValueError(f"the march at s = {s:g} in {path} has no tension samples: "
                         "make the sweep with --tension-samples")
    return march


G_STANDARD = 9.80665  # m/s^2


def bead_weight(R: float, density: float, fluid_density: float = 0.0) -> float:
    """The buoyant weight of a sphere, N, as a compressive load (positive):
    (4/3) pi R^3 (rho - rho_fluid) g."""
    if not (np.isfinite(density) and density > 0 and np.isfinite(fluid_density)
            and fluid_density >= 0):
        raise ValueError("densities must be finite, the bead's > 0 and the fluid's >= 0 (kg/m^3)")
    return 4.0 / 3.0 * np.pi * R ** 3 * (density - fluid_density) * G_STANDARD


def curve(W, sigma, R, *, mu=None, E=None, mesh_ratio: float = 1.15,
          phi_max_deg: float | None = None, table: str | Path | None = None) -> ForceCurve:
    """The force curve of a sphere on a gel with surface tension: the load P
    against the approach delta and the contact radius a, with the pull-off
    under load and under displacement control.

    One FE march under load is run for s = sigma/(mu R), every contact
    size's fixed-contact curve continued into tension (solver/under_load.py),
    and the equilibrium W = G found on each.  On the coarse default mesh
    (q = 1.15) the pull-off at s = 0 is within 1% of JKR's; pass
    mesh_ratio=1.06 for the converged mesh (minutes).

    Parameters
    ----------
    W, sigma : float
        Work of adhesion and surface tension, N/m.
    R : float
        Sphere radius, m.
    mu, E : float
        The gel's shear or Young's modulus, Pa (E = 3 mu); one of them.
    mesh_ratio : float
        Ring ratio q of the mesh.
    phi_max_deg : float, optional
        The largest contact angle marched (default: twice the zero-load
        contact radius of eqs 12-13, below the equator).
    table : path, optional
        A sweep file made with tension samples (``contactst sweep
        --tension-samples 8``): its march at this s is used instead of a new
        one (a fraction of a second).  Its s grid must hold this s.

    Examples
    --------
    JKR's pull-off, 1.5 pi W R, for a stiff gel (s = 0.003):

    >>> import contactst
    >>> c = contactst.curve(W=0.02, sigma=0.001, E=1e6, R=1e-3)
    >>> print(f"{c.pull_off_over_piWR:.2f}")
    1.49
    """
    from contactst._query.api import checked_inputs
    from contactst.solver.under_load import FixedContactCurves
    from contactst.theory import style_contact_radius, style_depth

    v = {k: float(np.asarray(x)) for k, x in checked_inputs(W, sigma, R, mu, E).items()}
    s = v["sigma"] / (v["mu"] * v["R"])
    w = v["W"] / (v["mu"] * v["R"])
    if table is not None:
        march = _stored_march_under_load(Path(table), s)
    else:
        if phi_max_deg is None:
            a0 = float(style_contact_radius(style_depth(w, s), s)) if s > 0 else \
                float(np.cbrt(9 * np.pi / 8 * w))
            phi_max_deg = float(np.degrees(np.arcsin(min(0.99, 2.0 * a0))))
        else:
            a0 = float(np.sin(np.radians(phi_max_deg))) / 2
        # the seed well below the pull-off contacts (JKR: a0/3.3 under displacement control)
        a_seed = min(SolverOptions().a_seed, 0.1 * a0)
        march = _march_under_load(s, min(phi_max_deg, MAX_PHI_DEG), float(mesh_ratio), a_seed)
    c = FixedContactCurves(march).equilibrium_curve(w)
    ended = int(np.sum(~np.isfinite(march.tension_P[:, -1])))
    why = (f" {ended} of the march's {march.phi.size} contact sizes could not be pulled the "
           "whole way into tension (a cell at the contact edge nearly inverts under tension)"
           if ended else "")
    if c.a_over_R.size < 5:
        raise ValueError(f"too few equilibrium states under load at s = {s:.3g}, "
                         f"W/(mu R) = {w:.3g} (dimensionless): {c.a_over_R.size} were formed, "
                         f"the march reached a/R = {march.a_over_R.max():.3f}."
                         + why + (f"; the march stopped: {march.failure}" if march.failure else ""))
    try:
        P_c, a_c = c.pull_off_load_control()
        d_min, a_d, P_d = c.pull_off_displacement_control()
    except ValueError as err:
        raise ValueError(f"no pull-off at s = {s:.3g}, W/(mu R) = {w:.3g} (dimensionless): "
                         f"{err}.{why}") from None
    R_, F = v["R"], v["mu"] * v["R"] ** 2
    return ForceCurve(
        a=c.a_over_R * R_, delta=c.delta * R_, P=c.P * F,
        stable_under_load=np.gradient(c.P, c.a_over_R) > 0,
        stable_under_displacement=np.gradient(c.delta, c.a_over_R) > 0,
        pull_off_load=P_c * F, pull_off_load_a=a_c * R_, pull_off_delta=d_min * R_,
        pull_off_delta_load=P_d * F, pull_off_delta_a=a_d * R_, s=s, W_over_muR=w,
        W=v["W"], sigma=v["sigma"], mu=v["mu"], R=R_)


__all__ = ["curve", "ForceCurve", "OffTheCurve", "bead_weight"]
