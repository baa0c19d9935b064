"""`contactst figures`: the paper's figures from a sweep table."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import app


@app.command()
def figures(
    table: Annotated[Optional[Path], typer.Option(
        "--table", help="Sweep file (default: the shipped table).")] = None,
    out_dir: Annotated[Path, typer.Option("--out", help="Directory for the PNGs.")]
        = Path("docs/figures"),
) -> None:
    """The paper's figures (3a, 3b, 4a, 4b-d, 6) and a regime map as PNGs, with
    the closed-form theories overlaid, and, for a table whose marches pass
    phi = 95 deg, d/R, W/sigma and Gamma through the equator (needs pip install
    'contactst[plot]')."""
    try:
        import matplotlib  # noqa: F401  (the plot extra)
    except ImportError as err:
        typer.echo(f"error: {err}; install the plot extra: pip install 'contactst[plot]'", err=True)
        raise typer.Exit(2)
    from contactst._query.table import shipped_table
    from contactst.figures.paper import make_all

    try:
        written = make_all(table or shipped_table(), out_dir)
    except ValueError as err:  # not a sweep file, or one without the marches a figure needs
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    for path in written:
        typer.echo(f"wrote {path}")
