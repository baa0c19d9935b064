"""`contactst sweep`: marches over a grid of s, stored in one HDF5 file."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import Backend, Growth, Preset, app


@app.command()
def sweep(
    output: Annotated[Path, typer.Option(
        "--output", "-o", help="The sweep file (HDF5). An existing file of the same sweep "
                               "is resumed: only missing grid points are computed.")
    ] = Path("sweep.h5"),
    preset: Annotated[Preset, typer.Option(
        "--preset", help="Grid and mesh: 'quick' (5 s values, coarse mesh, a/R <= 0.5, "
                         "~10 s on 2 cores), 'published' (the shipped table's grid, "
                         "converged mesh), 'load' (the shipped table under load: the "
                         "shared s grid (published's but 1.5, 15 and 30) grown under load "
                         "with tension samples, to a/R = 0.5), 'thickness' (that s grid x "
                         "5 h/R from 1 to 100, "
                         "layers on a rigid base) or 'poisson' (that s grid x nu = 0.3, "
                         "0.4, 0.45, 0.5).")
    ] = Preset.published,
    s_values: Annotated[Optional[list[str]], typer.Option(
        "--s", "-s", help="s = sigma/(mu R) values instead of the preset's: numbers, comma "
                          "lists '0,0.1,1', log ranges 'log:0.01:100:9'; repeatable.")] = None,
    holdout: Annotated[Optional[list[str]], typer.Option(
        "--holdout-s", help="s values of held-out marches (stored under /holdout, on a mesh "
                            "shifted by half a ring) to test the query with; same forms as "
                            "--s.")] = None,
    thickness: Annotated[Optional[list[str]], typer.Option(
        "--thickness", help="h/R values of a gel layer on a rigid base, a second dimension "
                            "of the grid ('inf': the half-space); same forms as --s.")] = None,
    poisson: Annotated[Optional[list[str]], typer.Option(
        "--poisson", help="The gel's Poisson's ratios, a dimension of the grid (0.5: "
                          "incompressible); same forms as --s.")] = None,
    a_max: Annotated[Optional[float], typer.Option(
        "--a-max", help="Largest contact radius a/R of every march, <= 1 (1 = contact line "
                        "at the equator).")] = None,
    phi_max: Annotated[Optional[float], typer.Option(
        "--phi-max", help="Largest contact-line polar angle, degrees, instead of --a-max; "
                          "loading stops a size or two past 90 (the equator), rolling (and "
                          "auto from s = 2 up) goes further.")] = None,
    growth: Annotated[Optional[Growth], typer.Option(
        "--growth", help="'loading' (the paper's procedure), 'rolling' (contact grown at "
                         "zero load) or 'auto' (rolling from s = 2 up); default: the "
                         "preset's (another drops the published preset's band of finer "
                         "rings past the equator).")] = None,
    q: Annotated[Optional[float], typer.Option(
        "--mesh-ratio", help="Ring ratio q of the graded mesh (about ln(a_max/a_seed)/ln q "
                             "contact sizes); drops the published preset's band past the "
                             "equator.")] = None,
    tension_samples: Annotated[Optional[int], typer.Option(
        "--tension-samples", min=0,
        help="Also pull each contact size's fixed-contact curve into tension at this many "
             "states (growth loading; 8 for force curves: contactst curve --table).")] = None,
    tip_rings: Annotated[Optional[int], typer.Option(
        "--tip-rings", min=0,
        help="Layers of cells around the contact line exempt from the fold guard "
             "(growth loading, and auto below s = 2); default: the preset's (2 in "
             "'published').")] = None,
    jobs: Annotated[int, typer.Option("--jobs", "-j",
                                      help="Worker processes (-1: all cores).")] = -1,
    backend: Annotated[Backend, typer.Option(
        "--backend", help="'loky' (worker processes here) or 'dask' (an existing Dask "
                          "cluster; needs --scheduler and contactst[dask]).")] = Backend.loky,
    scheduler: Annotated[Optional[str], typer.Option(
        "--scheduler", help="Dask scheduler address, tcp://host:8786.")] = None,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Replace an existing sweep file of a different sweep (a file of "
                            "the same sweep is resumed, never wiped).")] = False,
    quiet: Annotated[bool, typer.Option(
        "--quiet", help="No progress bar and no per-march lines.")] = False,
) -> None:
    """Run one march per s over a grid and store the triads in an HDF5 file.

    Exit status: 0 when every grid point reached its reach, 1 when some stopped
    early or failed (the file records why), 2 for bad input, 130 when
    interrupted (the file keeps every finished point; run again to resume)."""
    import contactst
    from contactst._api import sweep_spec
    from contactst._sweep import StoreError, parse_s_values, read_status
    from contactst._sweep.progress import ROLE_NOTE, SweepProgress, describe

    try:
        spec = sweep_spec(preset.value, s=parse_s_values(s_values) if s_values else None,
                          holdout_s=parse_s_values(holdout) if holdout else None, a_max=a_max,
                          phi_max_deg=phi_max, growth=None if growth is None else growth.value,
                          mesh_ratio=q, tension_samples=tension_samples,
                          thickness=parse_s_values(thickness) if thickness else None,
                          poisson=parse_s_values(poisson) if poisson else None,
                          tip_rings=tip_rings)
        if jobs == 0 or jobs < -1:
            raise ValueError(f"--jobs must be a positive number or -1 (all cores), got {jobs}")
        if backend is Backend.dask and not scheduler:
            raise ValueError("--backend dask needs --scheduler ADDRESS (e.g. tcp://host:8786)")
    except ValueError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    typer.echo(describe(spec, preset.value, output, jobs, backend.value, scheduler))
    progress = SweepProgress(enabled=not quiet, log=not quiet)
    try:
        with progress:
            summary = contactst.sweep(output, spec=spec, jobs=jobs, backend=backend.value,
                                      scheduler=scheduler, overwrite=overwrite,
                                      on_start=progress.start, on_record=progress.record)
    except (StoreError, RuntimeError, ValueError) as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    status = read_status(output)
    n_done = len(status)
    if summary.interrupted:
        typer.echo(f"interrupted after {summary.wall_time:.0f} s: {n_done} of {summary.total} "
                   f"marches are stored in {output}; run the same command again to resume.", err=True)
        raise typer.Exit(130)
    if summary.worker_error:
        typer.echo(f"a worker process died ({summary.worker_error}); the sweep stopped with "
                   f"{n_done} of {summary.total} marches stored in {output}. Out of memory? "
                   "Try fewer --jobs; run the same command again to go on.", err=True)
        raise typer.Exit(1)
    typer.echo(f"{n_done} of {summary.total} marches in {output} "
               f"({len(summary.finished)} computed now in {summary.wall_time:.0f} s wall, "
               f"{summary.skipped} already there).")
    bad = [r for r in status if r["status"] != "complete"]
    if bad:
        typer.echo(f"{len(bad)} march(es) did not reach {spec.reach()}:", err=True)
        for r in bad:
            held = ROLE_NOTE.get(r["role"], "")
            where = ", ".join(f"{k} = {r[k]:g}" for k in spec.parameters)
            typer.echo(f"  {where}{held}: {r['status']}, {r['n_sizes']} contact sizes; "
                       f"{r['failure'].splitlines()[0] if r['failure'] else ''}", err=True)
        raise typer.Exit(1)


@app.command()
def export(
    table: Annotated[Path, typer.Argument(help="A sweep file (HDF5).")],
    output: Annotated[Optional[Path], typer.Option(
        "--output", "-o", help="CSV file (default: stdout); with --hdf5 the HDF5 copy.")] = None,
    hdf5: Annotated[bool, typer.Option(
        "--hdf5", help="Instead of CSV, a small HDF5 copy of the sweep file with what the "
                       "query and the fit read (every march's attributes and per-size data, "
                       "table and held-out), without surface profiles and load curves; not "
                       "resumable.")] = False,
) -> None:
    """Write a sweep file's triads as CSV: one row per contact size (s, phi_deg,
    a/R, d/R, W/(mu R), W/sigma, Gamma, ...; all dimensionless); or, with
    --hdf5, its triads-only HDF5 copy."""
    import sys

    from contactst._sweep.export import export_csv, export_triads_h5

    try:
        if hdf5:
            if output is None:
                raise ValueError("--hdf5 needs --output FILE.h5")
            n = export_triads_h5(table, output)
            typer.echo(f"{n} marches copied to {output} ({output.stat().st_size / 1e6:.2f} MB)")
            return
        if output is None:
            n = export_csv(table, sys.stdout)
        else:
            tmp = output.with_name(f".{output.name}.tmp")
            with open(tmp, "w", newline="") as fh:
                n = export_csv(table, fh)
            tmp.replace(output)
    except (OSError, ValueError) as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    if output is not None:
        typer.echo(f"{n} rows written to {output}")
