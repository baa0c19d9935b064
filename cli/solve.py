"""`contactst solve`: one march, printed as a table or JSON lines."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import Growth, StateFormat, app


@app.command()
def solve(
    s: Annotated[float, typer.Option("--s", "-s",
                                     help="s = sigma/(mu R), dimensionless, 0 <= s <= 1000.")],
    phi_max: Annotated[float, typer.Option(
        "--phi-max", help="Largest contact-line polar angle on the sphere, degrees "
                          "(90 = contact line at the equator, a/R = 1; loading stops a size or "
                          "two past it, rolling goes further).")] = 90.0,
    q: Annotated[Optional[float], typer.Option(
        "--mesh-ratio", help="Ring ratio q of the graded mesh (element size ~ (q-1) a at "
                             "the contact edge); default: the converged 1.06.")] = None,
    growth: Annotated[Growth, typer.Option(
        "--growth", help="How the contact grows: 'loading' (the paper's: push, then unload "
                         "at each size; stops a size or two past the equator), 'rolling' "
                         "(at zero load; phi up to 170 deg allowed, the march stops where a cell at the "
                         "contact line would fold) or 'auto' (rolling from s = 2 up, "
                         "loading below).")] = Growth.loading,
    thickness: Annotated[Optional[float], typer.Option(
        "--thickness", help="h/R: the gel is a layer of thickness h bonded to a rigid base "
                            "(h/R >= 0.1); default: a half-space.")] = None,
    poisson: Annotated[float, typer.Option(
        "--poisson", help="The gel's small-strain Poisson's ratio, 0 <= nu <= 0.5 "
                          "(0.5: incompressible, the default).")] = 0.5,
    tip_rings: Annotated[int, typer.Option(
        "--tip-rings", min=0,
        help="Layers of cells around the contact line exempt from the fold guard (the field "
             "there is singular); the march then stops on its global checks instead (the "
             "contact line advancing, the energy balance within 0.2%). The shipped table's "
             "loading marches use 2; growth 'auto' applies it below s = 2 only.")] = 0,
    save_states: Annotated[Optional[Path], typer.Option(
        "--save-states", help="Write the deformed mesh of every contact size into this "
                              "directory (displacement, pressure, J, surface stretch; "
                              "ParaView: open states.pvd).")] = None,
    state_format: Annotated[StateFormat, typer.Option(
        "--state-format", help="File format of --save-states.")] = StateFormat.vtu,
    stride: Annotated[int, typer.Option("--stride", min=1,
                                        help="Print every STRIDE-th contact size.")] = 1,
    as_json: Annotated[bool, typer.Option(
        "--json", help="One JSON object per contact size, one per line.")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress line on stderr.")] = False,
) -> None:
    """Run the march for one s and print the equilibrium triads.

    Exit status: 0 when the march reached --phi-max, 1 when it stopped early
    (the sizes it reached are printed, and why it stopped), 2 for bad input."""
    import contactst
    from contactst.solver.equilibrium import ConvergenceError

    if not math.isfinite(s) or s < 0:
        raise typer.BadParameter(f"s must be a finite number >= 0, got {s}", param_hint="--s")
    progress = _progress_printer() if sys.stderr.isatty() and not quiet else None
    try:
        result = contactst.solve(s, phi_max, growth=growth.value, mesh_ratio=q,
                                 thickness=thickness, poisson=poisson, tip_rings=tip_rings,
                                 save_states=save_states, state_format=state_format.value,
                                 progress=progress)
    except (ValueError, ConvergenceError, OSError) as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    if progress is not None:
        sys.stderr.write("\n")
    table = result.rows()[::stride]
    if as_json:
        for row in table:
            typer.echo(json.dumps(row))
    else:
        gel = ("half-space" if thickness is None else f"layer h/R = {thickness:g} on a rigid base")
        typer.echo(f"# s = sigma/(mu R) = {s:g}; {gel}, Poisson's ratio {poisson:g}; "
                   f"{result.n_dofs} unknowns; "
                   f"{result.wall_time:.1f} s wall. All columns dimensionless: "
                   "a/R, d/R, W/(mu R), W/sigma, Gamma/(mu R^3).")
        typer.echo(f"{'phi[deg]':>9} {'a/R':>9} {'d/R':>10} {'W/muR':>11} {'W/sigma':>10} "
                   f"{'Gamma':>11} {'newton':>6}")
        for r in table:
            ws = "inf" if r["W_over_sigma"] is None else f"{r['W_over_sigma']:.5g}"
            typer.echo(f"{r['phi_deg']:9.3f} {r['a_over_R']:9.5f} {r['d_over_R']:10.4e} "
                       f"{r['W_over_muR']:11.5e} {ws:>10} {r['Gamma']:11.4e} "
                       f"{r['newton_iterations']:6d}")
    n_tip = int((result.tip_states > 0).sum())
    if n_tip:
        typer.echo(f"# {n_tip} of {result.phi.size} contact sizes (from a/R = "
                   f"{result.a_over_R[result.tip_states > 0][0]:.3f}) have states accepted with "
                   "the contact line's cells folded (--tip-rings): judged by the energy balance "
                   "and the contact line advancing", err=True)
    if save_states is not None:
        typer.echo(f"# deformed meshes of {result.phi.size} contact sizes in {save_states}/ "
                   "(ParaView: states.pvd)", err=True)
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
