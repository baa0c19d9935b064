"""Fit W and sigma to beads on a gel, with 95% intervals.

The beads are the package's example: synthetic Style-like beads on three
gels, made from the FE table at W = 60 mN/m and sigma = 40 mN/m with 3%
noise on d and a (data/examples/README.md).  One fit to all three gels,
sharing W and sigma, should find intervals that contain those values.

    python examples/ex03_fit.py
"""

from importlib import resources

import contactst

TRUE_W, TRUE_SIGMA = 0.060, 0.040  # N/m, what the beads were made with


def main() -> tuple:
    beads = resources.files("contactst.data") / "examples" / "style-like-beads.csv"
    f = contactst.fit(str(beads), units="um", shared=True)
    print(f"W = {f.W * 1e3:.1f} mN/m, 95% interval {f.W_ci[0] * 1e3:.1f}-{f.W_ci[1] * 1e3:.1f}")
    print(f"sigma = {f.sigma * 1e3:.1f} mN/m, 95% interval "
          f"{f.sigma_ci[0] * 1e3:.1f}-{f.sigma_ci[1] * 1e3:.1f}")
    print(f.identifiability)
    return f.W_ci, f.sigma_ci


if __name__ == "__main__":
    main()
