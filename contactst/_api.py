"""The write side of the Python API: one march (`solve`) and a sweep (`sweep`).

The read side (`query`, `Table`, `fit`) lives with the table reader and the
fit; ``contactst/__init__.py`` re-exports both.
"""

from __future__ import annotations

import operator

from dataclasses import replace
from pathlib import Path
from typing import Callable, Iterable

from contactst._sweep import grid as sweep_grid
from contactst._sweep.grid import SweepSpec
from contactst._sweep.runner import SweepSummary, run_sweep
from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.options import MAX_PHI_DEG
from contactst.solver.records import MarchResult
from contactst.solver.states import StateWriter


def solve(s: float, phi_max_deg: float = MAX_PHI_DEG, *, growth: str | None = None,
          mesh_ratio: float | None = None, thickness: float | None = None,
          poisson: float = 0.5, tip_rings: int | None = None,
          options: SolverOptions | None = None,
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
        equator; growth 'loading' stops a size or two beyond it, 'rolling'
        and 'auto' from s = 2 up go further).
    growth : {'loading', 'rolling', 'auto'}, optional
        The paper's loading/unloading (the default), zero-load rolling, or
        rolling from s = 2 up and loading below.
    mesh_ratio : float, optional
        Ring ratio q of the graded mesh (default 1.06, mesh-converged);
        larger is coarser and faster.
    thickness : float, optional
        h/R of a gel layer bonded to a rigid base (no slip there); None, the
        default, is a half-space.
    poisson : float, default 0.5
        The gel's small-strain Poisson's ratio, in [0, 0.5] (0.5:
        incompressible).
    tip_rings : int, optional
        Layers of cells around the contact line exempt from the fold guard
        (SolverOptions.tip_rings; 2 in the shipped table's loading marches;
        default 0, none).
    options : SolverOptions, optional
        All options at once; `growth`, `mesh_ratio` and `tip_rings` then
        override theirs.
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
        For an s, angle, thickness or Poisson's ratio outside the ranges above.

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
    if tip_rings is not None:
        opts = replace(opts, tip_rings=operator.index(tip_rings))
    writer = StateWriter(save_states, state_format) if save_states is not None else None
    return run_march(float(s), float(phi_max_deg), opts, progress=progress, on_size=writer,
                     thickness=None if thickness is None else float(thickness),
                     poisson=float(poisson))


def sweep_spec(preset: str = "quick", *, s: Iterable[float] | None = None,
               holdout_s: Iterable[float] | None = None, a_max: float | None = None,
               phi_max_deg: float | None = None, growth: str | None = None,
               mesh_ratio: float | None = None, tension_samples: int | None = None,
               thickness: Iterable[float] | None = None,
               poisson: Iterable[float] | None = None,
               tip_rings: int | None = None) -> SweepSpec:
    """The grid and settings of a sweep: a preset with the given choices put in
    (the arguments of `sweep`).  An explicit `s` is the caller's own grid:
    the preset's held-out marches do not carry over; an explicit ring
    ratio, growth other than the preset's, tension samples or tip rings
    drop the published preset's band past the equator.  `thickness` (h/R of
    a layer on a rigid base, inf: the half-space) and `poisson` add a
    dimension to the grid (every combination with s).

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
        phi_max=phi_max_deg, growth=growth,
        thickness_values=None if thickness is None else tuple(float(v) for v in thickness),
        poisson_values=None if poisson is None else tuple(float(v) for v in poisson),
        tension_samples=tension_samples, tip_rings=tip_rings)
    return spec


def sweep(output: str | Path, *, preset: str = "quick", s: Iterable[float] | None = None,
          holdout_s: Iterable[float] | None = None, a_max: float | None = None,
          phi_max_deg: float | None = None, growth: str | None = None,
          mesh_ratio: float | None = None, tension_samples: int | None = None,
          thickness: Iterable[float] | None = None, poisson: Iterable[float] | None = None,
          tip_rings: int | None = None, spec: SweepSpec | None = None, jobs: int = -1,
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
    preset : {'quick', 'published', 'load', 'thickness', 'poisson'}
        The grid and mesh to start from: 'quick' (5 s values to a/R = 0.5 on a
        coarse mesh), 'published' (the shipped table's), 'load' (the table
        under load's), 'thickness' (s x h/R, layers on a rigid base) or
        'poisson' (s x Poisson's ratio).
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
    thickness, poisson : iterable of float, optional
        h/R of a gel layer on a rigid base (inf: the half-space), or the
        Poisson's ratio: a further dimension of the grid, every combination
        with s.
    tip_rings : int, optional
        Layers of cells around the contact line exempt from the fold guard
        (SolverOptions.tip_rings), instead of the preset's.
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
                          tension_samples=tension_samples, thickness=thickness, poisson=poisson,
                          tip_rings=tip_rings)
    if backend not in ("loky", "dask"):
        raise ValueError(f"backend must be 'loky' or 'dask', got {backend!r}")
    if backend == "dask" and not scheduler:
        raise ValueError("the dask backend needs a scheduler address (e.g. tcp://host:8786)")
    if jobs == 0 or jobs < -1:
        raise ValueError(f"jobs must be a positive number or -1 (all cores), got {jobs}")
    return run_sweep(spec, Path(output), jobs=jobs, backend=backend, scheduler=scheduler,
                     overwrite=overwrite, on_start=on_start, on_record=on_record)




__all__ = ["solve", "sweep", "sweep_spec", "MeshOptions", "SolverOptions"]
