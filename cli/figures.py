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
    deformed: Annotated[bool, typer.Option(
        "--deformed/--no-deformed",
        help="Also draw the deformed mesh at the contact line for s = 0.1, 1 and 10 "
             "(deformed.png; runs three coarse marches, about 10-20 s).")] = True,
) -> None:
    """The paper's figures (3a, 3b, 4a, 4b-d, 6) and a regime map as PNGs, with
    the closed-form theories overlaid; for a table whose marches pass
    phi = 95 deg, d/R, W/sigma and Gamma through the equator; and the deformed
    gel at the contact line (needs pip install 'contactst[plot]')."""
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
    if deformed:
        from contactst.figures.deformed import make

        written.append(make(out_dir))
    for path in written:
        typer.echo(f"wrote {path}")
