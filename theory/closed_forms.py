"""Closed forms of the sphere-on-soft-solid adhesion problem.

Equation numbers are those of Xu, Jagota & Hui, Soft Matter 10, 4625 (2014).
Incompressible solid: K = 16 mu/3.
"""

from __future__ import annotations

import numpy as np


def jkr_contact_radius(w):
    """JKR at zero load, eq (1): (a/R)^3 = 6 pi W/(K R) = (9 pi/8) w."""
    return np.cbrt(9 * np.pi / 8 * np.asarray(w, float))


def jkr_work(a):
    """Inverse of eq (1): w = W/(mu R) = 8 (a/R)^3/(9 pi)."""
    return 8 * np.asarray(a, float) ** 3 / (9 * np.pi)


def jkr_depth(a):
    """JKR at zero load: d/R = (a/R)^2/3."""
    return np.asarray(a, float) ** 2 / 3


def jkr_depth_from_w(w):
    """JKR at zero load, eq (2): d/R = (2 pi W/(sqrt(3) K R))^(2/3)
    = (sqrt(3) pi w/8)^(2/3) = 0.7735 w^(2/3)."""
    return (np.sqrt(3) * np.pi / 8 * np.asarray(w, float)) ** (2 / 3)


def liquid_depth(w_over_sigma):
    """Liquid limit s -> infinity, eq (7): d/R = W/sigma."""
    return np.asarray(w_over_sigma, float)


def liquid_contact_radius(w_over_sigma):
    """Liquid limit, eq (8): a/R = sqrt(1 - (W/sigma - 1)^2), W/sigma <= 2."""
    x = np.asarray(w_over_sigma, float)
    if np.any(x > 2) or np.any(x < 0):
        raise ValueError("eq (8) holds for 0 <= W/sigma <= 2 only")
    return np.sqrt(1 - (x - 1) ** 2)


def style_depth(w, s):
    """Style et al.'s approximation, eq (12), solved for dbar = d/R:
    (16/sqrt 3) dbar^(3/2) + 2 pi s dbar - 2 pi w = 0 (one positive root).

    Scalars or arrays (broadcast).  In t = sqrt(dbar) the left side is a
    convex, increasing cubic for t > 0, and both limits' roots (JKR: s = 0;
    liquid: the t^3 term dropped) lie above the root, so Newton from the
    smaller of them converges monotonically."""
    w, s = np.broadcast_arrays(np.asarray(w, float), np.asarray(s, float))
    if np.any(~(w >= 0)) or np.any(~(s >= 0)):
        raise ValueError("w and s must be >= 0")
    A, B, C = 16 / np.sqrt(3), 2 * np.pi * s, 2 * np.pi * w
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.minimum(np.cbrt(C / A), np.where(B > 0, np.sqrt(C / np.where(B > 0, B, 1)), np.inf))
    for _ in range(100):
        f = (A * t + B) * t * t - C
        df = (3 * A * t + 2 * B) * t
        step = np.where(df > 0, f / np.where(df > 0, df, 1), 0.0)
        t = t - step
        if np.all(np.abs(step) <= 1e-15 * np.abs(t)):
            break
    d = t * t
    return float(d) if d.ndim == 0 else d


def style_contact_radius(d, s):
    """Phenomenological contact radius, eq (13):
    abar^2 = 2 dbar - dbar^2 + 1/(2 pi s + 1/(dbar + dbar^2))."""
    d = np.asarray(d, float)
    return np.sqrt(2 * d - d ** 2 + 1 / (2 * np.pi * s + 1 / (d + d ** 2)))


def _sphere_hertz_load(a):
    """Load of the frictionless small-strain indentation of a half-space by a
    rigid sphere (not a paraboloid) at contact radius a, over E* R^2:
    (1/2) [(a^2 + 1) ln((1 + a)/(1 - a)) - 2a]  (Segedin 1957; Maugis 2000)."""
    a = np.asarray(a, float)
    return 0.5 * ((a ** 2 + 1) * np.log((1 + a) / (1 - a)) - 2 * a)


def jkr_sphere_work(a):
    """JKR at zero load for the exact sphere profile (small strain, Maugis):
    G = P_H^2/(8 pi E* a^3) with the sphere's P_H, E* = 4 mu.  Differs from
    eq (1) by the factor (P_H,sphere/P_H,paraboloid)^2 = 1 + 0.8 (a/R)^2 + ...:
    the sphere-vs-paraboloid part of the departure from JKR."""
    a = np.asarray(a, float)
    PH = 4.0 * _sphere_hertz_load(a)          # over mu R^2
    return PH ** 2 / (8 * np.pi * 4.0 * a ** 3)


def jkr_sphere_depth(a):
    """Zero-load depth for the exact sphere profile (small strain):
    d = (a/2) ln((1 + a)/(1 - a)) - P_H/(2 a E*)."""
    a = np.asarray(a, float)
    return 0.5 * a * np.log((1 + a) / (1 - a)) - _sphere_hertz_load(a) / (2 * a)


def tabor_parameter(R, W, E, z0, nu=0.5):
    """Tabor parameter mu_T = (R W^2 / (E*^2 z0^3))^(1/3), E* = E/(1 - nu^2)
    (E* = 4 mu for an incompressible solid), z0 the range of the surface
    forces.  SI inputs (m, N/m, Pa, m); dimensionless.  mu_T >> 1: JKR-type
    energy balance (as in this model); mu_T << 1: DMT."""
    R, W, E, z0 = (np.asarray(x, float) for x in (R, W, E, z0))
    if np.any(R <= 0) or np.any(W < 0) or np.any(E <= 0) or np.any(z0 <= 0) or not 0 <= nu < 1:
        raise ValueError("need R, E, z0 > 0, W >= 0 and 0 <= nu < 1")
    E_star = E / (1 - nu ** 2)
    return np.cbrt(R * W ** 2 / (E_star ** 2 * z0 ** 3))
