"""d and a for any (W/(mu R), s) from a table's triads: the inversion.

What is interpolated.  Style et al.'s eq (12) for d is exact in both
limits (JKR at s = 0, the liquid at s -> inf) and within a few per cent of
the FE in between.  The table's rows are therefore turned into
*corrections* to closed forms,

    c_d = ln(d_FE / d_12(W/muR, s)),    c_phi = ln(phi_FE / phi_flat(d_FE)),

which are small (|c| < 0.25) and smooth, and only those are interpolated:
the closed forms carry the strong variation (d from 1e-4 R to 2 R) exactly.
phi is the contact line's polar angle on the sphere (phi_flat: the angle
of a contact line at the far surface's level); it indexes contacts past the
equator, where a/R turns over, and gives a exactly: the contact line lies
on the sphere, so a = R sin phi.  (Interpolating a itself, as a correction
to eq (13), was worse: on the table past the equator 0.60% off at its own
rows and 3.5% at held-out ones, where a falls steeply; sin phi gives 0.12%
and 0.69%.)

Coordinates.  u = ln(W/(mu R)) and v = ln(s + KAPPA a_0), where a_0 =
(9 pi W / (8 mu R))^(1/3) is JKR's contact radius for that W (eq 1), known
from the inputs before any interpolation.  Along a march W spans seven
decades, so u is logarithmic.  Surface tension matters once s is comparable
to the contact size a/R (the elastocapillary length sigma/mu against a), so
s is resolved relative to a_0: v is finite at sigma = 0 (v = ln(KAPPA a_0)),
and the step from s = 0 to the table's next s is large in v for small
contacts, where it changes the answer most.  KAPPA = 0.05 sits in the middle
of a plateau found with the held-out marches (with the spline in (u, v)
itself, below): KAPPA from 0.02 to 0.15 gives
max errors 0.54-0.56% in d and 0.56-0.69% in a; a fixed offset, v = ln(s +
0.01), gave 1.4% and 2.7% (at s = 0.005, the smallest contacts).

Method.  The rows are scattered in (u, v) (each march is a curve of its own
contact sizes), so the corrections are interpolated with a radial basis
spline (scipy's RBFInterpolator), exact at the rows.  Its coordinates are
a linear map of (u, v), (u - SHEAR v, V_SCALE v), one per layer of the
table (a branch of the growth seam, below, or a value of a further
parameter).  In the liquid-like limit the corrections are functions of
W/sigma and 1/s, so at large s what they do along a march (the equator,
W/sigma near 1-2) lies along lines u - v = const, across which a spline in
(u, v) itself interpolates.  A layer whose marches all lie at s >= LARGE_S
(the shipped table's rolling branch, s >= 2) is splined in (u - v, v/4)
with the cubic kernel r^3; one that reaches down to smaller s, where s
falls to 0 and that limit is far, in (u - v/2, v) with the thin-plate
kernel (in two dimensions the Green's function of the biharmonic operator:
Sandwell's biharmonic spline, which the paper used).
Against the held-out marches of the shipped table as it was before its
band past the equator this gave 0.54% in d off the seam instead of 0.92%,
and it answers a rolling march left out of the table
(leave-one-out, s = 3 to 50) within 0.5% in d and 0.3% in a instead of
1.6% and 2.5% (research/s_interp/).  For speed the spline is evaluated once
on a fine regular (u, v) grid, cached on disk, and queries read that grid
bilinearly: 1e5 queries take milliseconds.

A further dimension.  A table over s and a layer's thickness h/R, or over
s and Poisson's ratio nu, is a stack of such (u, v) grids (layers), one per
value of the further parameter and side of the growth seam, all on one
(u, v) box; a query between two values
reads both and interpolates linearly in the coordinate t = AXIS_COORDINATE
(R/h for a layer, so that the half-space is t = 0 and the layer's effect,
first order in a/h for small contacts, is linear in t; nu itself for the
gel's compressibility).  Between two values the reach is the one both
reach (the larger smallest contact, the smaller largest one and
contact-line angle), so that no layer is read past its own marches.  On the
shipped tables a natural cubic spline through all values (rule 'cubic')
is a little closer to the held-out marches (benchmarks/query_axes.py), but
it reads every layer, some past their own reach; linear reads two.

The growth seam.  A table grown with growth 'auto' changes procedure at
s = AUTO_ROLLING_FROM_S (the paper's loading below, rolling at zero load
from there up), and no-slip contact remembers how it was made: at that s
the two procedures put W/(mu R) up to 2% apart near the equator (d within
0.2%; research/seam/).  One spline across that step bends around it, and
held-out marches across it are read the worse (benchmarks/query_reach.py).
A sweep therefore also runs the loading march at the seam's s (its /seam
group), and the table is read as two branches that meet there: below the
seam, the loading marches and that one; from it up, the rolling marches.
Each branch is a spline of its own (layers of one grid,
`Grid.layer_branch`), and a query reads the branch of its s, so the table
is discontinuous at the seam's s, as the model is.

Domain.  Each march covers u from its smallest to its largest contact; a
query's u limits are interpolated linearly in v between the two marches of
its side of the seam around its s.  Outside them, or past the largest s,
there is no table answer; `evaluate` says which limit was crossed and the
nearest valid W/(mu R) or s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from contactst.solver.options import AUTO_ROLLING_FROM_S
from contactst.theory import style_contact_radius, style_depth

KAPPA = 0.05
S_LIMITS = 0.01  # v of the per-march limits: ln(s + S_LIMITS), one value per march
# The cached evaluation grid (Interpolant: its spacing), its corrections
# stored in single precision (7 significant digits, the grid's reading
# error is 1e-4): half the bytes.
GRID_U, GRID_V = 960, 480
GRID_DTYPE = np.float32

# Limit codes of evaluate(): where a query left the table.
INSIDE, BELOW_SMALLEST, BEYOND_LARGEST, S_TOO_LARGE, S_TOO_SMALL, AXIS_OUTSIDE = 0, 1, 2, 3, 4, 5

# The further parameters a table may span besides s, the coordinate each is
# interpolated in (module docstring) and how it is named to users.
AXIS_COORDINATE = {"thickness": lambda h: 1.0 / np.asarray(h, float),
                   "poisson": lambda nu: np.asarray(nu, float)}
AXIS_LABEL = {"thickness": "h/R", "poisson": "nu"}
# Their values on the incompressible half-space (a march that records none).
AXIS_DEFAULTS = {"thickness": math.inf, "poisson": 0.5}
LAYER_RULE = "linear"
REACH_RULE = "common"
# The branches of a table grown across the growth seam (module docstring):
# a query at s < seam_s reads BELOW, at s >= seam_s ABOVE.  A table without
# a seam is all BELOW.
BELOW, ABOVE = 0, 1
# The spline's coordinates (u - SHEAR v, V_SCALE v) and kernel (module
# docstring, Method): "large s" for a layer whose marches all lie at
# s >= LARGE_S (the s from which growth 'auto' rolls), "small s" for one
# that reaches below.
LARGE_S = AUTO_ROLLING_FROM_S
SHEAR = {"small s": 0.5, "large s": 1.0}
V_SCALE = {"small s": 1.0, "large s": 0.25}
KERNEL = {"small s": "thin_plate_spline", "large s": "cubic"}


def jkr_radius(W_over_muR):
    return np.cbrt(9 * np.pi / 8 * np.asarray(W_over_muR, float))


def v_of(s, W_over_muR):
    """The second coordinate of the interpolation (module docstring)."""
    return np.log(np.asarray(s, float) + KAPPA * jkr_radius(W_over_muR))


def spline_map(layer_s) -> str:
    """Which spline coordinates and kernel a layer with marches at `layer_s` gets."""
    return "large s" if np.min(layer_s) >= LARGE_S else "small s"


def spline_coordinates(u, v, which: str) -> np.ndarray:
    """The points (u, v) in the coordinates of the spline `which`
    (spline_map), (N, 2)."""
    u, v = np.ravel(u), np.ravel(v)
    return np.column_stack([u - SHEAR[which] * v, V_SCALE[which] * v])


def v_limits(s):
    """The coordinate in which the per-march limits are interpolated."""
    return np.log(np.asarray(s, float) + S_LIMITS)


@dataclass
class Grid:
    """What the cache holds: the corrections on a regular (u, v) grid, one
    layer per value of the table's further parameter and side of the growth
    seam (one layer for a table
    over s alone), and the table's per-march limits."""

    u: np.ndarray
    v: np.ndarray
    c_d: np.ndarray          # (len(u), len(v), K)
    c_phi: np.ndarray        # ln(phi / phi_flat(d)): the contact line's polar angle
    march_s: np.ndarray      # the table's s values, ascending
    # (K, len(march_s)), NaN where a layer has no march at that s (the
    # other branch's side of the seam):
    march_u_lo: np.ndarray   # ln W/(mu R) of each march's smallest contact
    march_u_hi: np.ndarray   # ... and largest
    march_a_hi: np.ndarray   # a/R of each march's largest contact
    march_a_lo: np.ndarray   # ... and smallest
    march_phi_hi: np.ndarray  # contact-line angle of each march's largest contact, deg
    axis: np.ndarray         # the further parameter's name ('' for a table over s alone)
    axis_values: np.ndarray  # (K,) each layer's value of it (h/R, nu; NaN for s alone)
    layer_branch: np.ndarray  # (K,) each layer's branch: BELOW the growth seam or ABOVE it
    seam_s: np.ndarray       # () the s where the branches meet (inf: a table of one branch)

    def arrays(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}

    @property
    def axis_name(self) -> str:
        return str(self.axis)


