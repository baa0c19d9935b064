"""The query against a table's held-out marches (its /holdout group: s between
the table's own, on a mesh shifted by half a ring), row by row: what the
benchmarks, the studies and the tests judge a table by."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from contactst.solver.options import AUTO_ROLLING_FROM_S

from .cache import load_interpolant
from .interpolant import INSIDE, Interpolant
from .table import Marches, read_marches


def across_seam(march_s: np.ndarray, s, seam_s: float = AUTO_ROLLING_FROM_S) -> np.ndarray:
    """Whether each s lies between a march below the growth seam and one at
    or above it (the table's march s values `march_s`, ascending)."""
    s = np.asarray(s, float)
    j = np.clip(np.searchsorted(march_s, s, side="right") - 1, 0, march_s.size - 2)
    return (march_s[j] < seam_s) & (march_s[j + 1] >= seam_s)


@dataclass
class HeldOut:
    """The held-out rows and the query's answer at each: d and a, whether it
    is inside the table (the others are NaN), the relative errors, and
    whether the row's s lies across the growth seam."""

    rows: Marches
    d_over_R: np.ndarray
    a_over_R: np.ndarray
    inside: np.ndarray
    err_d: np.ndarray
    err_a: np.ndarray
    across_seam: np.ndarray


def held_out(table: Path, interp: Interpolant | None = None) -> HeldOut:
    """The query (the table's own interpolant, or `interp`) at every row of
    the table's held-out marches, at that row's W/(mu R) and s (and its
    value of the table's further parameter, h/R or nu, if it spans one)."""
    interp = interp or load_interpolant(table)
    rows = read_marches(table, "holdout")
    t = getattr(rows, interp.axis) if interp.axis else None
    d, a, code, _ = interp.evaluate(rows.W_over_muR, rows.s, t)
    return HeldOut(rows=rows, d_over_R=d, a_over_R=a, inside=code == INSIDE,
                   err_d=np.abs(d / rows.d_over_R - 1), err_a=np.abs(a / rows.a_over_R - 1),
                   across_seam=across_seam(interp.grid.march_s, rows.s))
