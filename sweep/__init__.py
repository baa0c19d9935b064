"""contactst._sweep: the solver fanned out over a grid of s = sigma/(mu R).

    from contactst._sweep import preset, run_sweep
    summary = run_sweep(preset("quick"), "quick.h5", jobs=2)

The grid and presets are in ``grid``, the HDF5 layout in ``store`` (its
docstring is the file format), the parallel run in ``runner``.
"""

from .grid import PRESETS, SweepSpec, parse_s_values, preset, with_overrides
from .runner import SweepSummary, run_point, run_sweep
from .store import StoreError, read_status

__all__ = ["SweepSpec", "preset", "PRESETS", "parse_s_values", "with_overrides", "run_sweep",
           "run_point", "SweepSummary", "StoreError", "read_status"]
