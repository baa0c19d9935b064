"""What every figure module shares: a new matplotlib Figure and how a
figure is written as a PNG.

Figures are drawn on `matplotlib.figure.Figure` objects, not through
pyplot, so no backend is chosen or forced here: saving a Figure renders it
with Agg whatever backend the calling program uses.  matplotlib (the plot
extra) is imported when a figure is made, so the analysis functions of
these modules work without it."""

from __future__ import annotations

from pathlib import Path

# No "Software" entry (matplotlib's version) in the PNG: the same figure
# gives the same bytes whatever the installed matplotlib writes there.
PNG_METADATA = {"Software": None}


def new_figure(**kwargs):
    """A matplotlib Figure (figsize, layout, ... as for Figure)."""
    from matplotlib.figure import Figure

    return Figure(**kwargs)


def save_png(fig, path: Path, dpi: int) -> Path:
    """Write the figure as a PNG at `dpi` without version metadata."""
    path = Path(path)
    fig.savefig(path, dpi=dpi, metadata=PNG_METADATA)
    return path
