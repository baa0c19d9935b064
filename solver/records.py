"""A march's results: one record per contact size, and the march's arrays.

The field names of MarchResult are the dataset names of the sweep file
(sweep/store.py writes STORED under them), so a result read back from HDF5
has the names it had in Python.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .release_rate import HALF_WINDOW, energy_release_rate, local_loglog_fit


@dataclass(frozen=True)
class ContactSize:
    """One recorded contact size: an equilibrium at zero load, and how it was reached.

    Lengths over R, energies over mu R^3, loads over mu R^2.  `unload_delta`
    and `unload_P` sample the unloading curve at fixed contact (growth
    'loading'); a contact grown at zero load has none (empty arrays).
    """

    phi: float                  # contact-line polar angle on the sphere, rad
    a_over_R: float
    d_raw: float                # depth of the sphere's lowest point, at this node
    Gamma: float                # stored energy U_E + s (A_gel - A_gel,0)
    Gamma_work: float           # the work that made the contact (NaN: not checked)
    load_delta: float           # delta where the contact was made
    load_P: float               # P there (0 at zero-load growth)
    unload_delta: np.ndarray
    unload_P: np.ndarray
    tension_delta: np.ndarray   # the fixed-contact curve below the unloaded state
    tension_P: np.ndarray       # (empty unless SolverOptions.tension_samples; NaN past its end)
    profile_r: np.ndarray       # unloaded surface profile, current r and z
    profile_z: np.ndarray
    newton_iterations: int      # since the last recorded size
    factorizations: int
    tip_states: int = 0         # of the states since the last recorded size, those accepted
                                # with cells at the contact line failing the guard (guard.py)

    @property
    def area(self) -> float:
        """Contact area on the sphere over R^2."""
        return 2 * np.pi * (1 - np.cos(self.phi))


@dataclass
class MarchResult:
    """A march: every recorded contact size, G = dGamma/dA and the fitted depth.

    Equilibrium W = G makes each size a triad (a/R, W/(mu R), W/sigma) and
    (d/R, W/(mu R), W/sigma).
    """

    s: float
    phi: np.ndarray            # contact-line polar angle on the sphere, rad
    a_over_R: np.ndarray
    area: np.ndarray           # contact area on the sphere / R^2
    d_over_R: np.ndarray       # depth of the sphere's lowest point (local fit)
    d_raw: np.ndarray          # the same, node by node (alternates by ~0.5%)
    d_noise: np.ndarray        # rms relative node-to-node noise of d
    G_noise: np.ndarray        # rms relative noise of the ln Gamma fit behind G
    Gamma: np.ndarray          # from the stored energy, mu R^3
    Gamma_work: np.ndarray     # from the work done, mu R^3 (the energy check)
    G: np.ndarray              # dGamma/dA = W/(mu R) at equilibrium
    load_delta: np.ndarray
    load_P: np.ndarray
    unload_delta: np.ndarray   # (n, k): loaded to unloaded; k = 0 at zero-load growth
    unload_P: np.ndarray
    tension_delta: np.ndarray  # (n, m): unloaded into tension, m = SolverOptions.tension_samples
    tension_P: np.ndarray
    profiles_r: np.ndarray     # (n, m) unloaded surface profile, current r
    profiles_z: np.ndarray
    newton_iterations: np.ndarray
    factorizations: np.ndarray
    n_dofs: int
    options: dict = field(default_factory=dict)
    wall_time: float = 0.0
    failure: str | None = None
    thickness: float | None = None  # h/R of a layer on a rigid base; None: half-space
    poisson: float = 0.5            # small-strain Poisson's ratio (0.5: incompressible)
    # states accepted with cells at the contact line failing the guard, per
    # size (guard.py); None: zeros (files written before it was recorded)
    tip_states: np.ndarray | None = None

    def __post_init__(self):
        if self.tip_states is None:
            self.tip_states = np.zeros(np.shape(self.phi), dtype=int)

    @property
    def W_over_muR(self) -> np.ndarray:
        return self.G

    @property
    def W_over_sigma(self) -> np.ndarray:
        with np.errstate(divide="ignore"):
            return self.G / self.s if self.s > 0 else np.full_like(self.G, np.inf)

    def rows(self) -> list[dict]:
        """One dict per contact size (the JSON lines of `contactst solve`);
        W/sigma is None (JSON null) at s = 0, and Gamma_work None where the
        energy check skipped a size: NaN is not JSON."""
        return [{"phi_deg": math.degrees(float(self.phi[i])),
                 "a_over_R": float(self.a_over_R[i]),
                 "d_over_R": float(self.d_over_R[i]),
                 "W_over_muR": float(self.G[i]),
                 "W_over_sigma": _finite_or_none(self.W_over_sigma[i]),
                 "Gamma": float(self.Gamma[i]),
                 "Gamma_work": _finite_or_none(self.Gamma_work[i]),
                 "G": float(self.G[i]),
                 "newton_iterations": int(self.newton_iterations[i]),
                 "tip_states": int(self.tip_states[i])}
                for i in range(self.phi.size)]


# The datasets of a march's group in the sweep file: MarchResult's names.
STORED = ("phi", "a_over_R", "area", "d_over_R", "d_raw", "d_noise", "W_over_muR",
          "W_over_sigma", "Gamma", "Gamma_work", "G", "G_noise", "newton_iterations",
          "factorizations", "load_delta", "load_P", "unload_delta", "unload_P",
          "tension_delta", "tension_P", "profiles_r", "profiles_z", "tip_states")


def assemble(sizes: list[ContactSize], *, s: float, n_dofs: int, options: dict,
             failure: str | None, wall_time: float, thickness: float | None = None,
             poisson: float = 0.5) -> MarchResult:
    """The march's arrays from its records, with G = dGamma/dA (eq 11) and
    the depth from a local fit of ln d against ln A."""
    n = len(sizes)
    if n == 0:
        # here, not at the top: reading records from a table does not need
        # the solver (equilibrium imports scikit-fem)
        from .equilibrium import ConvergenceError

        raise ConvergenceError(failure or "the first contact step did not converge")

    def column(name, dtype=float):
        return np.asarray([getattr(c, name) for c in sizes], dtype=dtype)

    def block(name):
        return np.asarray([getattr(c, name) for c in sizes], dtype=float).reshape(n, -1)

    phi, area, d_raw, Gamma = column("phi"), column("area"), column("d_raw"), column("Gamma")
    if n >= 2 * HALF_WINDOW + 1:
        G, G_noise = energy_release_rate(area, Gamma)
        d_fit, _, d_noise = local_loglog_fit(area, d_raw)
    else:
        G = G_noise = d_fit = d_noise = np.full(n, np.nan)
        failure = failure or f"only {n} contact sizes reached: too few to compute G"
    return MarchResult(
        s=float(s), phi=phi, a_over_R=column("a_over_R"), area=area, d_over_R=d_fit,
        d_raw=d_raw, d_noise=d_noise, G_noise=G_noise, Gamma=Gamma,
        Gamma_work=column("Gamma_work"), G=G, load_delta=column("load_delta"),
        load_P=column("load_P"), unload_delta=block("unload_delta"),
        unload_P=block("unload_P"), tension_delta=block("tension_delta"),
        tension_P=block("tension_P"), profiles_r=block("profile_r"),
        profiles_z=block("profile_z"),
        newton_iterations=column("newton_iterations", float).astype(int),
        factorizations=column("factorizations", float).astype(int),
        tip_states=column("tip_states", float).astype(int),
        n_dofs=n_dofs, options=options, wall_time=wall_time, failure=failure,
        thickness=thickness, poisson=poisson)


def _finite_or_none(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None
