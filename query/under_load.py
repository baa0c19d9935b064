"""Force curves at any s from a table of marches under load.

A table under load is a sweep whose marches grew the contact under load
with tension samples (`contactst sweep --preset load`): every march gives,
for any W/(mu R), its equilibrium curve (solver/under_load.py).  W/(mu R)
is therefore exact on the table's grid; only s is interpolated.

Interpolation in s at fixed W/(mu R).  Each neighbouring march's curve is
put in the form of a universal curve: the contact radius over its own
zero-load contact radius, t = a / a_0, and against it the load over pi W R
and the approach over its zero-load value, delta / delta_0.  In JKR and in
the liquid-like limit these are the same curve at every W, and between them
they change slowly with s (the pull-off from 1.5 to 1 pi W R), while a_0 and
delta_0 carry the strong variation.  The shapes, ln a_0 and ln delta_0 are
then interpolated by the polynomial through up to four marches about s (two
on either side), in the query's coordinate v = ln(s + KAPPA a_JKR(W/(mu R)))
(query/interpolant.py), which resolves s against the contact size.

Where a bracketing march has no zero-load state at this W (its curve stops
short of it: contacts that could not be pulled into tension), the pull-off
contact radius under load control a_c scales instead, t = a / a_c, with the
approach over a_c^2 / R (in JKR, delta R / a_c^2 = t^2 - (4/3) t^(1/2),
again one curve at every W).  Every curve with a pull-off has a_c, so s is
then answered wherever both neighbours have a pull-off; on the held-out
marches this scale is the less accurate along the curve, so it is the
fallback.

Dimensionless throughout: lengths over R, P over mu R^2, W over mu R.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .interpolant import v_of
from .table import require_s_only

SHIPPED_LOAD_TABLE = "contactst-load-table.h5"
T_POINTS = 161          # the common t grid of an interpolated curve
NEIGHBOURS = 2          # marches on either side of s
MIN_STATES = 5          # fewer equilibrium states than this: no curve


class OutsideLoadTable(ValueError):
    """An s or W/(mu R) for which the table under load has no curve: s beyond
    its grid, or contacts outside the sizes its marches reached (the message
    says which)."""


def shipped_load_table() -> Path:
    """The table under load installed with contactst (data/ in the source tree)."""
    return Path(str(resources.files("contactst.data").joinpath(SHIPPED_LOAD_TABLE)))


@dataclass(frozen=True)
class _Shape:
    """One march's curve at W in universal form (module docstring)."""

    t: np.ndarray
    P_over_piW: np.ndarray
    delta_n: np.ndarray      # delta over delta_ref
    a_ref: float
    delta_ref: float


