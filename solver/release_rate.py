"""Energy release rate G = dGamma/dA (eq 11) from the march's Gamma(A), and the
same local smoothing for the other outputs of a march.

Gamma(A) is smooth and power-law-like (Gamma ~ A^(5/2) for JKR, ~ A^2 for a
liquid), and the contact sizes of a march are geometrically spaced, so G is
taken from a local least-squares quadratic of ln Gamma against ln A over
2 HALF_WINDOW + 1 contact sizes (plain central differences of Gamma over the
same spacing are 2% off at q = 1.08, a fit of ln Gamma is not):

    G = (Gamma / A) d ln Gamma / d ln A,

and the root-mean-square residual of that fit is kept as the size of the
step-to-step discretisation noise (about 1e-5 with the contact edge on
vertices; 0.5% when mid-side nodes were recorded too).
"""

from __future__ import annotations

import numpy as np

HALF_WINDOW = 3


def local_loglog_fit(x: np.ndarray, y: np.ndarray, half_window: int = HALF_WINDOW):
    """Fitted y, d ln y/d ln x and the rms relative residual at every point.

    Near the ends of the series the window is shifted inwards (not shrunk), so
    every estimate uses 2 half_window + 1 points.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = x.size
    width = 2 * half_window + 1
    if n < width:
        raise ValueError(f"need at least {width} contact sizes, got {n}")
    if np.any(y <= 0) or np.any(np.diff(x) <= 0):
        raise ValueError("values must be positive and x increasing for a log-log fit")
    t, f = np.log(x), np.log(y)
    fit, slope, rms = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n):
        lo = min(max(i - half_window, 0), n - width)
        sl = slice(lo, lo + width)
        c = np.polyfit(t[sl] - t[i], f[sl], 2)
        fit[i], slope[i] = np.exp(c[2]), c[1]
        rms[i] = np.sqrt(np.mean((np.polyval(c, t[sl] - t[i]) - f[sl]) ** 2))
    return fit, slope, rms


def energy_release_rate(A: np.ndarray, gamma: np.ndarray, half_window: int = HALF_WINDOW):
    """G(A) = dGamma/dA and its noise estimate (relative), from the local fit."""
    fit, slope, rms = local_loglog_fit(A, gamma, half_window)
    return fit / np.asarray(A, float) * slope, rms
