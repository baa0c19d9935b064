"""The FE surface the fit runs on: the query's interpolant, vectorised, with
a smooth continuation past the table's reach for the iterations and the
reasons a bead is outside it."""

from __future__ import annotations

import numpy as np

from contactst._query.interpolant import (AXIS_LABEL, AXIS_OUTSIDE, BELOW_SMALLEST, BEYOND_LARGEST,
                                         S_TOO_LARGE, S_TOO_SMALL, Interpolant, contact_line_angle,
                                         v_of)
from contactst._query.table import off_half_space
from contactst.theory import style_depth


class Surface:
    """The query's FE surface for the fit: vectorised d/R, a/R, and a smooth
    continuation past the table's reach used only while iterating."""

    def __init__(self, interp: Interpolant, source: str = ""):
        from scipy.interpolate import RegularGridInterpolator

        self.interp = interp
        self.source = source  # the table file the interpolant comes from
        g = interp.grid
        # The same reading of the same grid as Interpolant.evaluate inside
        # the reach (bilinear in u, v; linear in the further parameter's
        # coordinate between layers); outside, the coordinates are clipped
        # to the grid.
        self._cd = [RegularGridInterpolator((g.u, g.v), g.c_d[..., k], method="linear")
                    for k in range(g.c_d.shape[-1])]
        self._cphi = [RegularGridInterpolator((g.u, g.v), g.c_phi[..., k], method="linear")
                      for k in range(g.c_phi.shape[-1])]
        self._box = (g.u[0], g.u[-1], g.v[0], g.v[-1])

    def axis_of(self, beads):
        """The further parameter of the table per bead (h/R or nu), None for
        a table over s alone; a ValueError where the beads' gel does not
        match the table (a layer on a half-space table, a table over h/R
        without the thickness, and so on)."""
        axis = self.interp.axis
        layer = off_half_space("thickness", beads.h)
        compressible = off_half_space("poisson", beads.nu)
        if axis != "thickness" and layer:
            raise ValueError(f"the beads sit on a layer of given thickness, but {self.source} "
                             "has no layers (without a table the shipped table over h/R is "
                             "read)")
        if axis != "poisson" and compressible:
            raise ValueError(f"the beads' gel has Poisson's ratio {float(beads.poisson[0]):g}, "
                             f"but {self.source} is incompressible (without a table the shipped "
                             "table over nu is read)")
        if axis == "thickness":
            if np.isnan(beads.h).any():
                raise ValueError(f"{self.source} is a table over layers (h/R): give the layer "
                                 "thickness (--thickness, or thickness= in Python)")
            return beads.h / beads.R
        if axis == "poisson":
            if np.isnan(beads.nu).any():
                raise ValueError(f"{self.source} is a table over Poisson's ratio: give the gel's "
                                 "nu (--poisson, or poisson= in Python)")
            return beads.nu
        return None

    def continued(self, X, s, t=None):
        """d/R, a/R: the FE surface inside the reach, continued smoothly
        beyond it (a/R = sin phi, as in Interpolant.evaluate)."""
        X, s = np.broadcast_arrays(np.asarray(X, float), np.asarray(s, float))
        u0, u1, v0, v1 = self._box
        pts = np.column_stack([np.clip(np.log(X).ravel(), u0, u1),
                               np.clip(v_of(s, X).ravel(), v0, v1)])
        wk = self.interp.layer_weights(np.broadcast_to(np.nan if t is None else t, X.shape),
                                       s=s)
        wk = wk.reshape(X.size, -1)

        def read(layers):
            out = np.zeros(X.size)
            for k in np.flatnonzero(wk.any(axis=0)):
                out += wk[:, k] * layers[k](pts)
            return out.reshape(X.shape)

        d = style_depth(X, s) * np.exp(read(self._cd))
        a = np.sin(contact_line_angle(d, read(self._cphi)))
        return d, a

    def reach(self, X, s, t=None):
        """The table's limit codes (INSIDE = 0: the table answers)."""
        _, _, code, _ = self.interp.evaluate(X, s, t)
        return code

    def reason(self, code: int, X: float, s: float, t: float | None = None) -> str:
        """Why the table has no answer at W/(mu R) = X, s (and t: h/R or nu)
        (a limit code)."""
        interp = self.interp
        m = interp.nearest_march(s, t)
        lo = float(np.exp(interp.limits(s, t)[0]))
        label = AXIS_LABEL.get(interp.axis, "")
        here = f"W/(mu R) = {X:.3g} at s = sigma/(mu R) = {s:.3g}" + (
            f", {label} = {t:.3g}" if interp.axis else "")
        at = f"s = {m['s']:g}" + (f", {label} = {m['value']:g}" if interp.axis else "")
        if code == BEYOND_LARGEST:
            reach = float(interp.evaluate(X, s, t)[3])  # also where phi passes phi_limit
            return (f"past the largest computed contact: {here}, where the table reaches "
                    f"W/(mu R) = {reach:.3g}, contact line at "
                    f"{float(interp.phi_limit(s, t)):.0f} deg (its nearest march, "
                    f"{at}, reaches a/R = {m['a_hi']:.3g}, {m['phi_hi']:.0f} deg)")
        if code == BELOW_SMALLEST:
            return (f"below the smallest computed contact: {here}, where the table starts at "
                    f"W/(mu R) = {lo:.3g} (a/R about {m['a_lo']:.3g})")
        if code == S_TOO_LARGE:
            return f"{here}: s beyond the table's largest s = {interp.s_max:g}"
        if code == S_TOO_SMALL:
            return f"{here}: s below the table's smallest s = {interp.s_min:g}"
        if code == AXIS_OUTSIDE:
            t_lo, t_hi = interp.axis_range
            return f"{here}: {label} outside the table's {t_lo:g} to {t_hi:g}"
        return "inside"
