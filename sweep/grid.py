"""What a sweep computes: the grid of parameter points and the solver settings.

A sweep is a set of *points* (today: values of s = sigma/(mu R)), each one
solver march, plus the settings every march shares (the largest contact size
a_max, the mesh and Newton options).  Points are dicts of named parameters so
that later dimensions (Poisson's ratio, layer thickness h/R, ...) add a name,
not a new code path: the store, the resume logic and the triads carry
whatever names a point has.

The contact sizes of a march are the mesh's surface vertices from the seeded
patch (a/R = a_seed) to a/R = a_max: the solver brings them into contact one
by one, so their number is set by the mesh ratio q (about ln(a_max/a_seed) /
ln q of them).
"""

from __future__ import annotations

import itertools
import json
import math
import operator
from dataclasses import dataclass, field, replace

import numpy as np

from contactst.solver import MeshOptions, SolverOptions
from contactst.solver.options import (AUTO_ROLLING_FROM_S, GROWTH, PHI_MAX_CEILING_DEG, S_MAX,
                                     check, check_gel, validate)

PARAMETERS = ("s",)  # the dimensions of a sweep over s alone (SweepSpec.parameters)
# The optional dimensions, in this order after s: the gel layer's thickness
# h/R (inf: the half-space) and the small-strain Poisson's ratio.
AXES = ("thickness", "poisson")
# The store's groups of marches (Job.role): the table's, the held-out ones,
# and the loading marches at the growth seam (SweepSpec.seam_points).
ROLES = ("marches", "holdout", "seam")


