"""What a sweep tells its user: the grid before work starts, a progress bar
(jobs done, elapsed, ETA) on a terminal, one line per finished grid point."""

from __future__ import annotations

import math
import os
import sys

from contactst.solver.options import AUTO_ROLLING_FROM_S

from .grid import BAND, BAND_TIP_RINGS, SweepSpec


def describe(spec: SweepSpec, preset: str, output, jobs: int, backend: str,
             scheduler: str | None) -> str:
    s_list = ", ".join(f"{s:g}" for s in spec.s_values)
    axes = {"thickness": "h/R (layer on a rigid base; inf: half-space)",
            "poisson": "Poisson's ratio"}
    n_points, n_held = len(spec.points()), len(spec.holdout_points())
    m = spec.solver.mesh
    workers = (f"Dask cluster at {scheduler}" if backend == "dask" else
               f"{os.cpu_count() if jobs == -1 else jobs} worker process(es)")
    return "\n".join([
        f"contactst sweep -> {output}  (preset {preset}; every quantity dimensionless)",
        f"  s = sigma/(mu R): {s_list}"
        + ("" if len(spec.parameters) > 1 else f"  ({n_points} marches)"),
        *[f"  x {axes[a]}: " + ", ".join(f"{v:g}" for v in getattr(spec, f"{a}_values"))
          for a in spec.parameters[1:]],
        *([f"  = {n_points} marches"] if len(spec.parameters) > 1 else []),
        *(["  held out (to test the query; mesh shifted by half a ring): s = "
           + ", ".join(f"{s:g}" for s in spec.holdout_s)
           + "".join(f"; {a} = " + ", ".join(
               f"{v:g}" for v in getattr(spec, f"holdout_{a}") or getattr(spec, f"{a}_values"))
               for a in spec.parameters[1:])
           + f" ({n_held} marches)"] if spec.holdout_s else []),
        f"  contact sizes: every {_ordinal(spec.solver.record_every)}surface vertex from "
        f"a/R = {spec.solver.a_seed:g} to "
        + (f"{spec.a_max:g} (contact line up to {spec.phi_max_deg:.1f} deg)"
           if spec.phi_max is None else f"contact-line angle phi = {spec.phi_max:g} deg")
        + f", about {spec.contact_sizes_estimate()} per march"
        + ("" if spec.solver.growth == "loading" else f"; grown by {spec.solver.growth}"),
        f"  mesh: ring ratio q = {m.q:g} out to {m.r_fine:g} R, domain radius "
        + ("max(200, 50 s) R" if m.domain_radius is None else f"{m.domain_radius:g} R")
        + ("; a layer's lateral extent 50 max(h, (s h^3/3)^(1/4)), between 2 h and that"
           if "thickness" in spec.parameters and m.domain_radius is None else "")
        + ("" if spec.solver.growth != "auto" else
           f"\n  growth auto: the paper's loading below s = {AUTO_ROLLING_FROM_S:g} "
           "(to a size or two past the equator), rolling at zero load from there up"
           + ("" if spec.seam_s is None else
              f"; at s = {spec.seam_s:g} also by loading, the seam's other side "
              f"({len(spec.seam_points())} march(es))")),
        *([f"  band: from s = {spec.band_from_s:g} up the rolling marches on rings graded to "
           f"ratio {BAND['q_outer']:g} between {BAND['grade_start']:g} and "
           f"{BAND['grade_end']:g} R and back to q between {BAND['return_start']:g} and "
           f"{BAND['return_end']:g} R, the contact line's {BAND_TIP_RINGS} cell layers exempt "
           "from the fold guard"]
          if spec.band_from_s is not None else []),
        *([f"  under load: every contact size's fixed-contact curve pulled into tension at up to "
           f"{spec.solver.tension_samples} states (growth loading)"]
          if spec.solver.tension_samples else []),
        f"  run on: {workers}",
    ])


def _ordinal(n: int) -> str:
    return "" if n == 1 else {2: "second ", 3: "third "}.get(n, f"{n}th ")


# How the log names a march that is not a table point.
ROLE_NOTE = {"holdout": " (held out)", "seam": " (by loading, the seam's other side)"}


def format_record(record: dict) -> str:
    """One line per finished grid point, for the log."""
    p = ", ".join(f"{k} = {v:g}" for k, v in record["point"].items())
    p += ROLE_NOTE.get(record.get("role"), "")
    r = record["result"]
    if r is None:
        return f"{p}: FAILED after {record['wall_time']:.0f} s: {record['failure'].splitlines()[0]}"
    a = r.a_over_R.max() if r.a_over_R.size else math.nan
    phi = math.degrees(r.phi[-1]) if r.phi.size else math.nan
    # past the equator a/R turns over: the contact-line angle says how far
    reach = f"a/R = {a:.3f}" if not phi > 90 else f"phi = {phi:.1f} deg"
    line = f"{p}: {r.phi.size} contact sizes to {reach}, {record['wall_time']:.0f} s"
    if record.get("peak_memory"):
        line += f", peak memory {record['peak_memory'] / 2**30:.2f} GiB"
    if record["status"] != "complete":
        line += f"; stopped early: {record['failure']}"
    return line


class SweepProgress:
    """A rich progress bar on stderr when stderr is a terminal (off otherwise,
    so logs stay clean), and one line per finished point unless quiet."""

    def __init__(self, enabled: bool = True, log: bool = True):
        self.enabled, self.log = enabled, log
        self._bar = None
        self._task = None

    def __enter__(self):
        if self.enabled and sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                                       TimeElapsedColumn, TimeRemainingColumn)

            self._bar = Progress(TextColumn("marches"), BarColumn(), MofNCompleteColumn(),
                                 TextColumn("elapsed"), TimeElapsedColumn(),
                                 TextColumn("ETA"), TimeRemainingColumn(),
                                 console=Console(stderr=True))
            self._bar.__enter__()
        return self

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.__exit__(*exc)
        return False

    def start(self, pending: int, total: int) -> None:
        if self.log and total > pending:
            self._print(f"resuming: {total - pending} of {total} marches already stored; "
                        f"computing {pending}")
        if self._bar is not None:
            self._task = self._bar.add_task("sweep", total=pending)

    def record(self, record: dict) -> None:
        if self.log:
            self._print(format_record(record))
        if self._bar is not None:
            self._bar.advance(self._task)

    def _print(self, text: str) -> None:
        if self._bar is not None:
            self._bar.console.print(text, markup=False, highlight=False)
        else:
            print(text, file=sys.stderr, flush=True)
