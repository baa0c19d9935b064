"""The typer application every command registers on, and the command line's choices."""

from __future__ import annotations

from enum import Enum

import typer


# A bead's inputs in SI units, declared once for every command that takes
# them (a fresh typer.Option each call: each command owns its parameter).
def work_of_adhesion_option():
    return typer.Option("--work-of-adhesion", "-W", help="Work of adhesion W, N/m (J/m^2).")


def surface_tension_option():
    return typer.Option("--surface-tension", "--sigma",
                        help="Surface tension of the solid sigma, N/m (0 allowed).")


def shear_modulus_option():
    return typer.Option("--shear-modulus", "--mu", help="Shear modulus mu, Pa.")


def youngs_modulus_option():
    return typer.Option("--youngs-modulus", "-E",
                        help="Young's modulus E, Pa (incompressible: mu = E/3).")


def radius_option():
    return typer.Option("--radius", "-R", help="Sphere radius R, m.")


def layer_thickness_option():
    return typer.Option("--thickness",
                        help="Thickness h of the gel layer on its rigid base, m: read from the "
                             "shipped table over h/R (1 to 100), or from --table's.")


def poisson_option():
    return typer.Option("--poisson", "--nu",
                        help="The gel's Poisson's ratio nu: read from the shipped table over nu "
                             "(0.3 to 0.5), or from --table's; E = 2 mu (1 + nu).")


class Growth(str, Enum):
    """How a march grows the contact (SolverOptions.growth); an Enum so the
    command line refuses anything else with exit 2 before any work."""

    loading = "loading"
    rolling = "rolling"
    auto = "auto"


class Preset(str, Enum):
    """The named sweep grids (sweep.grid.preset)."""

    quick = "quick"
    published = "published"
    load = "load"
    thickness = "thickness"
    poisson = "poisson"


class Backend(str, Enum):
    """Where a sweep's marches run."""

    loky = "loky"
    dask = "dask"


class StateFormat(str, Enum):
    """File format of the deformed meshes (`solve --save-states`)."""

    vtu = "vtu"
    xdmf = "xdmf"


app = typer.Typer(
    help="Adhesive contact of a rigid sphere on a soft solid with surface tension "
         "(Xu, Jagota & Hui, Soft Matter 2014). solve and sweep work in dimensionless "
         "units (lengths over R, W over mu R, loads over mu R^2); query takes and "
         "returns SI units.",
    no_args_is_help=True,
    add_completion=False,
)


@app.callback()
def _main() -> None:
    """contactst command line."""


def building(table) -> None:
    """Say on stderr that a table's interpolation grid is being built (once
    per table and contactst version: it is cached)."""
    typer.echo(f"building the interpolation grid of {table}: seconds for each of its layers or "
               "Poisson's ratios, once (it is cached)", err=True)