@dataclass(frozen=True)
class SweepSpec:
    """A sweep: its points and the settings all marches share.

    s_values: the s = sigma/(mu R) of the marches, sorted, unique, >= 0.
    a_max:    the largest contact radius a/R of every march (<= 1: the
              contact line at the sphere's equator).
    solver:   mesh and Newton options (SolverOptions).
    holdout_s: s values of held-out marches, stored apart from the table
              (group /holdout) to test the query on data it never saw: at s
              between the grid's, on a mesh shifted by half a ring
              (holdout_solver) so that their contact sizes fall between the
              table's too.
    phi_max:  None, or the largest contact-line polar angle in degrees,
              which then replaces a_max as the reach (past the equator,
              phi > 90, a/R falls again and cannot say how far to go;
              growth 'loading' stops a size or two past the equator,
              'rolling' goes further).
    thickness_values: h/R of a gel layer on a rigid base (inf: the
              half-space), a second dimension of the grid; empty (the
              default): every march on the half-space, and no such dimension.
    poisson_values: the gel's small-strain Poisson's ratios, a further
              dimension; empty: incompressible (0.5), no such dimension.
    holdout_thickness, holdout_poisson: the held-out marches' values of
              those dimensions (empty: the grid's); the held-out points are
              every combination of the held-out values.
    band_from_s: None, or the s from which the rolling marches run on a
              band of finer rings where the contact line lies past about
              100 deg (BAND), with the contact line's cells exempt from the
              fold guard (BAND_TIP_RINGS): solver_for.
    """

    s_values: tuple[float, ...]
    a_max: float = 1.0
    solver: SolverOptions = field(default_factory=SolverOptions)
    holdout_s: tuple[float, ...] = ()
    phi_max: float | None = None
    thickness_values: tuple[float, ...] = ()
    poisson_values: tuple[float, ...] = ()
    holdout_thickness: tuple[float, ...] = ()
    holdout_poisson: tuple[float, ...] = ()
    band_from_s: float | None = None

    def __post_init__(self):
        vals = tuple(sorted({float(v) for v in self.s_values}))
        if not vals:
            raise ValueError("the sweep has no s values")
        held = tuple(sorted({float(v) for v in self.holdout_s}))
        bad = [v for v in vals + held if not math.isfinite(v) or v < 0 or v > S_MAX]
        if bad:
            raise ValueError(f"s = sigma/(mu R) must be finite and in [0, {S_MAX:g}]; got {bad}")
        object.__setattr__(self, "holdout_s", held)
        for name in AXES:
            for attr in (f"{name}_values", f"holdout_{name}"):
                axis = tuple(sorted({float(v) for v in getattr(self, attr)}))
                for v in axis:  # the march's own checks; inf h/R is the half-space
                    try:
                        check_gel(**{name: None if name == "thickness" and v == math.inf
                                     else v})
                    except ValueError as err:
                        raise ValueError(f"{attr}: {err}") from None
                object.__setattr__(self, attr, axis)
            if getattr(self, f"holdout_{name}") and not getattr(self, f"{name}_values"):
                raise ValueError(f"holdout_{name} needs {name}_values (a {name} dimension)")
        if not math.isfinite(self.a_max) or not 0 < self.a_max <= 1:
            raise ValueError(f"a_max = a/R must be in (0, 1] (1: contact line at the equator), "
                             f"got {self.a_max}")
        q = self.solver.mesh.q
        if not (math.isfinite(q) and 1 < q <= 2):
            raise ValueError(f"the mesh ratio q must be in (1, 2], got {q}")
        if self.solver.growth not in GROWTH:
            raise ValueError(f"growth must be one of {GROWTH}, got {self.solver.growth!r}")
        check(self.solver)  # what no march could run with is refused before any runs
        if self.phi_max is not None:
            validate(0.0, self.phi_max, self.solver.growth)
            object.__setattr__(self, "phi_max", float(self.phi_max))
        if self.band_from_s is not None:
            if not (math.isfinite(self.band_from_s) and self.band_from_s >= AUTO_ROLLING_FROM_S):
                raise ValueError(f"band_from_s must be >= {AUTO_ROLLING_FROM_S:g} (the rolling "
                                 f"marches' s), got {self.band_from_s}")
            if self.solver.growth == "loading":
                raise ValueError("band_from_s applies to rolling marches (growth 'rolling' or "
                                 "'auto')")
            if self.solver.tension_samples:
                raise ValueError("band_from_s gives rolling marches, which take no tension "
                                 "samples (growth loading)")
            object.__setattr__(self, "band_from_s", float(self.band_from_s))
        if self.a_max <= self.solver.a_seed:
            raise ValueError(f"a_max = {self.a_max} must exceed the seeded contact "
                             f"a_seed = {self.solver.a_seed}")
        object.__setattr__(self, "s_values", vals)

    @property
    def phi_max_deg(self) -> float:
        """The marches' largest contact-line polar angle: phi_max, or that of
        a_max (a = R sin phi below the equator)."""
        if self.phi_max is not None:
            return self.phi_max
        return math.degrees(math.asin(self.a_max))

    def reach(self) -> str:
        """The reach in words, for messages."""
        if self.phi_max is not None:
            return f"phi = {self.phi_max:g} deg"
        return f"a/R = {self.a_max:g}"

    def axis_values(self, held_out: bool = False) -> dict[str, tuple[float, ...]]:
        """The values of every dimension (empty: the grid lacks it), of the
        grid or of the held-out points (a dimension without held-out values
        takes the grid's)."""
        if held_out:
            return {"s": self.holdout_s,
                    "thickness": self.holdout_thickness or self.thickness_values,
                    "poisson": self.holdout_poisson or self.poisson_values}
        return {"s": self.s_values, "thickness": self.thickness_values,
                "poisson": self.poisson_values}

    @property
    def parameters(self) -> tuple[str, ...]:
        """The grid's dimensions, in order: s, then those of AXES it has."""
        values = self.axis_values()
        return PARAMETERS + tuple(a for a in AXES if values[a])

    def _product(self, values: dict) -> list[dict]:
        names = self.parameters
        return [dict(zip(names, combo)) for combo in itertools.product(*(values[n] for n in names))]

    def points(self) -> list[dict]:
        return self._product(self.axis_values())

    def holdout_points(self) -> list[dict]:
        return self._product(self.axis_values(held_out=True)) if self.holdout_s else []

    @property
    def seam_s(self) -> float | None:
        """The s where growth 'auto' changes procedure, AUTO_ROLLING_FROM_S,
        when the grid has it, some s below it and another above it (so that
        each side of the seam has marches at two s values at least to
        interpolate between); None otherwise, and the grid is read as one
        spline, as before there were two sides."""
        if self.solver.growth != "auto":
            return None
        above = [s for s in self.s_values if s > AUTO_ROLLING_FROM_S]
        below = [s for s in self.s_values if s < AUTO_ROLLING_FROM_S]
        has_seam = AUTO_ROLLING_FROM_S in self.s_values and above and below
        return AUTO_ROLLING_FROM_S if has_seam else None

    def seam_points(self) -> list[dict]:
        """The grid's points at the seam's s, once more: each is also
        marched by loading, the procedure below the seam, so that the table
        has both sides of the seam at that s.  Why: no-slip contact
        remembers how it was made, and there the two procedures put W up
        to 2% apart near the equator (research/seam/); the query reads
        each side from its own marches (query/interpolant.py)."""
        if self.seam_s is None:
            return []
        return self._product(self.axis_values() | {"s": (self.seam_s,)})

    def jobs(self) -> list["Job"]:
        """Every march of the sweep: the table's, the held-out ones, then
        the loading ones at the growth seam."""
        return ([Job("marches", i, p) for i, p in enumerate(self.points())]
                + [Job("holdout", i, p) for i, p in enumerate(self.holdout_points())]
                + [Job("seam", i, p) for i, p in enumerate(self.seam_points())])

    def solver_for(self, role: str, s: float = 0.0) -> SolverOptions:
        """The options of a march: held-out marches on a mesh shifted by
        half a ring, so that their contact sizes fall between the table's;
        the seam's marches grown by loading, as growth 'auto' grows below
        the seam; from band_from_s up, the rolling marches on the band of
        finer rings past the equator, grown by rolling with the contact
        line's cells exempt (growth 'auto' keeps the guard there)."""
        m = self.solver.mesh
        if role == "holdout":
            m = replace(m, r_inner=m.r_inner * math.sqrt(m.q))
        if role == "seam":
            return replace(self.solver, mesh=m, growth="loading")
        if self.band_from_s is not None and s >= self.band_from_s:
            return replace(self.solver, mesh=replace(m, **BAND), growth="rolling",
                           tip_rings=BAND_TIP_RINGS)
        return replace(self.solver, mesh=m)

    def contact_sizes_estimate(self) -> int:
        q = self.solver.mesh.q
        # the surface vertices are spaced geometrically in their reference
        # radius r0, which keeps growing past the equator; r0 = 2 sin(phi/2)
        # (the flat disc with the cap's area) is a rough count, for the
        # progress line: 82 sizes at s = 1 to the equator, 85 estimated
        phi = math.radians(self.phi_max_deg)
        r0 = 2 * math.sin(phi / 2)
        vertices = math.log(r0 / max(self.solver.a_seed, 1e-3)) / math.log(q)
        return int(round(vertices / self.solver.record_every))

    def as_dict(self) -> dict:
        """Everything that fixes the results (the key a resumed sweep must match)."""
        d = {"parameters": list(self.parameters), "s_values": list(self.s_values),
             "a_max": self.a_max, "solver": self.solver.as_dict(),
             "holdout_s": list(self.holdout_s)}
        if self.phi_max is not None:  # absent in files written before it existed
            d["phi_max"] = self.phi_max
        for a in AXES:  # only when the grid has the dimension: older files match
            if getattr(self, f"{a}_values"):
                d[f"{a}_values"] = list(getattr(self, f"{a}_values"))
                d[f"holdout_{a}"] = list(getattr(self, f"holdout_{a}"))
        if self.band_from_s is not None:  # absent in files written before it existed
            d["band_from_s"] = self.band_from_s
            d["band"] = band_record()
        return d

    def to_json(self) -> str:
        return json.dumps(self.as_dict(), sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> "SweepSpec":
        d = json.loads(text)
        if d.get("mesh_from_s"):
            raise ValueError("this sweep used a per-s mesh (mesh_from_s), an experiment "
                             "this version does not run (see research/)")
        if "band" in d and d["band"] != band_record():
            raise ValueError(f"this sweep's rolling marches ran on another band ({d['band']}) "
                             f"than this version's ({band_record()})")
        return cls(s_values=tuple(d["s_values"]), a_max=d["a_max"],
                   solver=SolverOptions.from_dict(d["solver"]),
                   holdout_s=tuple(d.get("holdout_s", ())), phi_max=d.get("phi_max"),
                   band_from_s=d.get("band_from_s"),
                   **{k: tuple(d.get(k, ())) for a in AXES
                      for k in (f"{a}_values", f"holdout_{a}")})


def point_label(index: int, point: dict) -> str:
    """Name of a point's group in the store: sorts in grid order, readable."""
    return f"{index:03d}_" + "_".join(f"{k}={v:g}" for k, v in point.items())


def label_index(name: str) -> int:
    """The grid index a group name starts with (groups sort by it, not by name)."""
    return int(name.split("_", 1)[0])


@dataclass(frozen=True)
class Job:
    """One march of a sweep: a table point ("marches") or a held-out one."""

    role: str
    index: int
    point: dict

    @property
    def label(self) -> str:
        """Its group's path in the store."""
        return f"{self.role}/{point_label(self.index, self.point)}"


# --- presets ---------------------------------------------------------------

BASE_S = (0.0, 0.01, 0.03, 0.1, 0.3, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0, 100.0)
# one between each pair, roughly; s = 1.5 sits across the seam of growth
# 'auto' (loading at s = 1, rolling at s = 2)
HOLDOUT_S = (0.005, 0.05, 0.5, 1.5, 4.0, 15.0, 70.0)
# The shipped table's loading marches pass the equator by a size or two, and
# their last rows change fast with s; it also marches s = 1.5, so that the
# spline below the seam has rows past the equator between s = 1 and 2, and
# holds out s = 1.75 across the seam instead, and s = 2.5 just above it,
# where the rolling marches' spline starts (SweepSpec.seam_points).
# It also marches s = 30, where the rolling marches' s grid had its widest
# step (20 to 50): a march at s = 35 was answered 1.35% off in d at
# 105 deg from the table without it, 0.92% with it (held out now, with
# s = 70 on the step above).
# And s = 15, where the band's marches' reach rises fastest with s (140 deg
# at s = 10, 153 deg at s = 20): a held-out march at s = 15 past the s = 10
# march's reach was answered 1.3% off in a (at 145 deg); with s = 15
# marched, the held-out s = 12.5 is within 0.74% (benchmarks/query_reach.py).
PUBLISHED_S = tuple(sorted(BASE_S + (1.5, 15.0, 30.0)))
PUBLISHED_HOLDOUT_S = tuple(sorted(set(HOLDOUT_S) - {1.5, 15.0} | {1.75, 2.5, 12.5, 35.0}))
# deg, the contact-line polar angle: the ceiling, so that the marches on the
# band (below) go as far as their states stay admissible
PUBLISHED_PHI_MAX = PHI_MAX_CEILING_DEG
# The band: past the equator the contact line's reference radius grows
# slowly (about 1.4 R at 90 deg, 1.8 R at 160 deg) while phi grows fast, so
# the rolling marches from PUBLISHED_BAND_FROM_S up bring the ring ratio
# down to 1.01 between 1.3 and 1.7 R (where the contact line lies past
# about 100 deg), with the two layers of cells at the contact line exempt
# from the fold guard.  Even so a recorded contact size moves the contact
# line by about 5 deg there (on rings of 1.03, 11-16 deg, and the query
# between such rows was 1.5% off in a at 149 deg).  For every rolling
# march (from s = 2 up): on it they go on until the gel's wedge at the
# contact line closes, the end of the states with a contact line (121 deg
# at s = 2, 132 at s = 5, 140 at s = 10; research/past_equator/wedge.py),
# where without it those below s = 10 stopped on a folded cell with the
# wedge still 36-48 deg open; a finer band (1.0075) moves W/(mu R) and d/R
# by less than 0.3% as far as both reach (band_table.py; results
# band-low-s.json for s = 2-5, band-table.json above).
# Past the farthest contact line (1.77 R, s = 100 at 162 deg) the ratio goes
# back to q between 1.9 and 2.3 R: rings of 1.01 out to the end of the fine
# zone were a quarter of a band march's unknowns, and without them the
# marches take 0.62-0.82 of the time, reach as far and move W/(mu R) and
# d/R by at most 1.5e-6 (research/mesh_economy/band_return.py).
# The query reads the band's marches across s in the coordinates of
# query/interpolant.py (in (u, v) itself a march at s = 35 was 2.5% off in
# d from the others without s = 30; research/s_interp/).
BAND = {"q_outer": 1.01, "grade_start": 1.3, "grade_end": 1.7,
        "return_start": 1.9, "return_end": 2.3}
BAND_TIP_RINGS = 2
PUBLISHED_BAND_FROM_S = AUTO_ROLLING_FROM_S


def band_record() -> dict:
    """The band as a sweep file's spec records it."""
    return dict(BAND, tip_rings=BAND_TIP_RINGS)


# The published table's mesh: the fine zone out to 3.5 R, and fewer unknowns
# where the field is smooth (about 30% fewer; the marches' W/(mu R) and d/R
# within 0.1% of the fuller mesh's, their reach unchanged:
# research/mesh_economy/).  The innermost 16 rings
# go (r_inner 5.1e-3 R, half the seed contact, on the same ring radii, so
# the contact sizes stay where they were), the angular divisions grow by
# 1.4 from the surface (8 instead of 10, the first one within 3%), and the
# far field's rings may grow by up to 1.6.
PUBLISHED_MESH = MeshOptions(r_fine=3.5, r_inner=MeshOptions().r_inner * MeshOptions().q ** 16,
                             angle_growth=1.4, q_far=1.6)
# The published loading marches (s < 2) exempt the two layers of cells
# around the contact line from the fold guard (solver/guard.py; growth
# 'auto' keeps the guard in its rolling marches): benchmarks/tip_convergence.py.
PUBLISHED_TIP_RINGS = 2
# The table under load: the shared s grid (BASE_S), every march grown under load
# (growth 'loading' at every s: only it makes the fixed-contact curves) with
# its curves pulled into tension, on the converged mesh, to a/R = LOAD_A_MAX.
# A contact size is recorded (unloaded and pulled) at every LOAD_RECORD_EVERY-th
# surface vertex: the sizes stay 12% apart in a, and the pull-offs move from
# recording every vertex by at most 0.1% where the pull-off contact is below
# a/R = 0.2 and 0.6% above (where the contacts can be pulled only one to
# three tension samples deep), for half the work.
LOAD_A_MAX = 0.5
LOAD_TENSION = 8
LOAD_RECORD_EVERY = 2
# The tables over a second dimension: s x h/R (layers on a rigid base) and
# s x nu (compressible gels), on the converged mesh to the equator, over the
# shared s grid (the query interpolates in s as on the half-space).
AXIS_S = BASE_S
AXIS_HOLDOUT_S = HOLDOUT_S
THICKNESS_VALUES = (1.0, 2.0, 5.0, 20.0, 100.0)
HOLDOUT_THICKNESS = (1.5, 10.0)
POISSON_VALUES = (0.3, 0.4, 0.45, 0.5)
HOLDOUT_POISSON = (0.35, 0.475)


def preset(name: str) -> SweepSpec:
    """The named grids.

    quick:      five s values to a/R = 0.5 on a coarse mesh (q = 1.15:
                about 23 contact sizes per march; at s = 0 W is 2.1% above
                JKR at a/R = 0.05 and 7.0% at 0.4, against 0.2% and 4.5% on
                the converged mesh), to try the tool and for CI;
    load:       the shipped table under load: the shared s values
                (BASE_S: the published ones but 1.5, 15 and 30) and held-out marches,
                grown under load at every s with 8 tension samples per
                contact size (the force curves of any
                W/(mu R): query/under_load.py), on the converged mesh with
                every second vertex recorded (about 34 contact sizes), to
                a/R = 0.5;
    published:  the grid of the shipped table, at the converged default
                ring ratio (q = 1.06: about 80 contact sizes per march to
                the equator), to a contact-line angle of up to 170 deg
                with growth 'auto' (the paper's loading below s = 2, which
                stops a size or two past the equator; rolling from s = 2
                up, which goes on past it on the band of finer rings,
                BAND) and the fine zone out to 3.5 R, with fewer
                unknowns where the field is smooth (PUBLISHED_MESH:
                past the equator the contact line's reference radius
                reaches about 1.8 R),
                with the contact line's cells of the loading marches
                exempt from the fold guard (PUBLISHED_TIP_RINGS) and those
                marches stopped by their global checks instead;
    thickness:  the shared s values x h/R = 1, 2, 5, 20, 100 (layers on
                a rigid base), held out the shared held-out s x h/R =
                1.5, 10, to the equator on the default mesh: the shipped
                table over h/R (make axis-tables);
    poisson:    the same over nu = 0.3, 0.4, 0.45, 0.5, held out 0.35, 0.475.
    """
    if name == "quick":
        return SweepSpec(s_values=(0.0, 0.1, 1.0, 10.0, 100.0), a_max=0.5,
                         solver=SolverOptions(mesh=MeshOptions(q=1.15), a_seed=0.02))
    if name == "published":
        return SweepSpec(s_values=PUBLISHED_S,
                         solver=SolverOptions(mesh=PUBLISHED_MESH, growth="auto",
                                              tip_rings=PUBLISHED_TIP_RINGS),
                         holdout_s=PUBLISHED_HOLDOUT_S, phi_max=PUBLISHED_PHI_MAX,
                         band_from_s=PUBLISHED_BAND_FROM_S)
    if name == "load":
        return SweepSpec(s_values=BASE_S, a_max=LOAD_A_MAX,
                         solver=SolverOptions(growth="loading", tension_samples=LOAD_TENSION,
                                              record_every=LOAD_RECORD_EVERY),
                         holdout_s=HOLDOUT_S)
    if name in ("thickness", "poisson"):
        axis = ({"thickness_values": THICKNESS_VALUES, "holdout_thickness": HOLDOUT_THICKNESS}
                if name == "thickness" else
                {"poisson_values": POISSON_VALUES, "holdout_poisson": HOLDOUT_POISSON})
        return SweepSpec(s_values=AXIS_S, solver=SolverOptions(growth="auto"),
                         holdout_s=AXIS_HOLDOUT_S, phi_max=90.0, **axis)
    raise ValueError(f"unknown preset {name!r}; choose one of {', '.join(PRESETS)}")


PRESETS = ("quick", "published", "load", "thickness", "poisson")


def parse_s_values(items: list[str]) -> tuple[float, ...]:
    """s values from the command line: numbers, comma lists ('0,0.1,1') and
    log ranges 'log:START:STOP:N' (N values from START to STOP, both > 0)."""
    out: list[float] = []
    for item in items:
        for part in item.split(","):
            part = part.strip()
            if not part:
                continue
            if part.startswith("log:"):
                fields = part[4:].split(":")
                if len(fields) != 3:
                    raise ValueError(f"log range {part!r} must read log:START:STOP:N")
                try:
                    lo, hi, n = float(fields[0]), float(fields[1]), int(fields[2])
                except ValueError:
                    raise ValueError(f"log range {part!r} must read log:START:STOP:N "
                                     "with numbers START, STOP and a whole N") from None
                if not (lo > 0 and hi > lo and n >= 2):
                    raise ValueError(f"log range {part!r}: need 0 < START < STOP and N >= 2")
                out.extend(float(v) for v in np.geomspace(lo, hi, n))
            else:
                try:
                    out.append(float(part))
                except ValueError:
                    raise ValueError(f"s value {part!r} is not a number") from None
    return tuple(out)


def with_overrides(spec: SweepSpec, *, s_values=None, a_max=None, q=None,
                   holdout_s=None, phi_max=None, growth=None, thickness_values=None,
                   poisson_values=None, tension_samples=None, tip_rings=None) -> SweepSpec:
    """The spec with the command line's explicit choices put in (explicit
    thickness or Poisson values are the user's own dimension: the preset's
    held-out values of it do not carry over; an explicit ring ratio, growth
    other than the preset's, tension samples or tip rings are the user's
    for every march: the preset's band for its rolling marches, with its
    own exempt layers, does not carry over)."""
    if thickness_values is not None:
        spec = replace(spec, thickness_values=tuple(thickness_values), holdout_thickness=())
    if poisson_values is not None:
        spec = replace(spec, poisson_values=tuple(poisson_values), holdout_poisson=())
    if a_max is not None and phi_max is not None:
        raise ValueError("give --a-max or --phi-max, not both")
    solver = spec.solver
    if q is not None:  # the user's q, for every march
        solver = replace(solver, mesh=replace(solver.mesh, q=q))
    if growth is not None:
        # a preset's exemption of the contact line's cells is its loading
        # marches' (growth 'auto' drops it in rolling ones): not carried
        # over to a sweep grown by rolling
        solver = replace(solver, growth=growth,
                         tip_rings=0 if growth == "rolling" else solver.tip_rings)
    if tension_samples is not None:
        # the fixed-contact curves for equilibria under load (solver/under_load.py)
        solver = replace(solver, tension_samples=int(tension_samples))
    if tip_rings is not None:
        solver = replace(solver, tip_rings=operator.index(tip_rings))
    # An explicit s grid is the user's own sweep: the preset's held-out
    # marches (chosen between the preset's s values) do not carry over.
    keep_held = holdout_s is not None or s_values is None
    if (q is not None or (growth is not None and growth != spec.solver.growth)
            or tension_samples is not None or tip_rings is not None):
        spec = replace(spec, band_from_s=None)
    return replace(spec, s_values=spec.s_values if s_values is None else s_values,
                   a_max=spec.a_max if a_max is None else a_max, solver=solver,
                   holdout_s=holdout_s if holdout_s is not None else
                   spec.holdout_s if keep_held else (),
                   holdout_thickness=spec.holdout_thickness if keep_held else (),
                   holdout_poisson=spec.holdout_poisson if keep_held else (),
                   phi_max=phi_max if phi_max is not None else
                   None if a_max is not None else spec.phi_max)
