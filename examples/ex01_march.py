"""One march: a rigid sphere on a gel without surface tension (s = 0), against JKR.

At s = 0 the model is the JKR problem at large deformation; for small
contacts W/(mu R) must approach JKR's 8 (a/R)^3 / (9 pi) (eq 1).  A coarse
mesh (q = 1.15) to a contact-line angle of 15 degrees takes a few seconds.

    python examples/ex01_march.py
"""

import numpy as np

import contactst
from contactst.theory import jkr_work


def main() -> float:
    r = contactst.solve(0.0, 15.0, mesh_ratio=1.15)
    i = np.nanargmin(np.abs(r.a_over_R - 0.1))  # the contact size nearest a/R = 0.1
    error = r.W_over_muR[i] / jkr_work(r.a_over_R[i]) - 1
    print(f"s = 0, a/R = {r.a_over_R[i]:.3f}: W/(mu R) = {r.W_over_muR[i]:.3e} "
          f"(JKR {jkr_work(r.a_over_R[i]):.3e}), {100 * error:+.1f}%  [dimensionless]")
    return float(error)


if __name__ == "__main__":
    main()
