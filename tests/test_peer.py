"""The peer benchmark's punch problem (benchmarks/peer/punch.py) on a coarse
mesh: contactst's Newton converges quadratically and its punch force equals
NGSolve's, an independent implementation of the same discrete problem (same
mesh, same quadrature), to round-off.  No timings are tested.  Skipped
without NGSolve (the optional extra `bench`)."""

import importlib.util
import pathlib

import numpy as np
import pytest

pytest.importorskip("ngsolve")

_PATH = pathlib.Path(__file__).resolve().parents[1] / "benchmarks" / "peer" / "punch.py"


@pytest.fixture(scope="module")
def punch():
    spec = importlib.util.spec_from_file_location("peer_punch", _PATH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_punch_force_matches_ngsolve(punch):
    mesh = punch.punch_mesh(8, 1.05)
    c = punch.ContactstPunch(mesh, backend="auto")
    n = punch.NGSolvePunch(mesh, compile_mode="tree")
    rc, rn = c.newton(), n.newton()
    assert c.n_free == n.n_free and c.n_total == n.n_total == 2 * 17 ** 2 + 9 ** 2
    assert rc["iterations"] == rn["iterations"] <= 8
    d = rc["decrements"]
    assert d[-1] < 1e-24 and d[-2] < 1e-3 * d[-3]  # quadratic at the end
    assert rc["force"] > 0
    assert abs(rc["force"] - rn["force"]) <= 1e-10 * abs(rn["force"])
    # from the second step on the iterates are the same functions, so the
    # Newton decrements agree too (the first step's lift differs by basis)
    assert np.allclose(rc["decrements"][1:3], rn["decrements"][1:3], rtol=1e-6)
