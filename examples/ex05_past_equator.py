"""Past the sphere's equator: a liquid-like gel (s = 1000) grown at zero load.

When surface tension dominates (s = sigma/(mu R) >> 1) the gel wets the
sphere like a liquid: d/R = W/sigma (eq 7), and the contact line passes the
equator once W/sigma > 1.  Growth 'rolling' lays the gel onto the sphere at
zero load, past 90 degrees; a coarse mesh (q = 1.12) reaches 120 degrees in
seconds.

    python examples/ex05_past_equator.py
"""

import numpy as np

import contactst


def main() -> float:
    r = contactst.solve(1000.0, 120.0, growth="rolling", mesh_ratio=1.12)
    phi = np.degrees(r.phi)
    i = int(np.nanargmax(np.where(np.isfinite(r.G), phi, -1)))  # the last size with a G
    error = r.d_over_R[i] / r.W_over_sigma[i] - 1
    print(f"s = 1000, contact line at {phi[i]:.1f} deg: d/R = {r.d_over_R[i]:.4f}, "
          f"W/sigma = {r.W_over_sigma[i]:.4f} (liquid limit d/R = W/sigma), "
          f"{100 * error:+.2f}%  [dimensionless]")
    return float(error)


if __name__ == "__main__":
    main()
