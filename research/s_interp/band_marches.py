"""Rolling marches on the band mesh (finer rings past the equator, as
research/past_equator/band_table.py: ring ratio 1.03 from 1.45 R out, the
contact line's two cell layers exempt), up to phi = 170 deg: a table past
the equator on which the interpolation across s is tested.

    OMP_NUM_THREADS=1 python research/s_interp/band_marches.py --s 30 35 70
        [--out research/s_interp/results/band-marches.json]

Written per s: the rows (W/(mu R), d/R, a/R, phi in deg), the reach and
why the march stopped.  Marches at s = 5, 10, 20, 50 and 100 on the same
mesh are in research/past_equator/results/band-table.json (q_outer 1.03);
bandset() in common.py joins both.  Marches run one after another on one
core.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from contactst._sweep.grid import PUBLISHED_MESH
from contactst.solver import SolverOptions, run_march

BAND = {"q_outer": 1.03, "grade_start": 1.2, "grade_end": 1.45}
BAND_TIP_RINGS = 2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[30.0, 35.0, 70.0])
    ap.add_argument("--out", type=Path,
                    default=Path(__file__).parent / "results" / "band-marches.json")
    args = ap.parse_args()
    mesh = replace(PUBLISHED_MESH, **BAND)
    out = json.loads(args.out.read_text()) if args.out.exists() else {}
    for s in args.s:
        r = run_march(s, 170.0, SolverOptions(mesh=mesh, growth="rolling",
                                               tip_rings=BAND_TIP_RINGS))
        out[f"{s:g}"] = {"s": s, "reach_deg": float(np.degrees(r.phi[-1])), "failure": r.failure,
                         "W_over_muR": r.W_over_muR.tolist(), "d_over_R": r.d_over_R.tolist(),
                         "a_over_R": r.a_over_R.tolist(), "phi_deg": np.degrees(r.phi).tolist()}
        print(f"s = {s:g}: {len(r.phi)} rows, reach {np.degrees(r.phi[-1]):.1f} deg", flush=True)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
