"""Make data/examples/style-like-beads.csv: Style-like beads from the FE
surface with known W and sigma plus 3% noise.

    python data/examples/make_example.py            # from the repository root

Three gels (E = 85, 250, 500 kPa), ten glass beads each, R log-spaced from
3 to 30 um, W = 60 mN/m, sigma = 40 mN/m on every gel (Xu et al. fitted
52-64 and 32-43 mN/m to Style et al.'s data).  d
and a are the shipped table's answers (contactst._query) times (1 + 0.03
eps), eps standard normal from numpy's default_rng(SEED), drawn gel by gel
(all d, then all a).  --soft adds Style et al.'s softest gel, E = 3 kPa,
with the beads the table answers (all 10: their contact lines sit at 84 to
111 deg, 9 of them past the equator)."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from contactst._fit.synthetic import synthetic_beads
from contactst._query.cache import load_interpolant
from contactst._query.table import shipped_table

W, SIGMA, NOISE, SEED = 0.060, 0.040, 0.03, 2014
GELS = {"A": 85e3, "B": 250e3, "C": 500e3}
R = np.geomspace(3e-6, 30e-6, 10)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-o", "--output", type=Path,
                   default=Path(__file__).with_name("style-like-beads.csv"))
    p.add_argument("--soft", action="store_true", help="add a 3 kPa gel 'S' (beads in reach only)")
    args = p.parse_args()
    gels = dict(GELS, S=3e3) if args.soft else GELS
    interp = load_interpolant(shipped_table())
    rng = np.random.default_rng(SEED)
    lines = [
        "# Synthetic Style-like beads from the contactst FE surface (the shipped table),",
        f"# true W = {W * 1e3:g} mN/m, sigma = {SIGMA * 1e3:g} mN/m on every gel, {100 * NOISE:g}% "
        "Gaussian noise on d and a,",
        f"# numpy default_rng({SEED}); made by: python data/examples/make_example.py"
        + (" --soft" if args.soft else ""),
        "# Columns: gel label, E [Pa], R, d, a [micrometres]: contactst fit FILE --units um",
        "gel,E,R,d,a",
    ]
    for g, E in gels.items():
        beads, left_out = synthetic_beads(interp, W, SIGMA, E, R, noise=NOISE, rng=rng)
        if left_out.size:
            lines.insert(4, f"# gel {g}: beads R = {', '.join(f'{x * 1e6:.3g}' for x in left_out)} "
                            "um left out (outside the table's reach)")
        for i in range(len(beads)):
            lines.append(f"{g},{E:g},{beads.R[i] * 1e6:.4f},{beads.d[i] * 1e6:.4f},"
                         f"{beads.a[i] * 1e6:.4f}")
    args.output.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
