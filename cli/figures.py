"""`contactst figures`: the paper's figures from a sweep table."""

from __future__ import annotations

from pathlib import Path

import typer

from .app import app


@app.command()
def figures(
    table: Path = typer.Option(None, "--table", help="Sweep file (default: the shipped table)."),
    out_dir: Path = typer.Option(Path("docs/figures"), "--out", help="Directory for the PNGs."),
) -> None:
    """The paper's figures (3a, 3b, 4a, 4b-d, 6) and a regime map as PNGs, with
    the closed-form theories overlaid, and, for a table whose marches pass
    phi = 95 deg, d/R, W/sigma and Gamma through the equator (needs pip install
    'contactst[plot]')."""
    from contactst._query.table import shipped_table

    try:
        from contactst.figures.paper import make_all
    except ImportError as err:
        typer.echo(f"error: {err}; install the plot extra: pip install 'contactst[plot]'", err=True)
        raise typer.Exit(2)
    for path in make_all(table or shipped_table(), out_dir):
        typer.echo(f"wrote {path}")
