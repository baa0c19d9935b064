"""Compare two sweep files march by march: same grid, same status, the same
numbers to solver tolerance.

    python benchmarks/compare_tables.py A.h5 B.h5 [--rtol 1e-6]

Prints, per march, the largest relative difference of a/R, d/R, W/(mu R)
and Gamma, and how many of those values differ at all (0: bitwise equal);
exits 1 if the grids or statuses differ or a difference exceeds rtol
(--rtol 0: bitwise).  (`make table-check` recomputes the published table and runs this
against the shipped one.)
"""

from __future__ import annotations

import argparse
import sys

import h5py
import numpy as np

from contactst._sweep.grid import ROLES

FIELDS = ("a_over_R", "d_over_R", "W_over_muR", "Gamma")


def compare(a_path: str, b_path: str, rtol: float) -> bool:
    ok = True
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        for role in ROLES:
            names_a, names_b = sorted(a.get(role, {})), sorted(b.get(role, {}))
            if names_a != names_b:
                print(f"/{role}: different marches: {names_a} vs {names_b}")
                ok = False
                continue
            for name in names_a:
                ga, gb = a[role][name], b[role][name]
                sa, sb = ga.attrs["status"], gb.attrs["status"]
                line = f"/{role}/{name}: {sa}"
                if sa != sb:
                    print(f"{line}: status differs ({sb})")
                    ok = False
                    continue
                if "phi" not in ga:
                    print(line)
                    continue
                if ga["phi"].shape != gb["phi"].shape:
                    print(f"{line}: {ga['phi'].shape[0]} vs {gb['phi'].shape[0]} contact sizes")
                    ok = False
                    continue
                worst, differ = {}, 0
                for f in FIELDS:
                    x, y = ga[f][()], gb[f][()]
                    fin = np.isfinite(x) & np.isfinite(y)
                    worst[f] = float(np.max(np.abs(y[fin] / x[fin] - 1))) if fin.any() else 0.0
                    differ += int(np.sum(~((x == y) | (np.isnan(x) & np.isnan(y)))))
                bad = max(worst.values()) > rtol or (rtol == 0 and differ > 0)
                ok &= not bad
                print(f"{line}, {ga['phi'].shape[0]} sizes, max rel diff "
                      + ", ".join(f"{k} {v:.1e}" for k, v in worst.items())
                      + f"; {differ} values differ" + ("  <-- over rtol" if bad else ""))
    return ok


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rtol", type=float, default=1e-6)
    args = ap.parse_args()
    ok = compare(args.a, args.b, args.rtol)
    print("same to rtol = %g" % args.rtol if ok else "DIFFERENT")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
