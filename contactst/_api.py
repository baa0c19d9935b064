"""The write side of the Python API: one march (`solve`), a sweep (`sweep`)
and a force curve under load (`curve`).

The read side (`query`, `Table`, `fit`) lives with the table reader and the
fit; ``contactst/__init__.py`` re-exports both.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import Callable, Iterable

import numpy as np

from contactst._sweep import grid as sweep_grid
from contactst._sweep.grid import SweepSpec
from contactst._sweep.runner import SweepSummary, run_sweep
from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.options import MAX_PHI_DEG, check
from contactst.solver.records import MarchResult
from contactst.solver.states import StateWriter


def solve(s: float, phi_max_deg: float = MAX_PHI_DEG, *, growth: str | None = None,
          mesh_ratio: float | None = None, options: SolverOptions | None = None,
          save_states: str | Path | None = None, state_format: str = "vtu",
          progress: Callable[[float, float], None] | None = None) -> MarchResult:
    """Grow the contact for one s = sigma/(mu R) and return every contact size.

    Each recorded size is an equilibrium at zero load; W = G = dGamma/dA makes
    it a triad (a/R, W/(mu R), W/sigma), (d/R, W/(mu R), W/sigma).  Every
    number is dimensionless: lengths over R, W over mu R, Gamma over mu R^3.

    Parameters
    ----------
    s : float
        sigma/(mu R), in [0, 1000].
    phi_max_deg : float, default 90
        The largest contact-line polar angle on the sphere, degrees (90: the
        equator; beyond it needs growth 'rolling' or 'auto').
    growth : {'loading', 'rolling', 'auto'}, optional
        The paper's loading/unloading (the default), zero-load rolling, or
        rolling from s = 2 up and loading below.
    mesh_ratio : float, optional
        Ring ratio q of the graded mesh (default 1.06, mesh-converged);
        larger is coarser and faster.
    options : SolverOptions, optional
        All options at once; `growth` and `mesh_ratio` then override theirs.
    save_states : path, optional
        A directory to write the deformed mesh of every contact size into
        (one file each, and a ParaView collection states.pvd).
    state_format : {'vtu', 'xdmf'}
        The files' format.
    progress : callable, optional
        Called as progress(phi_deg, phi_max_deg) after every contact size.

    Returns
    -------
    MarchResult
        Arrays over the contact sizes (phi, a_over_R, d_over_R, W_over_muR,
        W_over_sigma, Gamma, ...); `failure` is None, or why the march stopped
        before phi_max_deg.

    Raises
    ------
    ValueError
        For an s or angle outside the ranges above.

    Examples
    --------
    A coarse march at s = 1 to a contact-line angle of 20 degrees, its last
    state beside Style et al.'s interpolation (eq 12 of the paper):

    >>> import contactst
    >>> from contactst.theory import style_depth
    >>> r = contactst.solve(1.0, 20.0, mesh_ratio=1.15)
    >>> r.failure is None
    True
    >>> print(f"a/R = {r.a_over_R[-1]:.2f}, W/(mu R) = {r.W_over_muR[-1]:.2f}")
    a/R = 0.31, W/(mu R) = 0.06
    >>> bool(abs(r.d_over_R[-1] / style_depth(r.W_over_muR[-1], 1.0) - 1) < 0.05)
    True
    """
    opts = options if options is not None else SolverOptions()
    if growth is not None:
        opts = replace(opts, growth=growth)
    if mesh_ratio is not None:
        opts = replace(opts, mesh=replace(opts.mesh, q=float(mesh_ratio)))
    writer = StateWriter(save_states, state_format) if save_states is not None else None
    return run_march(float(s), float(phi_max_deg), opts, progress=progress, on_size=writer)


def sweep_spec(preset: str = "quick", *, s: Iterable[float] | None = None,
               holdout_s: Iterable[float] | None = None, a_max: float | None = None,
               phi_max_deg: float | None = None, growth: str | None = None,
               mesh_ratio: float | None = None, tension_samples: int | None = None) -> SweepSpec:
    """The grid and settings of a sweep: a preset with the given choices put in
    (the arguments of `sweep`).  An explicit `s` is the caller's own grid:
    the preset's held-out marches do not carry over.

    Examples
    --------
    >>> from contactst._api import sweep_spec
    >>> spec = sweep_spec("quick", s=[0.1, 1.0])
    >>> spec.s_values, spec.a_max, spec.solver.mesh.q
    ((0.1, 1.0), 0.5, 1.15)
    """
    spec = sweep_grid.preset(preset)
    spec = sweep_grid.with_overrides(
        spec, s_values=None if s is None else tuple(float(v) for v in s), a_max=a_max,
        q=mesh_ratio, holdout_s=None if holdout_s is None else tuple(float(v) for v in holdout_s),
        phi_max=phi_max_deg, growth=growth)
    if tension_samples is not None:
        # the fixed-contact curves for equilibria under load (solver/under_load.py)
        spec = replace(spec, solver=replace(spec.solver, tension_samples=int(tension_samples)))
        if spec.solver.growth == "rolling" and spec.solver.tension_samples:
            raise ValueError("tension samples need growth 'loading' (or 'auto', whose loading "
                             "marches take them): a contact grown at zero load has no "
                             "fixed-contact curve")
        check(replace(spec.solver, growth="loading"))
    return spec


def sweep(output: str | Path, *, preset: str = "quick", s: Iterable[float] | None = None,
          holdout_s: Iterable[float] | None = None, a_max: float | None = None,
          phi_max_deg: float | None = None, growth: str | None = None,
          mesh_ratio: float | None = None, tension_samples: int | None = None,
          spec: SweepSpec | None = None, jobs: int = -1,
          backend: str = "loky", scheduler: str | None = None, overwrite: bool = False,
          on_start: Callable[[int, int], None] | None = None,
          on_record: Callable[[dict], None] | None = None) -> SweepSummary:
    """Run one march per s over a grid and store every finished one in an HDF5 file.

    The file is written by this process only, atomically after every march:
    a killed sweep leaves a valid file, and the same call resumes it.

    Parameters
    ----------
    output : path
        The sweep file.  An existing file of the same sweep is resumed.
    preset : {'quick', 'published'}
        The grid and mesh to start from: 'quick' (5 s values to a/R = 0.5 on a
        coarse mesh) or 'published' (the shipped table's).
    s, holdout_s : iterable of float, optional
        s = sigma/(mu R) values instead of the preset's; held-out marches
        (stored under /holdout, on a mesh shifted by half a ring).
    a_max, phi_max_deg : float, optional
        The reach: largest a/R (<= 1), or largest contact-line angle (deg).
    growth : {'loading', 'rolling', 'auto'}, optional
    mesh_ratio : float, optional
        Ring ratio q for every march.
    tension_samples : int, optional
        States on each contact size's fixed-contact curve pulled into tension
        (growth 'loading'; 8 is what `curve` uses): a table of force curves.
    spec : SweepSpec, optional
        The whole grid at once (sweep_spec), instead of the arguments above.
    jobs : int
        Worker processes (-1: all cores).
    backend : {'loky', 'dask'}
        Processes here, or an existing Dask cluster at `scheduler`.
    overwrite : bool
        Replace a file of a different sweep (a file of the same sweep is
        resumed, never wiped).
    on_start, on_record : callable, optional
        Called as on_start(n_to_compute, n_total) before work starts, and
        with each finished march's record.

    Returns
    -------
    SweepSummary
        What was computed now, what was already there, and whether the run
        was interrupted.

    Examples
    --------
    >>> import contactst, tempfile, os
    >>> out = os.path.join(tempfile.mkdtemp(), "two.h5")
    >>> summary = contactst.sweep(out, s=[1.0, 10.0], a_max=0.3, mesh_ratio=1.2, jobs=1)
    >>> len(summary.finished), [r["status"] for r in summary.finished]
    (2, ['complete', 'complete'])
    >>> tuple(float(s) for s in contactst.Table(out).s)
    (1.0, 10.0)
    """
    if spec is None:
        spec = sweep_spec(preset, s=s, holdout_s=holdout_s, a_max=a_max,
                          phi_max_deg=phi_max_deg, growth=growth, mesh_ratio=mesh_ratio,
                          tension_samples=tension_samples)
    if backend not in ("loky", "dask"):
        raise ValueError(f"backend must be 'loky' or 'dask', got {backend!r}")
    if backend == "dask" and not scheduler:
        raise ValueError("the dask backend needs a scheduler address (e.g. tcp://host:8786)")
    if jobs == 0 or jobs < -1:
        raise ValueError(f"jobs must be a positive number or -1 (all cores), got {jobs}")
    return run_sweep(spec, Path(output), jobs=jobs, backend=backend, scheduler=scheduler,
                     overwrite=overwrite, on_start=on_start, on_record=on_record)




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
        raise ValueError(f"{name} = {value:.4g} {unit} is past the pull-off under {control} "
                         f"control ({x_edge:.4g} {unit}): the sphere comes off")
    if value > xb[-1]:
        raise ValueError(f"{name} = {value:.4g} {unit} is beyond the contacts marched (up to "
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


__all__ = ["solve", "sweep", "sweep_spec", "curve", "ForceCurve", "bead_weight", "MeshOptions",
           "SolverOptions"]