def corrections(W_over_muR, s, d_over_R, phi_deg):
    """The table rows as corrections to eq (12) and phi_flat (module docstring)."""
    return (np.log(d_over_R / style_depth(W_over_muR, s)),
            np.log(np.radians(phi_deg) / phi_flat(d_over_R)))


def contact_line_angle(d_over_R, c_phi):
    """The contact line's polar angle (rad) for depth d and correction c_phi:
    phi_flat(d) exp(c_phi), at most pi; a/R = sin of it."""
    return np.minimum(phi_flat(d_over_R) * np.exp(c_phi), np.pi)


def phi_flat(d_over_R):
    """The contact line's polar angle (rad) if it sat at the level of the far
    surface, R (1 - cos phi) = d: exact in the liquid limit, within a fixed
    factor (sqrt(3/2) in JKR) otherwise, and monotonic through the equator,
    where a/R turns over; phi is interpolated as a correction to it."""
    return np.arccos(np.clip(1.0 - np.asarray(d_over_R, float), -1.0, 1.0))


def extrapolated(d_over_R, s):
    """(a/R, phi in deg) outside the table, from eq (12)'s depth: eq (13)'s a
    (exact in both limits) and the angle of a contact line at that radius on
    the sphere's lower half; where eq (13) would put the contact line at or
    past the equator (a >= R, or d > R) the liquid's geometry instead, phi =
    phi_flat(d), a = R sin phi, so that a never exceeds R and a and phi
    always agree."""
    d = np.asarray(d_over_R, float)
    with np.errstate(invalid="ignore"):  # eq (13) has no root past engulfment: NaN
        a13 = style_contact_radius(d, s)
        past = (d > 1.0) | ~(a13 < 1.0)
        phi = np.where(past, phi_flat(d), np.arcsin(np.clip(a13, 0.0, 1.0)))
    return np.where(past, np.sin(phi), a13), np.degrees(phi)


