"""How long a compressible gel's no-slip contact remembers the march's first contact.

    python benchmarks/seed_memory.py [--out benchmarks/seed-memory-result.json]

A march starts from a contact of radius a_seed made at once.  On a
compressible gel no slip makes the contact history-dependent, so the first
contact sizes grown from the seed differ from a contact grown continuously.
Two marches at s = 0, nu = 0.3, with a_seed = 0.01 and 0.005 (the mesh's
innermost ring at or below a_seed), give ln(d/d_12) (the query's depth
correction; constant with a in small-strain JKR) at multiples of a_seed;
where it settles is the march's value at a/R = 0.05.  The query's table over
nu starts at query.table.SEED_MEMORY a_seed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np

import contactst
from contactst._query.interpolant import corrections
from contactst._query.table import SEED_MEMORY
from contactst.solver import SolverOptions

NU = 0.3
MULTIPLES = (1.0, 1.5, 2.0, 2.5, 3.0)


def march(a_seed: float) -> dict:
    base = SolverOptions()
    opts = dataclasses.replace(base, a_seed=a_seed,
                               mesh=dataclasses.replace(base.mesh,
                                                        r_inner=min(base.mesh.r_inner, a_seed)))
    t0 = time.perf_counter()
    r = contactst.solve(0.0, 3.0, poisson=NU, options=opts)
    X, d, a = (np.asarray(v, float) for v in (r.W_over_muR, r.d_over_R, r.a_over_R))
    ok = np.isfinite(X) & (X > 0)
    c_d, _ = corrections(X[ok], 0.0, d[ok], np.degrees(np.asarray(r.phi)[ok]))
    settled = float(np.interp(np.log(0.05), np.log(a[ok]), c_d))
    at = {f"{m:g}": float(np.interp(np.log(m * a_seed), np.log(a[ok]), c_d)) for m in MULTIPLES}
    return {"a_seed": a_seed, "wall_s": round(time.perf_counter() - t0, 1),
            "c_d_settled": settled, "c_d_at_multiple": at,
            "depth_error_at_multiple": {k: float(np.expm1(settled - v)) for k, v in at.items()}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="benchmarks/seed-memory-result.json")
    args = ap.parse_args()
    res = {"date": time.strftime("%Y-%m-%d"), "s": 0.0, "poisson": NU,
           "seed_memory": SEED_MEMORY, "marches": [march(0.01), march(0.005)]}
    Path(args.out).write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
