"""Small-strain JKR under load, rigid sphere on an incompressible half-space.

Dimensionless as the rest of contactst.theory: w = W/(mu R), lengths over R,
loads over mu R^2.  Incompressible: E* = 4 mu, K = (4/3) E* = 16/3.
Johnson, Kendall & Roberts (1971); restated in PHYSICS.md.  The sphere's
approach delta is counted from first contact (the undeformed surface).
"""

from __future__ import annotations

import numpy as np

K = 16.0 / 3.0


def jkr_load(a, w):
    """P(a) = K a^3 - sqrt(6 pi w K a^3): the load at contact radius a."""
    a = np.asarray(a, float)
    return K * a ** 3 - np.sqrt(6 * np.pi * np.asarray(w, float) * K * a ** 3)


def jkr_approach(a, w):
    """delta(a) = a^2 - (2/3) sqrt(6 pi w a / K): the approach at contact radius a."""
    a = np.asarray(a, float)
    return a ** 2 - (2.0 / 3.0) * np.sqrt(6 * np.pi * np.asarray(w, float) * a / K)


def jkr_pull_off_load(w):
    """Pull-off under load control (dP/da = 0): P_c = -(3/2) pi w, at
    a_c^3 = (3 pi/2) w / K; returns (P_c, a_c)."""
    w = np.asarray(w, float)
    return -1.5 * np.pi * w, np.cbrt(1.5 * np.pi * w / K)


def jkr_pull_off_displacement(w):
    """Pull-off under displacement control (d delta/da = 0): at
    a^3 = pi w / (6 K), where P = -(5/6) pi w; returns (P, a, delta)."""
    w = np.asarray(w, float)
    a = np.cbrt(np.pi * w / (6 * K))
    return -5.0 / 6.0 * np.pi * w, a, jkr_approach(a, w)


def liquid_pull_off(w):
    """The most a liquid surface holds a sphere with: pi W R (Young's angle
    theta, W = sigma (1 + cos theta)), over mu R^2: -pi w."""
    return -np.pi * np.asarray(w, float)