def table_axis(marches) -> str:
    """The further parameter the rows span ('' if none): the one with a
    value other than the half-space's (AXIS_DEFAULTS), at most one; a table
    of one layer, or one nu, spans it with a single value."""
    spans = [name for name, default in AXIS_DEFAULTS.items()
             if np.any(getattr(marches, name) != default)]
    if len(spans) > 1:
        raise ValueError(f"a table over s and {' and '.join(spans)} at once cannot be "
                         "interpolated: the query reads tables over s and one more parameter")
    return spans[0] if spans else ""


def build_grid(marches) -> Grid:
    """The spline of the corrections, evaluated on the cache grid: one
    spline per layer, on one box.  A layer is a value of the table's
    further parameter on one branch of the growth seam (`marches.branch`)."""
    from scipy.interpolate import RBFInterpolator

    axis = table_axis(marches)
    branch = np.asarray(marches.branch)
    seam_s = float(np.min(marches.s[branch == ABOVE])) if np.any(branch == ABOVE) else math.inf
    if math.isfinite(seam_s) and not np.any((branch == BELOW) & (marches.s == seam_s)):
        raise ValueError(f"the table's sides of its growth seam do not meet: no loading march "
                         f"at the seam's s = {seam_s:g} (the file's /seam group)")
    values = np.unique(getattr(marches, axis)) if axis else np.array([np.nan])
    pairs = [(b, x) for b in (BELOW, ABOVE) if np.any(branch == b) for x in values]
    layers = [marches.select((branch == b) & ((getattr(marches, axis) == x) if axis else True))
              for b, x in pairs]
    s_list = np.unique(marches.s)
    for b in (BELOW, ABOVE):
        mine = [(x, m) for (bb, x), m in zip(pairs, layers) if bb == b]
        if not mine:
            continue
        s_branch = np.unique(marches.s[branch == b])
        for x, m in mine:
            if np.unique(m.s).size < 2:
                raise ValueError("a table needs marches at two s values at least to interpolate "
                                 "in s" + (" on each side of its growth seam"
                                           if math.isfinite(seam_s) else ""))
            if not np.array_equal(np.unique(m.s), s_branch):
                missing = ", ".join(f"{s:g}" for s in np.setdiff1d(s_branch, m.s))
                which = (" by loading, at the growth seam (the file's /seam group)"
                         if b == BELOW and seam_s in np.setdiff1d(s_branch, m.s) else "")
                raise ValueError(f"the table has no finished march{which} at s = {missing} for "
                                 f"{AXIS_LABEL[axis]} = {x:g}: every value needs the same s "
                                 "grid (run the sweep again to retry it, or sweep without "
                                 "that s)")
    u, v = np.log(marches.W_over_muR), v_of(marches.s, marches.W_over_muR)
    gu = np.linspace(u.min(), u.max(), GRID_U)
    gv = np.linspace(v.min(), v.max(), GRID_V)
    UU, VV = np.meshgrid(gu, gv, indexing="ij")
    c_d, c_phi, lims = [], [], {k: [] for k in ("lo", "hi", "a_hi", "a_lo", "phi_hi")}
    for m in layers:
        um, vm = np.log(m.W_over_muR), v_of(m.s, m.W_over_muR)
        which = spline_map(m.s)
        rbf = RBFInterpolator(spline_coordinates(um, vm, which),
                              np.column_stack(corrections(m.W_over_muR, m.s, m.d_over_R,
                                                          m.phi_deg)),
                              kernel=KERNEL[which], degree=1)
        vals = rbf(spline_coordinates(UU, VV, which))
        c_d.append(vals[:, 0].reshape(UU.shape))
        c_phi.append(vals[:, 1].reshape(UU.shape))
        for key, col, f in (("lo", um, np.min), ("hi", um, np.max), ("a_hi", m.a_over_R, np.max),
                            ("a_lo", m.a_over_R, np.min), ("phi_hi", m.phi_deg, np.max)):
            lims[key].append([f(col[m.s == s]) if np.any(m.s == s) else np.nan for s in s_list])
    return Grid(u=gu, v=gv, c_d=np.stack(c_d, axis=-1).astype(GRID_DTYPE),
                c_phi=np.stack(c_phi, axis=-1).astype(GRID_DTYPE),
                march_s=s_list, march_u_lo=np.array(lims["lo"]), march_u_hi=np.array(lims["hi"]),
                march_a_hi=np.array(lims["a_hi"]), march_a_lo=np.array(lims["a_lo"]),
                march_phi_hi=np.array(lims["phi_hi"]), axis=np.array(axis),
                axis_values=np.array([x for _, x in pairs], float),
                layer_branch=np.array([b for b, _ in pairs], int), seam_s=np.array(seam_s))


