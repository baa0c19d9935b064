"""contactst.solver: large-deformation adhesive contact with surface tension.

One call runs one march for one s = sigma/(mu R)::

    from contactst.solver import run_march, SolverOptions
    result = run_march(s=1.0, phi_max_deg=90.0)
    result.a_over_R, result.d_over_R, result.W_over_muR, result.W_over_sigma

Where things are: the mesh in ``mesh``, the material in ``neohooke``, the bulk
integrals in ``bulk``, surface tension in ``surface``, the sphere and the
bonded contact in ``contact``, Newton in ``equilibrium``, G = dGamma/dA in
``release_rate``; the two growth procedures in ``loading`` (the paper's) and
``rolling`` (at zero load), over the shared ``steps``; ``march`` picks one;
``options`` and ``records`` hold the plain dataclasses; ``states`` writes a
march's deformed meshes.
"""

from .march import run_march
from .mesh import MeshOptions
from .options import GROWTH, MAX_PHI_DEG, SolverOptions
from .records import ContactSize, MarchResult

__all__ = ["run_march", "SolverOptions", "MeshOptions", "MarchResult", "ContactSize",
           "GROWTH", "MAX_PHI_DEG"]
