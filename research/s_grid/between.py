"""The query between a table's marched s: a march at an s the table lacks,
answered from the table, row by row.

    python research/s_grid/between.py --s 35 [--table FILE | --before REV]
        [--out research/s_grid/results/between-s35.json]

The march runs with the published table's options (sweep/grid.py: the
published mesh, growth auto, the contact line's cells exempt on loading
marches, phi up to 150 deg); each of its rows' W/(mu R) is asked of the
table's query (the interpolant built from the table, as the query builds
it), and the relative error in d/R and a/R is reported where the query
answers.  --before REV reads the table from git at that revision.  This is
how the published grid's step from s = 20 to 50 was found too wide.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from contactst._query.interpolant import Interpolant, build_grid
from contactst._query.table import read_marches, shipped_table
from contactst._sweep.grid import preset

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, required=True)
    ap.add_argument("--table", type=Path, default=None)
    ap.add_argument("--before", default=None, help="git revision of the table to read")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    from contactst.solver import run_march

    spec = preset("published")
    r = run_march(args.s, spec.phi_max_deg, spec.solver_for("marches", args.s))
    with tempfile.NamedTemporaryFile(suffix=".h5") as tmp:
        table = args.table or shipped_table()
        if args.before:
            got = subprocess.run(["git", "-C", str(ROOT), "show",
                                  f"{args.before}:data/contactst-table.h5"], capture_output=True)
            if got.returncode != 0:
                raise SystemExit(f"no table at git revision {args.before!r}: "
                                 f"{got.stderr.decode().strip()}")
            tmp.write(got.stdout)
            tmp.flush()
            table = Path(tmp.name)
        d, a = Interpolant(build_grid(read_marches(table))).evaluate(r.W_over_muR, args.s)[:2]
    err_d, err_a = np.abs(d / r.d_over_R - 1), np.abs(a / r.a_over_R - 1)
    ok = np.isfinite(err_d)
    phi = np.degrees(r.phi)
    i, j = int(np.argmax(np.where(ok, err_d, -1))), int(np.argmax(np.where(ok, err_a, -1)))
    out = {"s": args.s, "table": str(args.table or "shipped"), "before": args.before,
           "rows": int(phi.size), "answered": int(ok.sum()), "reach_deg": float(phi[-1]),
           "max_err_d": float(err_d[i]), "at_phi_deg_d": float(phi[i]),
           "max_err_a": float(err_a[j]), "at_phi_deg_a": float(phi[j]),
           "phi_deg": phi.tolist(),  # the errors: null where the query does not answer
           "err_d": [float(e) if k else None for e, k in zip(err_d, ok)],
           "err_a": [float(e) if k else None for e, k in zip(err_a, ok)]}
    print(f"s = {args.s:g}: {out['answered']} of {out['rows']} rows answered; d within "
          f"{out['max_err_d']:.2%} (at {out['at_phi_deg_d']:.0f} deg), a within "
          f"{out['max_err_a']:.2%} (at {out['at_phi_deg_a']:.0f} deg)")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