class Interpolant:
    """Vectorised d/R and a/R of (W/(mu R), s) from a Grid, and of the
    further parameter t (h/R or nu, in the table's own terms) for a table
    that spans one.

    The grid is read bilinearly (it keeps scipy out of a query's import
    time: 0.35 s of a 0.8 s shell call).  Its spacing, 0.021 in u and 0.025
    in v, returns the table's own rows to 2.2e-4 in d and 3.7e-3 in a (at
    s = 50, phi = 152 deg: past 140 deg a band march's rows lie about 0.06
    apart in u, and a = R sin phi falls steeply); twice the spacing in u
    gave 1.1e-3 and 1.4e-2, twice the points in v as well 2.1e-4 and 3.1e-3,
    and reading the coarser grid bicubically 7.4e-4 and 1.3e-2."""

    def __init__(self, grid: Grid, coordinate=None, rule: str = LAYER_RULE,
                 reach_rule: str = REACH_RULE):
        """`coordinate`: the function of the further parameter's values the
        layers are interpolated in (default AXIS_COORDINATE of the grid's
        axis); `rule`: 'linear' or 'cubic' between layers (layer_weights);
        `reach_rule`: between layers, the reach common to both ('common':
        no layer read past its own marches) or interpolated linearly
        ('blended').  Hooks for comparing choices."""
        if rule not in ("linear", "cubic"):
            raise ValueError(f"rule must be 'linear' or 'cubic', got {rule!r}")
        if reach_rule not in ("common", "blended"):
            raise ValueError(f"reach_rule must be 'common' or 'blended', got {reach_rule!r}")
        self.rule, self.reach_rule = rule, reach_rule
        self.grid = grid
        g = grid
        self.axis = g.axis_name
        self._coordinate = coordinate or AXIS_COORDINATE.get(self.axis)
        self._t = (self._coordinate(g.axis_values) if self.axis
                   else np.zeros(g.axis_values.size))
        self.seam_s = float(g.seam_s)
        # each branch's layers, by ascending coordinate (R/h descends with h)
        self._branches = {}
        for b in np.unique(g.layer_branch):
            idx = np.flatnonzero(g.layer_branch == b)
            idx = idx[np.argsort(self._t[idx])]
            self._branches[int(b)] = (idx, self._t[idx])

    # --- the further parameter -------------------------------------------

    @property
    def axis_range(self) -> tuple[float, float]:
        """The smallest and largest value of the further parameter (NaN, NaN
        for a table over s alone)."""
        vals = self.grid.axis_values
        return float(vals.min()), float(vals.max())

    def branch_of(self, s) -> np.ndarray:
        """The branch (BELOW, ABOVE) a query at s reads: ABOVE from the
        growth seam's s up, BELOW under it and in a table without a seam."""
        return np.where(np.asarray(s, float) >= self.seam_s, ABOVE, BELOW)

    def layer_weights(self, t, rule: str | None = None, s=None) -> np.ndarray:
        """Weights of the layers at each t (and s), shape (t and s
        broadcast) + (K,), summing to 1 over the layers of the branch of s (branch_of; s is
        needed only in a table with a growth seam): linear in the axis
        coordinate between the two layers around t (rule 'linear'), or the
        natural cubic spline through all of them ('cubic'); default the
        interpolant's own rule for the corrections.  t outside the table's
        values is clipped (evaluate flags it)."""
        if s is None and math.isfinite(self.seam_s):
            raise ValueError("this table has a growth seam: the layers' weights need s")
        shape = np.broadcast_shapes(np.shape(t), np.shape(s)) if s is not None else np.shape(t)
        t = np.broadcast_to(np.asarray(t, float), shape)
        side = self.branch_of(np.broadcast_to(np.asarray(0.0 if s is None else s, float), shape))
        out = np.zeros(shape + (self._t.size,))
        for b, (idx, ts) in self._branches.items():
            here = side == b
            if here.any():
                out[here] = self._weights_among(idx, ts, t[here], rule)
        return out

    def _weights_among(self, idx, ts, t, rule) -> np.ndarray:
        """layer_weights over the layers idx (ascending coordinates ts) only."""
        out = np.zeros(np.shape(t) + (self._t.size,))
        K = idx.size
        if K == 1:  # a table over s alone, or of one layer
            out[..., idx[0]] = 1.0
            return out
        tc = np.clip(self._coordinate(t), ts[0], ts[-1])
        if (rule or self.rule) == "cubic" and K >= 3:
            from scipy.interpolate import CubicSpline

            # the spline is linear in its data: its weights are the splines
            # through the unit vectors
            out[..., idx] = CubicSpline(ts, np.eye(K), bc_type="natural")(tc)
            return out
        j = np.clip(np.searchsorted(ts, tc, side="right") - 1, 0, K - 2)
        w = (tc - ts[j]) / (ts[j + 1] - ts[j])
        # at a layer's own value (to round-off) read that layer alone, so
        # that the reach there is its own
        w = np.where(w < 1e-9, 0.0, np.where(w > 1 - 1e-9, 1.0, w))
        np.put_along_axis(out, idx[j][..., None], (1 - w)[..., None], axis=-1)
        np.put_along_axis(out, idx[j + 1][..., None], w[..., None], axis=-1)
        return out

    def _axis_values(self, t, shape):
        if self.axis and t is None:
            raise ValueError(f"this table spans {AXIS_LABEL[self.axis]}: give its value")
        return np.broadcast_to(np.asarray(np.nan if t is None else t, float), shape)

    # --- reading the grid ------------------------------------------------

    def _bilinear(self, fields, u: np.ndarray, v: np.ndarray, t, s) -> list[np.ndarray]:
        """Each grid field of `fields` (U x V x K) at (u, v), bilinear in
        (u, v) and weighted over the layers (layer_weights), which are
        worked out once for all the fields."""
        g = self.grid
        fu = (np.clip(u, g.u[0], g.u[-1]) - g.u[0]) / (g.u[1] - g.u[0])
        fv = (np.clip(v, g.v[0], g.v[-1]) - g.v[0]) / (g.v[1] - g.v[0])
        i = np.minimum(fu.astype(int), g.u.size - 2)
        j = np.minimum(fv.astype(int), g.v.size - 2)
        tu, tv = fu - i, fv - j
        wk = self.layer_weights(t, s=s)
        layers = [k for k in range(wk.shape[-1]) if wk[..., k].any()]
        out = []
        for values in fields:
            total = 0.0
            for k in layers:
                total = total + wk[..., k] * ((1 - tu) * (1 - tv) * values[i, j, k]
                                              + tu * (1 - tv) * values[i + 1, j, k]
                                              + (1 - tu) * tv * values[i, j + 1, k]
                                              + tu * tv * values[i + 1, j + 1, k])
            out.append(total)
        return out

    def _per_march(self, values: np.ndarray, s, t, reduce=None) -> np.ndarray:
        """A per-march quantity (K x S) at s and t: linear in v_limits(s)
        between marches; between layers linear in the axis coordinate, or
        with `reduce` (np.minimum, np.maximum) the extreme of the two
        layers around t, so that no layer is read past its own reach."""
        s = np.asarray(s, float)
        t = self._axis_values(t, s.shape)
        vq, vm = v_limits(s), v_limits(self.grid.march_s)
        wk = self.layer_weights(t, "linear", s)  # a spline could overshoot a reach
        # a layer's row is NaN at the s of the other branch's marches: read
        # between its own
        per_layer = np.stack([np.interp(vq, vm[np.isfinite(row)], row[np.isfinite(row)])
                              for row in values], axis=-1)
        if reduce is None:
            return np.where(wk > 0, wk * per_layer, 0.0).sum(axis=-1)
        # the extreme over the layers read (weight > 0): the others stand aside
        aside = np.inf if reduce is np.minimum else -np.inf
        return reduce.reduce(np.where(wk > 0, per_layer, aside), axis=-1)

    def contact_angle(self, W_over_muR, s, d_over_R, t=None):
        """The contact line's polar angle on the sphere, degrees (0 at the
        sphere's bottom, 90 at its equator), at table points with depth
        d_over_R (from evaluate): the quantity that stays monotonic where
        a/R turns over past the equator."""
        X, s, d = np.broadcast_arrays(np.asarray(W_over_muR, float), np.asarray(s, float),
                                      np.asarray(d_over_R, float))
        t = self._axis_values(t, X.shape)
        u, v = np.log(X), v_of(s, X)
        with np.errstate(invalid="ignore"):
            (c_phi,) = self._bilinear((self.grid.c_phi,), u, v, t, s)
            return np.degrees(contact_line_angle(d, c_phi))

    @property
    def s_max(self) -> float:
        return float(self.grid.march_s[-1])

    @property
    def s_min(self) -> float:
        return float(self.grid.march_s[0])

    def limits(self, s, t=None):
        """ln W/(mu R) range covered at each s (and t): linear in v between
        marches, linear in the axis coordinate between layers."""
        g = self.grid
        common = self.reach_rule == "common"
        return (self._per_march(g.march_u_lo, s, t, np.maximum if common else None),
                self._per_march(g.march_u_hi, s, t, np.minimum if common else None))

    def phi_limit(self, s, t=None):
        """The largest contact-line angle (deg) the table answers at each s:
        each march's own reach, linear in v between marches, as the W limits
        (`limits`).  Why a limit in phi besides the one in W: where growth
        'auto' changes procedure, the reach jumps between neighbouring
        marches (82 deg by loading, 118 deg by rolling, in a table that
        switched at s = 5), and the W limit alone let the spline run past
        the loading march's reach on the strength of the rolling one.  The
        held-out marches between table marches of different reach (s = 0.5,
        4, 15, 70) check the interpolated limit: their contacts inside it
        are answered within 1.3%."""
        return self._per_march(self.grid.march_phi_hi, s, t,
                               np.minimum if self.reach_rule == "common" else None)

    def nearest_march(self, s: float, t: float | None = None) -> dict:
        """The table march nearest to (s, t), for messages: its s, the
        further parameter's value, a/R of its smallest and largest contact
        and its largest contact-line angle (deg)."""
        g = self.grid
        idx, ts = self._branches[int(self.branch_of(s))]
        # without t: the first value
        k = idx[np.argmin(g.axis_values[idx])] if self.axis else idx[0]
        if self.axis and t is not None:
            k = idx[int(np.argmin(np.abs(ts - self._coordinate(t))))]
        own = np.isfinite(g.march_phi_hi[k])  # the marches of s's branch
        j = np.flatnonzero(own)[int(np.argmin(np.abs(v_limits(g.march_s[own]) - v_limits(s))))]
        return {"s": float(g.march_s[j]), "value": float(g.axis_values[k]),
                "a_lo": float(g.march_a_lo[k, j]), "a_hi": float(g.march_a_hi[k, j]),
                "phi_hi": float(g.march_phi_hi[k, j])}

    def _corrections(self, u, s, t):
        """(eq (12)'s d, c_d, c_phi) read off the grid at u = ln W/(mu R), s, t."""
        X = np.exp(u)
        v = v_of(s, X)
        c_d, c_phi = self._bilinear((self.grid.c_d, self.grid.c_phi), u, v, t, s)
        return style_depth(X, s), c_d, c_phi

    def _phi_deg(self, u, s, t):
        """The interpolated contact-line angle (deg) at u = ln W/(mu R), s, t."""
        d12, c_d, c_phi = self._corrections(u, s, t)
        return np.degrees(contact_line_angle(d12 * np.exp(c_d), c_phi))

    def evaluate(self, W_over_muR, s, t=None, extrapolate: bool = False):
        """(d/R, a/R, code, nearest) for arrays of W/(mu R) > 0 and s >= 0
        (and t, the further parameter's value, for a table that spans one).

        code: INSIDE, or the limit crossed (BELOW_SMALLEST, BEYOND_LARGEST
        contact; S_TOO_LARGE, S_TOO_SMALL: a table without s = 0;
        AXIS_OUTSIDE: t outside the table's values).  nearest: the nearest
        valid W/(mu R) (or s, or t, for those limits).  Outside the table,
        d and a are NaN unless `extrapolate`, which gives eq (12)'s d there
        and `extrapolated` a (exact in the JKR and the liquid limits; for the
        half-space: no layer, incompressible).  Inside, a/R = sin phi of the
        interpolated contact-line angle.  Past the contact-line angle the
        bracketing marches reached (phi_limit) is BEYOND_LARGEST too."""
        X, s = np.broadcast_arrays(np.asarray(W_over_muR, float), np.asarray(s, float))
        t = self._axis_values(t, X.shape)
        u = np.log(X)
        lo, hi = self.limits(s, t)
        tol = 1e-9  # table rows themselves are inside
        code = np.full(X.shape, INSIDE)
        code[u < lo - tol] = BELOW_SMALLEST
        code[u > hi + tol] = BEYOND_LARGEST
        code[s > self.s_max * (1 + 1e-12)] = S_TOO_LARGE
        code[s < self.s_min * (1 - 1e-12)] = S_TOO_SMALL
        t_lo, t_hi = self.axis_range
        if self.axis:
            code[(t < t_lo * (1 - 1e-12)) | (t > t_hi * (1 + 1e-12))] = AXIS_OUTSIDE
        nearest = np.select([code == BELOW_SMALLEST, code == BEYOND_LARGEST, code == S_TOO_LARGE,
                             code == S_TOO_SMALL, code == AXIS_OUTSIDE],
                            [np.exp(lo), np.exp(hi), self.s_max, self.s_min,
                             np.clip(t, t_lo, t_hi)], np.nan)
        d12, c_d, c_phi = self._corrections(u, s, t)
        # Past the contact-line angle the bracketing marches reached (1e-3:
        # the grid's own error in phi at the table's rows is 3.6e-4)
        lim = self.phi_limit(s, t)
        over = (code == INSIDE) & (np.degrees(contact_line_angle(d12 * np.exp(c_d), c_phi))
                                   > lim * (1 + 1e-3))
        if over.any():
            # the W where phi reaches the limit: bisection in u (phi grows with W)
            sc, tc, lim_o = s[over], t[over], lim[over]
            a_, b_ = lo[over], u[over]
            for _ in range(50):
                mid = 0.5 * (a_ + b_)
                up = self._phi_deg(mid, sc, tc) > lim_o
                b_, a_ = np.where(up, mid, b_), np.where(up, a_, mid)
            code[over] = BEYOND_LARGEST
            nearest[over] = np.exp(a_)
        inside = code == INSIDE
        d = d12 * np.exp(np.where(inside, c_d, 0.0))
        a = np.where(inside, np.sin(contact_line_angle(d, c_phi)), extrapolated(d, s)[0])
        if not extrapolate:
            d = np.where(inside, d, np.nan)
            a = np.where(inside, a, np.nan)
        return d, a, code, nearest


def surface_share(W_over_muR, s, d_over_R):
    """Share of the adhesion energy that surface tension takes, from eq (12)'s
    split 2 pi W/(mu R) = elastic term + 2 pi s d/R: f = s (d/R) / (W/(mu R))
    = sigma d / (W R).  0 in JKR, 1 in the liquid limit."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.clip(np.asarray(s) * np.asarray(d_over_R) / np.asarray(W_over_muR), 0.0, 1.0)


REGIME_BOUNDS = (0.1, 0.9)


def regime(share):
    """Elasticity-dominated where surface tension takes < 10% of the adhesion
    energy, surface-tension-dominated where it takes > 90%, else transition."""
    share = np.asarray(share)
    return np.where(share < REGIME_BOUNDS[0], "elasticity-dominated",
                    np.where(share > REGIME_BOUNDS[1], "surface-tension-dominated", "transition"))
