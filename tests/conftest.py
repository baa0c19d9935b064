import pytest

from contactst.solver import MeshOptions
from contactst.solver.halfspace import HalfSpace


@pytest.fixture(scope="session")
def small_halfspace():
    """A coarse half-space with surface tension, for kernel checks."""
    return HalfSpace(2.0, MeshOptions(q=1.15, r_inner=0.01, domain_radius=20.0))
