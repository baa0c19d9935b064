"""Contact grown at zero load (growth='rolling', solver/rolling.py), fast.

Oracles: the paper's loading procedure, an independent path to the same
contacts (on the same mesh, at large s, the two give the same unloaded states: at s = 10,
q = 1.06, G agrees to 1e-4 up to a/R = 0.5 and 0.2% at 0.9), the energy
balance (the rolling work against the stored energy) and the liquid limit."""

import numpy as np
import pytest

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.equilibrium import State
from contactst.solver.rolling import RollingStart, roll_angle, run_rolling_march
from contactst.theory import liquid_depth

COARSE = dict(mesh=MeshOptions(q=1.15), a_seed=0.02)


@pytest.fixture(scope="module")
def pair():
    rolled = run_march(10.0, 35.0, SolverOptions(growth="rolling", **COARSE))
    loaded = run_march(10.0, 35.0, SolverOptions(**COARSE))
    return rolled, loaded


def test_rolling_agrees_with_loading_below_the_equator(pair):
    rolled, loaded = pair
    assert rolled.failure is None and loaded.failure is None
    a = np.linspace(0.08, 0.5, 8)
    for field, tol in (("G", 2e-3), ("d_over_R", 2e-3)):
        fr = np.interp(np.log(a), np.log(rolled.a_over_R), np.log(getattr(rolled, field)))
        fl = np.interp(np.log(a), np.log(loaded.a_over_R), np.log(getattr(loaded, field)))
        assert np.all(np.abs(fr - fl) < tol), (field, np.exp(fr - fl) - 1)


def test_rolling_on_from_a_loading_march(pair):
    """A rolling march started at a loading march's last unloaded size
    (RollingStart) carries its history: the work of both growths together
    is the stored energy (eq 10), the contact line goes on from where it
    was, and at s = 10 its states are those of rolling from the seed (the
    two procedures agree there)."""
    rolled = pair[0]
    last = {}
    loaded = run_march(10.0, 20.0, SolverOptions(energy_check_every=1, **COARSE),
                       on_size=lambda gel, state, size: last.update(gel=gel, state=state))
    start = RollingStart.from_state(last["gel"], last["state"], loaded.Gamma_work[-1])
    on = run_rolling_march(10.0, 30.0, SolverOptions(growth="rolling", **COARSE), start=start)
    assert on.phi.size >= 2 and on.phi[0] > loaded.phi[-1] and np.degrees(on.phi[-1]) <= 30.0
    np.testing.assert_allclose(on.Gamma_work, on.Gamma, rtol=1e-3)
    # Gamma at the same contact area (a power of it: read log-log)
    gamma = np.exp(np.interp(np.log(on.area), np.log(rolled.area), np.log(rolled.Gamma)))
    np.testing.assert_allclose(on.Gamma, gamma, rtol=3e-3)
    # the sphere clear of the flat gel: nothing bonded to start from
    free = State(x=last["gel"].reference_state(), delta=-1.0, load=0.0, iterations=0)
    with pytest.raises(ValueError, match="run of bonded"):
        RollingStart.from_state(last["gel"], free, 0.0)


def test_rolling_work_equals_stored_energy(pair):
    r = pair[0]
    sel = r.a_over_R > 0.05
    np.testing.assert_allclose(r.Gamma_work[sel], r.Gamma[sel], rtol=1e-4)


def test_rolling_at_large_s_is_liquid():
    r = run_march(100.0, 30.0, SolverOptions(growth="rolling", **COARSE))
    assert r.failure is None
    sel = r.a_over_R > 0.05
    assert np.all(np.abs(r.d_over_R[sel] / liquid_depth(r.W_over_sigma[sel]) - 1) < 0.04)


def test_roll_angle_puts_the_node_on_the_sphere():
    b = np.array([np.sin(1.2), -np.cos(1.2)])  # a contact point on the unit sphere
    for v in (np.array([0.05, 0.0]), np.array([0.03, 0.04]), np.array([-0.01, 0.08])):
        alpha = roll_angle(b, v)
        c, s = np.cos(alpha), np.sin(alpha)
        landed = b + np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])
        assert abs(np.hypot(*landed) - 1) < 1e-12
        assert abs(alpha) < np.pi


def test_growth_is_checked():
    with pytest.raises(ValueError, match="growth"):
        run_march(1.0, 30.0, SolverOptions(growth="sliding"))
    with pytest.raises(ValueError, match="contact angle"):
        run_march(1.0, 175.0, SolverOptions(growth="rolling"))


def test_auto_growth_picks_by_s():
    opts = SolverOptions(growth="auto", **COARSE)
    low = run_march(1.0, 100.0, opts)   # loading below s = 2: here it stops before the equator
    assert low.phi.max() < np.radians(90) and low.failure  # stopped, with a reason
    assert low.load_P.max() > 0          # loaded states: the paper's procedure
    high = run_march(20.0, 20.0, opts)  # rolling from s = 2 up: no load
    assert high.failure is None and np.all(high.load_P == 0)
    assert high.options["growth"] == "auto"


def test_roll_angle_lands_ahead_of_the_contact_line_past_the_equator():
    # phi = 97 deg, the free surface leaving horizontally (s = 100): the
    # root nearer to zero (-89 deg) would fold the segment back through the
    # gel onto the bonded part; the roll must land it at a larger polar angle.
    from contactst.solver.contact import polar_angle
    for phi_deg in (30.0, 97.0, 140.0):
        phi = np.radians(phi_deg)
        b = np.array([np.sin(phi), -np.cos(phi)])
        for v in (np.array([0.2, 0.0]), np.array([0.1, -0.05]), np.array([0.05, 0.05])):
            alpha = roll_angle(b, v)
            c, s = np.cos(alpha), np.sin(alpha)
            landed = b + np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])
            assert abs(np.hypot(*landed) - 1) < 1e-12
            assert polar_angle(landed) > phi


@pytest.mark.parametrize("growth, s, phi_max", [("rolling", 10.0, 170.0), ("loading", 1.0, 100.0)])
def test_a_march_says_how_wide_the_wedge_was_where_it_stopped(growth, s, phi_max):
    """The stop message gives the gel's wedge at the contact line at the last
    size (contact.wedge_angle), which tells a wedge that has closed from a
    fold while it is still open (here, on a coarse mesh, open)."""
    import re
    r = run_march(s, phi_max, SolverOptions(growth=growth, **COARSE))
    assert r.failure
    found = re.search(r"phi = ([\d.]+) deg\) the gel's wedge at the contact line was (-?\d+) deg",
                      r.failure)
    assert found, r.failure
    assert float(found.group(1)) == pytest.approx(np.degrees(r.phi[-1]), abs=0.05)
    # the angle of the last size, from its stored profile (the first free
    # node found by its gap, not by the march's own count)
    from contactst.solver.contact import sphere_centre, wedge_angle
    points = np.column_stack([r.profiles_r[-1], r.profiles_z[-1]])
    points = points[np.isfinite(points[:, 0])]
    gap = np.hypot(*(points - sphere_centre(r.d_raw[-1])).T) - 1.0
    theta = wedge_angle(points, r.d_raw[-1], int(np.argmax(gap > 1e-7)))
    assert int(found.group(2)) == round(theta)
    assert 0 < theta < 90