class LoadTable:
    """The marches under load of a sweep file, and the equilibrium curve at
    any (s, W/(mu R)) inside them."""

    def __init__(self, path: str | Path | None = None, group: str = "marches"):
        self.path = Path(path) if path is not None else shipped_load_table()
        if not self.path.is_file():
            raise ValueError(f"table under load {self.path} does not exist")
        self.group = group
        # only the index here: a curve reads the (up to four) marches about
        # its s, not all of them
        self.labels, s_values = _index(self.path, group)
        if not self.labels:
            raise ValueError(f"{self.path} has no marches under load in /{group}: make it "
                             "with contactst sweep --preset load (or --tension-samples)")
        self.s_values = np.array(s_values)
        self._marches: dict[int, object] = {}
        self._curves: dict[int, object] = {}

    def march(self, i: int):
        """March i as the MarchResult it was written from, without its
        surface profiles (read once)."""
        if i not in self._marches:
            self._marches[i] = _read(self.path, self.labels[i])
        return self._marches[i]

    def fixed_contact_curves(self, i: int):
        """The fixed-contact curves of march i (built once)."""
        from contactst.solver.under_load import FixedContactCurves

        if i not in self._curves:
            self._curves[i] = FixedContactCurves(self.march(i))
        return self._curves[i]

    def march_curve(self, i: int, W_over_muR: float):
        """The equilibrium curve of march i at W/(mu R) (solver.under_load.LoadCurve)."""
        return self.fixed_contact_curves(i).equilibrium_curve(W_over_muR)

    def grid_index(self, s: float) -> int | None:
        """The index of the table's march at this s, or None between them."""
        exact = np.nonzero(np.isclose(self.s_values, s, rtol=1e-9, atol=1e-15))[0]
        return int(exact[0]) if exact.size else None

    def curve(self, s: float, W_over_muR: float):
        """The equilibrium curve at (s, W/(mu R)): a march's own on the grid,
        interpolated in s between (module docstring)."""
        from contactst.solver.under_load import LoadCurve

        s, w = float(s), float(W_over_muR)
        lo, hi = self.s_values[0], self.s_values[-1]
        on_grid = self.grid_index(s)
        if not (np.isfinite(s) and (lo <= s <= hi or on_grid is not None)):
            raise OutsideLoadTable(f"s = sigma/(mu R) = {s:.8g} is outside the table under "
                                   f"load (s from {lo:g} to {hi:g}, dimensionless)")
        if on_grid is not None:
            c = self.march_curve(on_grid, w)
            self._require(c, s, w)
            return c
        v = v_of(self.s_values, w)
        above = int(np.searchsorted(self.s_values, s))
        picks = list(range(max(0, above - NEIGHBOURS), min(self.s_values.size,
                                                            above + NEIGHBOURS)))
        bracket = (above - 1, above)
        curves = {i: self.march_curve(i, w) for i in picks}   # each march's once
        # the zero-load scale where both bracketing marches have a zero-load
        # contact at this W; else the pull-off's, which every curve with a
        # pull-off has (less accurate along the curve, in the held-out tests)
        shapes = {i: _shape(c, w, "zero_load") for i, c in curves.items()}
        if any(shapes[i] is None for i in bracket):
            shapes = {i: _shape(c, w, "pull_off") for i, c in curves.items()}
        for i in bracket:   # the bracketing marches are needed
            if shapes[i] is None:
                self._require(curves[i], self.s_values[i], w, needed_for=s)
                raise OutsideLoadTable(
                    f"the march at s = {self.s_values[i]:g} has no pull-off on its curve at "
                    f"W/(mu R) = {w:.4g} (needed for s = {s:.4g}): its contacts reach "
                    f"a/R = {self.march(i).a_over_R.min():.3g} to "
                    f"{self.march(i).a_over_R.max():.3g}, and pulled into tension to about 0.25")
        shapes = {i: sh for i, sh in shapes.items() if sh is not None}
        # the contacts both bracketing marches have; an outer march takes part
        # only where it has them all
        t_lo = max(shapes[i].t[0] for i in (above - 1, above))
        t_hi = min(shapes[i].t[-1] for i in (above - 1, above))
        if not t_hi > t_lo:
            raise OutsideLoadTable(f"the marches at s = {self.s_values[above - 1]:g} and "
                                   f"{self.s_values[above]:g} have no contacts in common at "
                                   f"W/(mu R) = {w:.4g}")
        # the scale from every march that has it at this W (up to four); the
        # shapes from those that cover the t grid
        from contactst.solver.spline import polynomial_at

        v_s = float(v_of(s, w))
        every = sorted(shapes)
        scale = polynomial_at(v[every], np.array(
            [[np.log(shapes[i].a_ref), np.log(shapes[i].delta_ref)] for i in every]), v_s)
        use = [i for i in every if shapes[i].t[0] <= t_lo and shapes[i].t[-1] >= t_hi]
        t = np.geomspace(t_lo, t_hi, T_POINTS)
        Y = np.array([_resample(shapes[i], t) for i in use])
        y = polynomial_at(v[use], Y, v_s)
        P_n, d_n = y[:T_POINTS], y[T_POINTS:]
        a_ref, delta_ref = np.exp(scale)
        a = t * a_ref
        return LoadCurve(W_over_muR=w, a_over_R=a, phi=np.arcsin(np.minimum(a, 1.0)),
                         delta=d_n * delta_ref, P=P_n * np.pi * w,
                         sizes=np.full(T_POINTS, -1))

    def _require(self, c, s, w, needed_for=None):
        if c.a_over_R.size >= MIN_STATES:
            return
        m = self.march(int(np.argmin(np.abs(self.s_values - s))))
        where = f" (needed for s = {needed_for:.4g})" if needed_for is not None else ""
        raise OutsideLoadTable(
            f"at W/(mu R) = {w:.4g} the march at s = {s:g}{where} forms "
            f"{c.a_over_R.size} equilibrium states under load: its contacts (a/R from "
            f"{m.a_over_R.min():.3g} to {m.a_over_R.max():.3g}) are too small or too large "
            "for that W, or could not be pulled into tension that far")


