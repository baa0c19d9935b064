"""One query from Python: depth and contact radius of a bead, in SI units.

A 10 um sphere (W = 50 mN/m) on a gel of E = 85 kPa whose surface tension is
40 mN/m sits in the elastocapillary transition (s = sigma/(mu R) = 0.14).
The answer comes from the shipped FE table; beside it, Style et al.'s
interpolation between JKR and the liquid limit (eq 12 of the paper).
Arrays work too: one call answers every bead of a data set.

    python examples/ex02_query.py
"""

import numpy as np

import contactst
from contactst.theory import style_depth


def main() -> float:
    r = contactst.query(W=0.05, sigma=0.04, E=85e3, R=10e-6)
    print(f"d = {r.d * 1e6:.3f} um, a = {r.a * 1e6:.3f} um, contact line at "
          f"{r.phi:.1f} deg ({r.regime}; s = {r.s:.3f}, dimensionless)")
    eq12 = style_depth(r.W_over_muR, r.s)
    print(f"eq (12): d/R = {eq12:.4f} against the table's {r.d_over_R:.4f}")

    radii = np.array([3e-6, 10e-6, 30e-6])        # three beads at once
    many = contactst.query(W=0.05, sigma=0.04, E=85e3, R=radii)
    for R, d in zip(radii, many.d):
        print(f"  R = {R * 1e6:4.0f} um: d = {d * 1e6:.3f} um")
    return float(r.d_over_R / eq12 - 1)


if __name__ == "__main__":
    main()
