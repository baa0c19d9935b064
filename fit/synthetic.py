"""Synthetic beads from the FE surface: known W and sigma, relative noise.

Used by the tests and by data/examples/make_example.py.  The noise is
multiplicative Gaussian: y = y_FE (1 + noise eps), eps ~ N(0, 1), drawn for
d and a of every bead from one numpy Generator (in that order: all d, then
all a), so a seed fixes the data.  Beads the table does not answer (outside
its reach at the true W and sigma) are dropped and their radii returned."""

from __future__ import annotations

import numpy as np

from contactst._query.answer import answer

from .data import Beads


def synthetic_beads(interp, W: float, sigma: float, E: float, R, noise: float = 0.03,
                    seed: int | None = 0, gel: str = "", rng=None, thickness: float | None = None,
                    poisson: float | None = None):
    """(beads inside the reach, radii left out).  SI units: W, sigma N/m,
    E Pa (mu = E / (2 (1 + nu)): E/3 when incompressible), R m; on a layer
    of `thickness` (m) or a gel of Poisson's ratio `poisson` for an
    interpolant over h/R or nu."""
    R = np.asarray(R, float)
    nu = 0.5 if poisson is None else float(poisson)
    mu = E / (2.0 * (1.0 + nu))
    t = thickness / R if interp.axis == "thickness" else nu if interp.axis == "poisson" else None
    res = answer(W, sigma, mu, R, interp, t=t)
    rng = np.random.default_rng(seed) if rng is None else rng
    eps = rng.standard_normal((2, R.size))
    ok = np.array([e is None for e in res["error"]], dtype=bool)
    d = res["d"] * (1 + noise * eps[0])
    a = res["a"] * (1 + noise * eps[1])
    n = int(ok.sum())
    beads = Beads(R=R[ok], d=d[ok], a=a[ok], d_err=np.full(n, np.nan), a_err=np.full(n, np.nan),
                  mu=np.full(n, mu), gel=np.full(n, gel, dtype=object),
                  line=np.flatnonzero(ok) + 2,
                  h=np.full(n, np.nan if thickness is None else float(thickness)),
                  nu=np.full(n, np.nan if poisson is None else nu), E=np.full(n, E))
    return beads, R[~ok]


def synthetic_retract_curve(table, W: float, sigma: float, E: float, R: float, *,
                            n: int = 40, noise: float = 0.02, z0: float = 0.0,
                            seed: int | None = 0, rng=None):
    """A retract curve under displacement control from a table under load
    (query/under_load.py's LoadTable; its held-out group for data the fit's
    table never saw): n points equally spaced in the approach, from where
    the load equals the magnitude of the pull-off under load control down
    to one step short of the pull-off under displacement control (where
    sampling at equal steps leaves the last point in contact), loads with additive
    Gaussian noise of `noise` times the curve's largest |P|, positions
    z = delta + z0.  SI units.  Returns fit.force_curve.RetractCurve."""
    from .force_curve import RetractCurve

    mu = E / 3.0
    c = table.curve(sigma / (mu * R), W / (mu * R))
    P_c, _ = c.pull_off_load_control()
    i = int(np.argmin(c.delta))
    d, P = c.delta[i:] * R, c.P[i:] * mu * R ** 2
    top = float(np.interp(-P_c * mu * R ** 2, P, d))   # P rises with delta on this branch
    delta = np.linspace(top, d[0], n + 1)[:-1]
    clean = np.interp(delta, d, P)
    rng = np.random.default_rng(seed) if rng is None else rng
    loads = clean + noise * np.max(np.abs(clean)) * rng.standard_normal(n)
    return RetractCurve(z=delta + z0, P=loads, source="synthetic")
