"""The `contactst` command.  Heavy imports (numpy, scikit-fem) happen inside the
commands, so `contactst --help` is quick."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import typer

app = typer.Typer(
    help="Adhesive contact of a rigid sphere on a soft solid with surface tension "
         "(Xu, Jagota & Hui, Soft Matter 2014). All solver quantities are "
         "dimensionless: lengths in R, energies per area in mu R, loads in mu R^2.",
    no_args_is_help=True,
    add_completion=False,
)


@app.callback()
def _main() -> None:
    """contactst command line."""


@app.command()
def solve(
    s: float = typer.Option(..., "--s", help="s = sigma/(mu R), dimensionless, 0 <= s <= 1000."),
    phi_max: float = typer.Option(90.0, "--phi-max",
                                  help="Largest contact-line polar angle on the sphere, degrees "
                                       "(90 = contact line at the equator, a/R = 1)."),
    q: float = typer.Option(None, "--mesh-ratio",
                            help="Ring ratio q of the graded mesh (element size ~ (q-1) a at "
                                 "the contact edge); default: the converged default."),
    stride: int = typer.Option(1, "--stride", min=1, help="Print every STRIDE-th contact size."),
    as_json: bool = typer.Option(False, "--json", help="One JSON object per contact size, one per line."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress line on stderr."),
) -> None:
    """Run the load/unload march for one s and print the equilibrium triads."""
    from contactst.solver import MeshOptions, SolverOptions, rows, run_march
    from contactst.solver.equilibrium import ConvergenceError

    if not math.isfinite(s) or s < 0:
        raise typer.BadParameter(f"s must be a finite number >= 0, got {s}", param_hint="--s")
    opts = SolverOptions() if q is None else SolverOptions(mesh=MeshOptions(q=q))
    progress = _progress_printer() if sys.stderr.isatty() and not quiet else None
    try:
        result = run_march(s, phi_max, opts, progress=progress)
    except (ValueError, ConvergenceError) as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    if progress is not None:
        sys.stderr.write("\n")
    table = rows(result)[::stride]
    if as_json:
        for row in table:
            typer.echo(json.dumps(row))
    else:
        typer.echo(f"# s = sigma/(mu R) = {s:g}; {result.n_dofs} unknowns; "
                   f"{result.wall_time:.1f} s wall. All columns dimensionless: "
                   "a/R, d/R, W/(mu R), W/sigma, Gamma/(mu R^3).")
        typer.echo(f"{'phi[deg]':>9} {'a/R':>9} {'d/R':>10} {'W/muR':>11} {'W/sigma':>10} "
                   f"{'Gamma':>11} {'newton':>6}")
        for r in table:
            ws = "inf" if r["W_over_sigma"] is None else f"{r['W_over_sigma']:.5g}"
            typer.echo(f"{r['phi_deg']:9.3f} {r['a_over_R']:9.5f} {r['d_over_R']:10.4e} "
                       f"{r['W_over_muR']:11.5e} {ws:>10} {r['Gamma']:11.4e} "
                       f"{r['newton_iterations']:6d}")
    if result.failure:
        typer.echo(f"march stopped early: {result.failure}", err=True)
        raise typer.Exit(1)


@app.command()
def sweep(
    output: Path = typer.Option(Path("sweep.h5"), "--output", "-o",
                                help="The sweep file (HDF5). An existing file of the same sweep "
                                     "is resumed: only missing grid points are computed."),
    preset: str = typer.Option("published", "--preset",
                               help="Grid and mesh: 'quick' (4 s values, coarse mesh, a/R <= 0.5, "
                                    "~1 min on 2 cores) or 'published' (the shipped table's grid, "
                                    "converged mesh)."),
    s_values: list[str] = typer.Option(None, "--s",
                                       help="s = sigma/(mu R) values instead of the preset's: "
                                            "numbers, comma lists '0,0.1,1', log ranges "
                                            "'log:0.01:100:9'; repeatable."),
    holdout: list[str] = typer.Option(None, "--holdout-s",
                                      help="s values of held-out marches (stored under /holdout, "
                                           "on a mesh shifted by half a ring) to test the query "
                                           "with; same forms as --s."),
    a_max: float = typer.Option(None, "--a-max",
                                help="Largest contact radius a/R of every march, <= 1 "
                                     "(1 = contact line at the equator)."),
    q: float = typer.Option(None, "--mesh-ratio", help="Ring ratio q of the graded mesh "
                                                       "(about ln(a_max/a_seed)/ln q contact sizes)."),
    jobs: int = typer.Option(-1, "--jobs", "-j", help="Worker processes (-1: all cores)."),
    backend: str = typer.Option("loky", "--backend",
                                help="'loky' (worker processes here) or 'dask' (an existing "
                                     "Dask cluster; needs --scheduler and contactst[dask])."),
    scheduler: str = typer.Option(None, "--scheduler", help="Dask scheduler address, tcp://host:8786."),
    overwrite: bool = typer.Option(False, "--overwrite",
                                   help="Replace an existing sweep file of a different sweep."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar and no per-march lines."),
) -> None:
    """Run one march per s over a grid and store the triads in an HDF5 file.

    Exit status: 0 when every grid point reached a_max, 1 when some stopped
    early or failed (the file records why), 2 for bad input, 130 when
    interrupted (the file keeps every finished point; run again to resume)."""
    from contactst.sweep import StoreError, parse_s_values, read_status, run_sweep
    from contactst.sweep import grid as sweep_grid
    from contactst.sweep.progress import SweepProgress, describe

    try:
        spec = sweep_grid.preset(preset)
        spec = sweep_grid.with_overrides(
            spec, s_values=parse_s_values(s_values) if s_values else None, a_max=a_max, q=q,
            holdout_s=parse_s_values(holdout) if holdout else None)
        if jobs == 0 or jobs < -1:
            raise ValueError(f"--jobs must be a positive number or -1 (all cores), got {jobs}")
        if backend not in ("loky", "dask"):
            raise ValueError(f"--backend must be 'loky' or 'dask', got {backend!r}")
        if backend == "dask" and not scheduler:
            raise ValueError("--backend dask needs --scheduler ADDRESS (e.g. tcp://host:8786)")
    except ValueError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    typer.echo(describe(spec, preset, output, jobs, backend, scheduler))
    progress = SweepProgress(enabled=not quiet, log=not quiet)
    try:
        with progress:
            summary = run_sweep(spec, output, jobs=jobs, backend=backend, scheduler=scheduler,
                                overwrite=overwrite, on_start=progress.start,
                                on_record=progress.record)
    except StoreError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    except RuntimeError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    status = read_status(output)
    n_done = len(status)
    if summary.interrupted:
        typer.echo(f"interrupted after {summary.wall_time:.0f} s: {n_done} of {summary.total} "
                   f"marches are stored in {output}; run the same command again to resume.", err=True)
        raise typer.Exit(130)
    typer.echo(f"{n_done} of {summary.total} marches in {output} "
               f"({len(summary.finished)} computed now in {summary.wall_time:.0f} s wall, "
               f"{summary.skipped} already there).")
    bad = [r for r in status if r["status"] != "complete"]
    if bad:
        typer.echo(f"{len(bad)} march(es) did not reach a/R = {spec.a_max:g}:", err=True)
        for r in bad:
            held = " (held out)" if r["role"] == "holdout" else ""
            typer.echo(f"  s = {r['s']:g}{held}: {r['status']}, {r['n_sizes']} contact sizes; "
                       f"{r['failure'].splitlines()[0] if r['failure'] else ''}", err=True)
        raise typer.Exit(1)


def _progress_printer():
    import time

    t0 = time.perf_counter()

    def show(phi_deg: float, phi_max_deg: float) -> None:
        sys.stderr.write(f"\rcontact line at phi = {phi_deg:6.2f} of {phi_max_deg:g} deg, "
                         f"{time.perf_counter() - t0:6.0f} s elapsed")
        sys.stderr.flush()

    return show


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
