"""Energy release rate G = dGamma/dA from the march's Gamma(A).

Differencing Gamma node by node is noisy: P2 vertex and mid-side nodes
alternate along the surface, so consecutive steps see slightly different
discretisations.  Gamma(A) is a smooth power-law-like function (Gamma ~ A^(5/2)
for JKR, ~ A^2 for a liquid), so G is taken from a local least-squares
quadratic of ln Gamma against ln A over a window that spans several
vertex/mid-side periods:

    G = (Gamma / A) d ln Gamma / d ln A.
"""

from __future__ import annotations

import numpy as np


def energy_release_rate(A: np.ndarray, gamma: np.ndarray, half_window: int = 4) -> np.ndarray:
    """G at every A from a local quadratic fit of ln Gamma vs ln A.

    Near the ends of the march the window is shifted inwards (not shrunk), so
    every estimate uses 2 half_window + 1 points.
    """
    A, gamma = np.asarray(A, float), np.asarray(gamma, float)
    n = A.size
    if n < 2 * half_window + 1:
        raise ValueError(f"need at least {2 * half_window + 1} contact sizes to compute G, got {n}")
    if np.any(gamma <= 0) or np.any(np.diff(A) <= 0):
        raise ValueError("Gamma must be positive and A increasing to compute G")
    t, f = np.log(A), np.log(gamma)
    G = np.empty(n)
    for i in range(n):
        lo = min(max(i - half_window, 0), n - 2 * half_window - 1)
        sl = slice(lo, lo + 2 * half_window + 1)
        c = np.polyfit(t[sl] - t[i], f[sl], 2)
        G[i] = np.exp(c[2]) / A[i] * c[1]
    return G
