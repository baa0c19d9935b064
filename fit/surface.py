"""The FE surface the fit runs on: the query's interpolant, vectorised, with
a smooth continuation past the table's reach for the iterations and the
reasons a bead is outside it."""

from __future__ import annotations

import numpy as np

from contactst._query.interpolant import (BELOW_SMALLEST, BEYOND_LARGEST, S_TOO_LARGE, S_TOO_SMALL,
                                         Interpolant, contact_line_angle, v_limits, v_of)
from contactst.theory import style_depth


class Surface:
    """The query's FE surface for the fit: vectorised d/R, a/R, and a smooth
    continuation past the table's reach used only while iterating."""

    def __init__(self, interp: Interpolant, source: str = ""):
        from scipy.interpolate import RegularGridInterpolator

        self.interp = interp
        self.source = source  # the table file the interpolant comes from
        g = interp.grid
        # The same bilinear reading of the same grid as Interpolant.evaluate
        # inside the reach; outside, the coordinates are clipped to the grid.
        self._cd = RegularGridInterpolator((g.u, g.v), g.c_d, method="linear")
        self._cphi = RegularGridInterpolator((g.u, g.v), g.c_phi, method="linear")
        self._box = (g.u[0], g.u[-1], g.v[0], g.v[-1])

    def continued(self, X, s):
        """d/R, a/R: the FE surface inside the reach, continued smoothly
        beyond it (a/R = sin phi, as in Interpolant.evaluate)."""
        X, s = np.broadcast_arrays(np.asarray(X, float), np.asarray(s, float))
        u0, u1, v0, v1 = self._box
        pts = np.column_stack([np.clip(np.log(X).ravel(), u0, u1),
                               np.clip(v_of(s, X).ravel(), v0, v1)])
        d = style_depth(X, s) * np.exp(self._cd(pts).reshape(X.shape))
        a = np.sin(contact_line_angle(d, self._cphi(pts).reshape(X.shape)))
        return d, a

    def reach(self, X, s):
        """The table's limit codes (INSIDE = 0: the table answers)."""
        _, _, code, _ = self.interp.evaluate(X, s)
        return code

    def reason(self, code: int, X: float, s: float) -> str:
        """Why the table has no answer at W/(mu R) = X, s (a limit code)."""
        g = self.interp.grid
        j = int(np.argmin(np.abs(v_limits(g.march_s) - v_limits(s))))
        lo = float(np.exp(self.interp.limits(s)[0]))
        here = f"W/(mu R) = {X:.3g} at s = sigma/(mu R) = {s:.3g}"
        if code == BEYOND_LARGEST:
            reach = float(self.interp.evaluate(X, s)[3])  # also where phi passes phi_limit
            return (f"past the largest computed contact: {here}, where the table reaches "
                    f"W/(mu R) = {reach:.3g}, contact line at "
                    f"{float(self.interp.phi_limit(s)):.0f} deg (its nearest march, "
                    f"s = {g.march_s[j]:g}, reaches a/R = {g.march_a_hi[j]:.3g}, "
                    f"{g.march_phi_hi[j]:.0f} deg)")
        if code == BELOW_SMALLEST:
            return (f"below the smallest computed contact: {here}, where the table starts at "
                    f"W/(mu R) = {lo:.3g} (a/R about {g.march_a_lo[j]:.3g})")
        if code == S_TOO_LARGE:
            return f"{here}: s beyond the table's largest s = {g.march_s[-1]:g}"
        if code == S_TOO_SMALL:
            return f"{here}: s below the table's smallest s = {g.march_s[0]:g}"
        return "inside"
