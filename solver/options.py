"""The options of one march, and the checks of a march's inputs."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

from . import retired
from .mesh import MeshOptions

MAX_PHI_DEG = 90.0  # the paper's reach: the contact line at the equator
# The largest phi_max a march takes, whatever its growth (loading stops a
# size or two past the equator; rolling may go on).
PHI_MAX_CEILING_DEG = 170.0
AUTO_ROLLING_FROM_S = 2.0  # growth 'auto': rolling from this s up, loading below
S_MAX = 1000.0
MIN_THICKNESS = 0.1  # h/R: 50 times the innermost ring of the default mesh
MAX_TIP_RINGS = 4  # more would exempt cells that are not at the contact line


# How the contact grows from the seed: the paper's 'loading' (pushed in, and
# unloaded at every contact size), 'rolling' (at zero load, the gel rolled
# onto the sphere node by node) or 'auto' (rolling from AUTO_ROLLING_FROM_S up).
GROWTH = ("loading", "rolling", "auto")


@dataclass(frozen=True)
class SolverOptions:
    """Options of one march; the defaults are the mesh-converged ones.

    Parameters
    ----------
    mesh : MeshOptions
        The graded mesh.
    a_seed : float
        Surface nodes within r <= a_seed R start bonded on the sphere at their
        own radius (linear theory of an incompressible solid: no radial
        displacement); 0 starts from the single node on the axis.
    unload_samples : int
        Interior points solved on each unloading curve; the unloading work is
        integrated by Simpson's rule over them.  0 uses Hermite's rule on the
        end values and slopes (about 1% off at large contacts).  Growth
        'rolling' integrates the rolling work over as many points.
    xtol : float
        Newton stops when its step is below xtol (in units of R).  Near
        equilibrium the energy is stationary, so Gamma and G carry its square.
    max_newton : int
        Newton iterations per solve before it counts as failed.
    profile_radius : float
        Surface profiles are kept for r <= profile_radius R.
    linear_solver : {'auto', 'pardiso', 'pardiso-double', 'superlu'}
        'auto' takes MKL PARDISO when the extra 'fast' is installed, else
        SuperLU.  'pardiso' keeps the factor in single precision and refines
        every solve in double; 'pardiso-double' keeps it in double.  The
        results agree to round-off.
    growth : {'loading', 'rolling', 'auto'}
        How the contact grows (GROWTH).  'loading' passes the equator by a
        size or two at most (then pushing no longer closes the gap);
        'rolling' reaches past it; 'auto' rolls from s = 2 up.
    record_every : int
        Growth 'loading' (and auto's loading marches): unload and record a
        contact size at every n-th surface vertex only.  The contact still
        grows node by node; G comes from a local fit over 7 recorded sizes.
    energy_check_every : int
        Growth 'loading': sample the unloading curve (for Gamma_work, the
        energy check) at every n-th recorded size only; the others carry
        Gamma_work = NaN.  The states, G and d do not depend on it.
    tension_samples : int
        Growth 'loading': 0 (the default), or the number of states sampled
        on each contact size's fixed-contact curve below its unloaded state,
        pulled into tension (to loading.TENSION_DEPTH times the contact's
        loading stroke), for the equilibria under load (solver/under_load.py).  With
        it the unloading curve is sampled at every size.
    tip_rings : int
        0 (the default): every cell must pass the guard (J >= 0.05 at the
        quadrature points; growth 'rolling' also refuses a cell folded at
        a node).  k > 0: the k layers of cells around the contact line are
        exempt, the nodal guard holds everywhere else (growth 'loading'
        too), and the march stops where its global checks fail instead
        (guard.py).  Each size records how many of its states needed
        the exemption (MarchResult.tip_states).  Growth 'auto' applies it
        to its loading marches only.
    """

    mesh: MeshOptions = MeshOptions()
    a_seed: float = 0.01
    unload_samples: int = 3
    xtol: float = 1e-8
    max_newton: int = 25
    profile_radius: float = 4.0
    linear_solver: str = "auto"
    growth: str = "loading"
    record_every: int = 1
    energy_check_every: int = 4
    tension_samples: int = 0
    tip_rings: int = 0

    def as_dict(self) -> dict:
        d = asdict(self)
        d["mesh"] = self.mesh.as_dict()
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "SolverOptions":
        """Options from as_dict's output, including the files written before
        the experiment switches left the product: those switches are accepted
        at the values that left the march unchanged, refused otherwise."""
        d = retired.drop(d, retired.SOLVER, "solver")
        mesh = MeshOptions.from_dict(d.pop("mesh", {}))
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"unknown solver options {unknown}")
        return cls(mesh=mesh, **d)


def check_gel(thickness: float | None = None, poisson: float = 0.5) -> None:
    """Refuse a layer thickness h/R (None: a half-space) or a Poisson's ratio
    no gel can be built with, saying why."""
    if thickness is not None and not (math.isfinite(thickness) and thickness >= MIN_THICKNESS):
        raise ValueError(f"layer thickness h/R must be a finite number >= {MIN_THICKNESS:g} "
                         f"(none: a half-space), got {thickness}")
    if not (math.isfinite(poisson) and 0.0 <= poisson <= 0.5):
        raise ValueError(f"Poisson's ratio must be in [0, 0.5], got {poisson}")


def validate(s: float, phi_max_deg: float, growth: str = "loading", *,
             thickness: float | None = None, poisson: float = 0.5) -> None:
    """Refuse an s, contact angle, layer thickness or Poisson's ratio the
    march cannot take, saying why."""
    check_gel(thickness, poisson)
    if growth not in GROWTH:
        raise ValueError(f"growth must be one of {GROWTH}, got {growth!r}")
    if not math.isfinite(s) or s < 0:
        raise ValueError(f"s = sigma/(mu R) must be a finite number >= 0, got {s}")
    if s > S_MAX:
        raise ValueError(f"s = {s} is beyond the supported range [0, {S_MAX:g}]")
    if not math.isfinite(phi_max_deg) or not 0 < phi_max_deg <= PHI_MAX_CEILING_DEG:
        raise ValueError(f"largest contact angle phi must be in (0, {PHI_MAX_CEILING_DEG:g}] "
                         f"degrees, got {phi_max_deg}")


def check(options: SolverOptions) -> None:
    """Refuse option values no march can run with."""
    if not (isinstance(options.record_every, int) and options.record_every >= 1):
        raise ValueError(f"record_every must be an integer >= 1, got {options.record_every!r}")
    if not (isinstance(options.energy_check_every, int) and options.energy_check_every >= 1):
        raise ValueError("energy_check_every must be an integer >= 1, "
                         f"got {options.energy_check_every!r}")
    if options.record_every != 1 and options.growth == "rolling":
        # rolling records every edge: its cost is the roll, not an unloading
        # ('auto' applies record_every to its loading marches)
        raise ValueError("record_every applies to growth 'loading' (and auto's loading) only")
    if not (isinstance(options.tension_samples, int) and options.tension_samples >= 0):
        raise ValueError(f"tension_samples must be an integer >= 0, got {options.tension_samples!r}")
    if options.tension_samples and options.growth == "rolling":
        raise ValueError("tension_samples applies to growth 'loading' (the contact made under "
                         "load) only")
    if not (isinstance(options.tip_rings, int) and not isinstance(options.tip_rings, bool)
            and 0 <= options.tip_rings <= MAX_TIP_RINGS):
        raise ValueError(f"tip_rings must be an integer in [0, {MAX_TIP_RINGS}], "
                         f"got {options.tip_rings!r}")
    if options.a_seed >= 0.5:
        raise ValueError("a_seed must be < 0.5 R")
