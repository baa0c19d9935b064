"""contactst.solver: large-deformation adhesive contact with surface tension.

One call runs the paper's load/unload march for one s = sigma/(mu R)::

    from contactst.solver import run_march, SolverOptions
    result = run_march(s=1.0, phi_max_deg=90.0)
    result.a_over_R, result.d_over_R, result.W_over_muR, result.W_over_sigma

Where things are: the mesh in ``mesh``, the material in ``neohooke``, the bulk
integrals in ``bulk``, surface tension in ``surface`` (surface elasticity on
top of it in ``surface_stress``), the sphere and the
bonded contact in ``contact``, Newton in ``equilibrium``, the march in
``march``, G = dGamma/dA in ``release_rate``.
"""

from .march import MarchResult, SolverOptions, run_march, MAX_PHI_DEG
from .mesh import MeshOptions
from .results import rows

__all__ = ["run_march", "SolverOptions", "MeshOptions", "MarchResult", "MAX_PHI_DEG", "rows"]
