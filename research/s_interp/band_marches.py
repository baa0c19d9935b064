"""Rolling marches on the first band mesh the published table tried (finer
rings past the equator: ring ratio 1.03 from 1.45 R out, the contact
line's two cell layers exempt), up to phi = 170 deg: a table past
the equator on which the interpolation across s is tested.

    OMP_NUM_THREADS=1 python research/s_interp/band_marches.py --s 30 35 70
        [--out research/s_interp/results/band-marches.json]

Written per s: the rows (W/(mu R), d/R, a/R, phi in deg), the reach and
why the march stopped.  Marches at s = 5, 10, 20, 50 and 100 on the same
mesh are in results/first-band-table.json (research/past_equator/band_table.py
then; q_outer 1.03);
bandset() in common.py joins both.  Marches run one after another on one
core.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from contactst._sweep.grid import PUBLISHED_MESH
from contactst.solver import SolverOptions, run_march

sys.path.insert(0, str(Path(__file__).parent))
from common import add_march  # noqa: E402

# The first band the published table tried (its band now: sweep/grid.py BAND)
FIRST_BAND = {"q_outer": 1.03, "grade_start": 1.2, "grade_end": 1.45}
BAND_TIP_RINGS = 2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[30.0, 35.0, 70.0])
    ap.add_argument("--out", type=Path,
                    default=Path(__file__).parent / "results" / "band-marches.json")
    args = ap.parse_args()
    mesh = replace(PUBLISHED_MESH, **FIRST_BAND)
    for s in args.s:
        add_march(args.out, s, run_march(s, 170.0, SolverOptions(mesh=mesh, growth="rolling",
                                                                  tip_rings=BAND_TIP_RINGS)))


if __name__ == "__main__":
    main()
