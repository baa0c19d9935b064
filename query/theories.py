"""The closed-form predictions for the same inputs, to set beside the FE answer."""

from __future__ import annotations

import numpy as np

from contactst.theory import (jkr_contact_radius, jkr_depth_from_w, liquid_contact_radius,
                              style_contact_radius, style_depth)


def closed_forms(W_over_muR: float, s: float) -> dict:
    """d/R and a/R by JKR (eqs 1-2: s ignored), the liquid limit (eqs 7-8:
    elasticity ignored; None at sigma = 0 or W/sigma > 2) and Style's eqs
    (12)-(13)."""
    X = float(W_over_muR)
    out = {"JKR": (float(jkr_depth_from_w(X)), float(jkr_contact_radius(X)))}
    if s > 0 and X / s <= 2:
        Y = X / s
        out["liquid"] = (Y, float(liquid_contact_radius(Y)))
    else:
        out["liquid"] = (None, None)
    d12 = float(style_depth(X, s))
    with np.errstate(invalid="ignore"):
        a13 = float(style_contact_radius(d12, s))
    out["eqs 12-13"] = (d12, a13 if np.isfinite(a13) else None)
    return out
