"""contactst: adhesive contact of a rigid sphere on a soft solid with surface tension.

How deep a rigid sphere of radius R sinks into a gel of shear modulus mu
whose surface carries a tension sigma, and how wide the contact is, for a
work of adhesion W: a large-deformation finite element model (Xu, Jagota &
Hui, Soft Matter 10, 4625 (2014)) and a table of its answers.

    >>> import contactst
    >>> r = contactst.query(W=0.05, sigma=0.04, E=85e3, R=10e-6)   # SI units
    >>> print(f"d = {r.d * 1e6:.3f} um, a = {r.a * 1e6:.3f} um, phi = {r.phi:.1f} deg, {r.regime}")
    d = 2.127 um, a = 7.036 um, phi = 44.7 deg, transition

The API:

- ``query(W=, sigma=, R=, mu= | E=)``: depth d and contact radius a from the
  shipped table (or any sweep file, ``table=``); ``Table(path)`` opens one.
- ``fit(beads, E=)``: W and sigma, with 95% intervals, from measured beads.
- ``solve(s, phi_max_deg)``: one finite element march in dimensionless
  units (s = sigma/(mu R)).
- ``sweep(output, s=[...])``: marches over a grid of s into an HDF5 file.
- ``curve(W=, sigma=, R=, mu= | E=)``: the force curve under load, with the
  pull-off under load and under displacement control, from the shipped
  table under load.
- ``fit_curve(data, R=)``: W, sigma and E, with 95% intervals, from a
  measured retract curve with an unknown contact offset.

Names are imported on first use, so ``import contactst`` is quick.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

_WHERE = {
    "solve": "contactst._api",
    "sweep": "contactst._api",
    "curve": "contactst._load",
    "ForceCurve": "contactst._load",
    "bead_weight": "contactst._load",
    "query": "contactst._query",
    "Table": "contactst._query",
    "QueryResult": "contactst._query",
    "OutsideTableError": "contactst._query",
    "fit": "contactst._fit",
    "fit_curve": "contactst._fit.force_curve",
    "CurveFit": "contactst._fit.force_curve",
    "FitResult": "contactst._fit",
    "MarchResult": "contactst.solver",
    "SolverOptions": "contactst.solver",
    "MeshOptions": "contactst.solver",
    "SweepSummary": "contactst._sweep",
}

__all__ = sorted(_WHERE) + ["__version__"]


def __getattr__(name: str):
    if name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name]), name)
        globals()[name] = value  # once imported, an ordinary attribute
        return value
    raise AttributeError(f"module 'contactst' has no attribute {name!r}")


def __dir__():
    return __all__
