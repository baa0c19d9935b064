"""Three resolutions of the band past the equator: how much W and d move
between them, at the contact-line angles all three reach.

    python research/past_equator/band_resolutions.py [--s 10 20] [--jobs 2]
        [--out research/past_equator/results/band-resolutions.json]

Each s is marched by rolling on the published mesh with the band's grading
(sweep/grid.py BAND: from 1.3 to 1.7 R) brought down to three ring ratios,
Q_OUTER (the table's 1.01 in the middle), the contact line's two cell
layers exempt from the fold guard, up to phi = 170 deg.  Reported per s:
each march's reach, and for each pair the largest relative difference of
W/(mu R) and d/R at phi = 90, 91, ... up to each of PHI_UP_TO that all
three reach (monotone interpolation in phi), and the table's band against
the finest.
"""

from __future__ import annotations

import argparse
import json
import sys
from itertools import combinations
from pathlib import Path

from joblib import Parallel, delayed

from contactst._sweep.grid import BAND, BAND_TIP_RINGS

sys.path.insert(0, str(Path(__file__).parent))
from band_table import format_differences, largest_difference, march  # noqa: E402

Q_OUTER = (1.015, BAND["q_outer"], 1.0075)
PHI_UP_TO = (120.0, 130.0, 135.0, 140.0, 150.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, nargs="+", default=[10.0, 20.0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results"
                                         / "band-resolutions.json"))
    args = ap.parse_args()
    runs = Parallel(n_jobs=args.jobs)(delayed(march)(s, q) for s in args.s for q in Q_OUTER)
    out = {"band": BAND, "q_outer": list(Q_OUTER), "tip_rings": BAND_TIP_RINGS, "s": {}}
    for s in args.s:
        mine = {r["q_outer"]: r for r in runs if r["s"] == s}
        top = min(r["reach_deg"] for r in mine.values())
        pairs = {}
        for qa, qb in combinations(Q_OUTER, 2):
            pairs[f"{qa:g} vs {qb:g}"] = {f"{up:g}": largest_difference(mine[qa], mine[qb], up)
                                          for up in PHI_UP_TO if up <= top}
        out["s"][f"{s:g}"] = {"reach_deg": {f"{q:g}": mine[q]["reach_deg"] for q in Q_OUTER},
                              "common_reach_deg": top, "pairs": pairs,
                              "marches": list(mine.values())}
        table_vs_finest = pairs[f"{BAND['q_outer']:g} vs {Q_OUTER[-1]:g}"]
        print(f"s = {s:g}: reach " + ", ".join(f"{q:g}: {mine[q]['reach_deg']:.1f}"
                                              for q in Q_OUTER)
              + " deg; the table's band against the finest: "
              + format_differences(table_vs_finest))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w") as fh:
        json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
