"""Surface laws: the surface energy per unit reference area of the gel's free
surface, psi(lambda_s, lambda_theta), a function of its stretch along the
surface and around the axis.

Dimensionless with mu R (as s).  The paper's liquid-like surface tension is
psi = s lambda_s lambda_theta: s times the current area.  Two kinds of
surface elasticity can be added on top (a strain-dependent surface stress):

- ``areal_modulus`` L = Lambda/(mu R): the surface stress grows with the
  areal strain, Upsilon = s + L (J_s - 1), J_s = lambda_s lambda_theta
  (the Shuttleworth form measured on soft gels);
- ``skin`` M = ell/R: a skin of thickness ell of the gel, on top of the
  bulk (so the top layer carries 2 mu): an incompressible neo-Hookean
  membrane of modulus mu ell,
  M/2 (lambda_s^2 + lambda_theta^2 + (lambda_s lambda_theta)^-2 - 3).

Each has a length of its own (L R, ell) below which the surface resists
stretching more than the bulk does.  They were built as candidate
regularisations of the contact line, where with constant s the free
surface's stretch grows without limit; measured, they are not one
(docs/past-equator-notes.md, 9.6 and 10.8).  L = M = 0 is the paper's model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SurfaceLaw:
    s: float
    areal_modulus: float = 0.0
    skin: float = 0.0

    def __post_init__(self):
        for name in ("areal_modulus", "skin"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be >= 0, got {v!r}")

    @property
    def is_tension(self) -> bool:
        """The paper's surface: s alone."""
        return self.areal_modulus == 0 and self.skin == 0

    def energy(self, es: np.ndarray, et: np.ndarray) -> np.ndarray:
        """psi - psi(1, 1) from the strains e = lambda - 1 (no cancellation
        where they are ~1e-9)."""
        ej = es + et + es * et                       # J_s - 1
        out = self.s * ej + 0.5 * self.areal_modulus * ej ** 2
        if self.skin:
            ls, lt = 1 + es, 1 + et
            # lambda^2 - 1 = e (2 + e); J^-2 - 1 = -ej (2 + ej) / J^2
            out = out + 0.5 * self.skin * (es * (2 + es) + et * (2 + et)
                                           - ej * (2 + ej) / (ls * lt) ** 2)
        return out

    def first(self, ls: np.ndarray, lt: np.ndarray):
        """d psi / d lambda_s, d psi / d lambda_theta."""
        J = ls * lt
        up = self.s + self.areal_modulus * (J - 1)   # dpsi/dJ of the areal part
        ps, pt = up * lt, up * ls
        if self.skin:
            ps = ps + self.skin * (ls - ls ** -3 * lt ** -2)
            pt = pt + self.skin * (lt - lt ** -3 * ls ** -2)
        return ps, pt

    def second(self, ls: np.ndarray, lt: np.ndarray):
        """d2 psi / d lambda_s^2, d lambda_s d lambda_theta, d lambda_theta^2."""
        J = ls * lt
        k = self.areal_modulus
        up = self.s + k * (J - 1)
        pss, ptt = k * lt ** 2, k * ls ** 2
        pst = up + k * J
        if self.skin:
            M = self.skin
            pss = pss + M * (1 + 3 * ls ** -4 * lt ** -2)
            ptt = ptt + M * (1 + 3 * lt ** -4 * ls ** -2)
            pst = pst + M * 2 * ls ** -3 * lt ** -3
        return pss, pst, ptt
