"""`contactst solve`: one march, printed as a table or JSON lines."""

from __future__ import annotations

import sys
import json
import math

import typer

from .app import Growth, app


@app.command()
def solve(
    s: float = typer.Option(..., "--s", help="s = sigma/(mu R), dimensionless, 0 <= s <= 1000."),
    phi_max: float = typer.Option(90.0, "--phi-max",
                                  help="Largest contact-line polar angle on the sphere, degrees "
                                       "(90 = contact line at the equator, a/R = 1; past 90 "
                                       "needs --growth rolling or auto)."),
    q: float = typer.Option(None, "--mesh-ratio",
                            help="Ring ratio q of the graded mesh (element size ~ (q-1) a at "
                                 "the contact edge); default: the converged default."),
    growth: Growth = typer.Option(Growth.loading, "--growth",
                               help="How the contact grows: 'loading' (the paper's: push, then "
                                    "unload at each size; stops at the equator) or 'rolling' "
                                    "(at zero load; phi up to 170 deg allowed, the march stops "
                                    "where a cell at the contact line would invert) or 'auto' "
                                    "(rolling from s = 2 up, loading below)."),
    areal_modulus: float = typer.Option(0.0, "--areal-modulus",
                                        help="Surface elasticity Lambda/(mu R), dimensionless: the "
                                             "surface stress is sigma + Lambda (J_s - 1), J_s the "
                                             "surface's areal stretch (default 0: the paper's "
                                             "constant surface tension)."),
    skin: float = typer.Option(0.0, "--skin",
                               help="A neo-Hookean skin of the gel of thickness ell/R, dimensionless "
                                    "(default 0).  Surface elasticity is an extension beyond the "
                                    "paper: the sweep and the query do not carry it."),
    stride: int = typer.Option(1, "--stride", min=1, help="Print every STRIDE-th contact size."),
    as_json: bool = typer.Option(False, "--json", help="One JSON object per contact size, one per line."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress line on stderr."),
) -> None:
    """Run the march for one s and print the equilibrium triads."""
    from contactst.solver import MeshOptions, SolverOptions, rows, run_march
    from contactst.solver.equilibrium import ConvergenceError

    if not math.isfinite(s) or s < 0:
        raise typer.BadParameter(f"s must be a finite number >= 0, got {s}", param_hint="--s")
    opts = SolverOptions(growth=growth.value) if q is None else \
        SolverOptions(mesh=MeshOptions(q=q), growth=growth.value)
    surface = {k: v for k, v in (("areal_modulus", areal_modulus), ("skin", skin)) if v}
    progress = _progress_printer() if sys.stderr.isatty() and not quiet else None
    try:
        result = run_march(s, phi_max, opts, progress=progress, surface_elasticity=surface)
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
        law = "".join(f"; {name} = {v:g}" for name, v in (("Lambda/(mu R)", areal_modulus),
                                                             ("skin ell/R", skin)) if v)
        typer.echo(f"# s = sigma/(mu R) = {s:g}{law}; {result.n_dofs} unknowns; "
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


def _progress_printer():
    import time

    t0 = time.perf_counter()

    def show(phi_deg: float, phi_max_deg: float) -> None:
        sys.stderr.write(f"\rcontact line at phi = {phi_deg:6.2f} of {phi_max_deg:g} deg, "
                         f"{time.perf_counter() - t0:6.0f} s elapsed")
        sys.stderr.flush()

    return show
