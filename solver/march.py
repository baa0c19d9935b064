"""One march for one s = sigma/(mu R): the growth procedure picked by the options.

Two procedures grow the contact from the seed, each in its own module:
``loading`` (the paper's, under load and unloaded at every size; it stops a
size or two past the equator) and ``rolling`` (at zero load, further past
it at large s).  Growth
'auto' takes rolling from s = AUTO_ROLLING_FROM_S up, where it is the one that
reaches past the equator, and loading below, where the two differ by how the
no-slip contact was made (W up to 1.9% apart near the equator at s = 1).
"""

from __future__ import annotations

from dataclasses import replace

from .loading import run_loading_march
from .options import (AUTO_ROLLING_FROM_S, MAX_PHI_DEG, SolverOptions, check, validate)
from .records import MarchResult
from .rolling import run_rolling_march


def run_march(s: float, phi_max_deg: float = MAX_PHI_DEG,
              options: SolverOptions = SolverOptions(), progress=None,
              on_size=None, *, thickness: float | None = None,
              poisson: float = 0.5) -> MarchResult:
    """March the contact from the seed to the contact-line angle phi_max_deg.

    Parameters
    ----------
    s : float
        sigma/(mu R), dimensionless, in [0, 1000].
    phi_max_deg : float
        The largest contact-line polar angle on the sphere, degrees (90: the
        equator, which growth 'loading' passes by a size or two at most).
    options : SolverOptions
        Mesh, Newton and growth options.
    progress : callable, optional
        Called as progress(phi_deg, phi_max_deg) after every recorded size.
    thickness : float, optional
        h/R of a gel layer bonded to a rigid base; None (the default) is
        the half-space.
    poisson : float
        The gel's small-strain Poisson's ratio in [0, 0.5]; 0.5 (the
        default) is incompressible.
    on_size : callable, optional
        Called as on_size(gel, state, contact_size) at every recorded
        size, with the equilibrium at zero load (equilibrium.State) on the
        mesh of `gel`: the hook for looking at the deformed gel
        (states.StateWriter writes it to files).

    Returns
    -------
    MarchResult
        Every recorded contact size; `failure` says why the march stopped
        early, if it did.

    Examples
    --------
    >>> from contactst.solver import MeshOptions, SolverOptions, run_march
    >>> r = run_march(1.0, 20.0, SolverOptions(mesh=MeshOptions(q=1.15)))
    >>> r.failure is None, bool(r.a_over_R[-1] < 0.35)
    (True, True)
    """
    validate(s, phi_max_deg, options.growth, thickness=thickness, poisson=poisson)
    check(options)
    if options.growth == "auto":
        rolling = s >= AUTO_ROLLING_FROM_S
        # A march grown at zero load has no fixed-contact curves to pull.
        # Its contact line's cells stay under the guard: past the equator,
        # states accepted without it converge neither with the mesh nor in
        # their energy balance at s = 1 (benchmarks/tip_convergence.py),
        # while below the equator the loading marches' do.
        chosen = replace(options, growth="rolling" if rolling else "loading",
                         record_every=1 if rolling else options.record_every,
                         tension_samples=0 if rolling else options.tension_samples,
                         tip_rings=0 if rolling else options.tip_rings)
        result = run_march(s, phi_max_deg, chosen, progress, on_size, thickness=thickness,
                           poisson=poisson)
        result.options = result.options | {"growth": "auto"}
        return result
    if options.growth == "rolling":
        return run_rolling_march(s, phi_max_deg, options, progress, on_size,
                                 thickness=thickness, poisson=poisson)
    return run_loading_march(s, phi_max_deg, options, progress, on_size,
                             thickness=thickness, poisson=poisson)
