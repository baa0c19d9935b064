"""Marches at the held-out s on the table's own (unshifted) mesh, with the
published table's options: the reference that separates the query's error
across s from the held-out marches' own mesh difference.

    OMP_NUM_THREADS=1 python research/s_interp/direct_marches.py --s 35 70 15
        [--out research/s_interp/results/direct-marches.json]

The held-out marches run on a mesh shifted by half a ring, so their rows
differ from a march at the same s on the table's mesh by a discretisation
difference of their own.  Written per s: the rows (W/(mu R), d/R, a/R,
phi in deg), the reach and why the march stopped.  Marches run one after
another on one core.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from contactst._sweep.grid import preset
from contactst.solver import run_march

sys.path.insert(0, str(Path(__file__).parent))
from common import add_march  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[35.0, 70.0, 15.0])
    ap.add_argument("--out", type=Path,
                    default=Path(__file__).parent / "results" / "direct-marches.json")
    args = ap.parse_args()
    spec = preset("published")
    for s in args.s:
        add_march(args.out, s, run_march(s, spec.phi_max_deg, spec.solver_for("marches", s)))


if __name__ == "__main__":
    main()