def _shape(c, w: float, reference: str) -> _Shape | None:
    """A march's equilibrium curve c at w in universal form (module
    docstring), scaled by its zero-load state or by its pull-off; None where
    it has none."""
    if c.a_over_R.size < MIN_STATES:
        return None
    a, P, d = c.a_over_R, c.P, c.delta
    if reference == "zero_load":
        # the last rise of P through zero (P rises with a past the
        # pull-off, the stable branch under load control)
        up = np.nonzero((P[:-1] < 0) & (P[1:] >= 0))[0]
        if up.size == 0:
            return None
        j = int(up[-1])
        f = -P[j] / (P[j + 1] - P[j])
        a_ref = a[j] + f * (a[j + 1] - a[j])
        delta_ref = d[j] + f * (d[j + 1] - d[j])
        if not delta_ref > 0:
            return None
    else:
        try:
            _, a_ref = c.pull_off_load_control()
        except ValueError:
            return None
        delta_ref = a_ref ** 2
    return _Shape(t=a / a_ref, P_over_piW=P / (np.pi * w), delta_n=d / delta_ref,
                  a_ref=float(a_ref), delta_ref=float(delta_ref))


def _index(path: Path, group: str) -> tuple[list[str], list[float]]:
    """The labels and s of the finished marches with tension samples in
    `group`, in grid order (files made before tension samples, and
    zero-load tables, have none)."""
    import h5py

    labels, s_values = [], []
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") != "contactst-sweep":
                raise ValueError(f"{path} is not a contactst sweep file")
            require_s_only(path, f.attrs)
            groups = sorted(f.get(group, {}).items(), key=lambda kv: int(kv[0].split("_", 1)[0]))
            for name, g in groups:
                if "G" in g and "tension_P" in g and g["tension_P"].ndim == 2 \
                        and g["tension_P"].shape[1] > 0:
                    labels.append(f"{group}/{name}")
                    s_values.append(float(g.attrs["s"]))
    except OSError as err:
        raise ValueError(f"{path} is not a readable HDF5 file ({err})") from None
    return labels, s_values


def _read(path: Path, label: str):
    """One march's datasets (all but the surface profiles) as a MarchResult."""
    import h5py

    from contactst.solver.records import STORED, MarchResult

    names = [k for k in STORED if k not in ("W_over_muR", "W_over_sigma", "profiles_r",
                                            "profiles_z")]
    optional = ("tip_states",)  # absent in files written before it (MarchResult: zeros)
    with h5py.File(path, "r") as f:
        g = f[label]
        data = {k: g[k][()] for k in names if k in g or k not in optional}
        s = float(g.attrs["s"])
    n = data["phi"].shape[0]
    return MarchResult(s=s, n_dofs=0, options={}, wall_time=0.0, failure=None,
                       profiles_r=np.zeros((n, 0)), profiles_z=np.zeros((n, 0)), **data)


def _resample(shape: _Shape, t: np.ndarray) -> np.ndarray:
    """The shape's load and approach on the t grid (cubic splines in ln t)."""
    from contactst.solver.spline import CubicSpline

    x = np.log(shape.t)
    return np.concatenate([CubicSpline(x, shape.P_over_piW)(np.log(t)),
                           CubicSpline(x, shape.delta_n)(np.log(t))])
