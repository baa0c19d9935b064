"""Past the equator: a sweep grown at zero load (growth='rolling',
phi_max > 90) stores contacts past the equator, and the query answers
there, d uniquely (a/R has turned over).  Oracle: the liquid limit, d/R =
W/sigma, a/R = sqrt(1 - (W/sigma - 1)^2) and phi = arccos(1 - W/sigma),
which s = 50 to 100 approach to within eq (12)'s residual elastic effect
(2-3%)."""

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from contactst.cli.main import app
from contactst._query.answer import answer
from contactst._query.cache import load_interpolant
from contactst._sweep import grid as sweep_grid
from contactst.solver.options import PHI_MAX_CEILING_DEG
from contactst.theory import liquid_contact_radius


@pytest.fixture(scope="module")
def past_table(tmp_path_factory):
    path = tmp_path_factory.mktemp("past") / "past.h5"
    result = CliRunner().invoke(app, ["sweep", "--preset", "quick", "--s", "50,100", "--growth",
                                      "rolling", "--phi-max", "150", "-o", str(path), "--jobs", "1",
                                      "--quiet"])
    # on this coarse mesh the marches stop past 115 deg, with their reason (exit 1)
    assert result.exit_code in (0, 1), result.output
    return path


def test_the_store_holds_contacts_past_the_equator(past_table):
    with h5py.File(past_table) as f:
        for g in f["marches"].values():
            phi = np.degrees(g["phi"][:])
            assert phi.max() > 115 and np.all(np.diff(phi) > 0)
            a = g["a_over_R"][:]
            assert a[-1] < a.max()  # a/R turned over: phi, not a, indexes the march
            assert g.attrs["status"] == "complete" or g.attrs["failure"]  # else: why it stopped


def test_query_answers_past_the_equator_near_the_liquid_limit(past_table):
    interp = load_interpolant(past_table, use_cache=False)
    mu, R = 1000.0, 30e-6
    sigma = 75 * mu * R  # s = 75, between the table's marches
    for w_over_sigma in (0.8, 1.0, 1.2):
        res = answer(*np.atleast_1d(w_over_sigma * sigma, sigma, mu, R), interp)
        assert res["error"][0] is None, res["error"][0]
        d, a, phi = res["d_over_R"][0], res["a_over_R"][0], res["phi_deg"][0]
        assert abs(d / w_over_sigma - 1) < 0.04
        assert abs(a / liquid_contact_radius(w_over_sigma) - 1) < 0.04
        assert abs(phi - np.degrees(np.arccos(1 - w_over_sigma))) < 3.0
    assert d > 1.0 and phi > 95  # the last one is past the equator


def test_figures_include_the_equator_crossing(past_table, tmp_path):
    from contactst.figures.equator import equator_jump
    from contactst.figures.paper import make_all

    written = make_all(past_table, tmp_path)
    assert tmp_path / "equator.png" in written and (tmp_path / "equator.png").stat().st_size > 10_000
    # the jump estimate: exact for a smooth curve, and it sees a step
    phi = np.linspace(60, 120, 31)
    smooth = 1 + 0.01 * phi + 1e-4 * phi ** 2
    assert abs(equator_jump(phi, smooth)) < 1e-4
    assert abs(equator_jump(phi, smooth * np.where(phi > 90, 1.02, 1.0)) - 0.02) < 1e-3


def test_a_sweep_takes_contact_angles_past_the_equator():
    spec = sweep_grid.preset("quick")
    with pytest.raises(ValueError, match="contact angle"):
        sweep_grid.with_overrides(spec, phi_max=175.0)
    # loading takes phi_max past 90 too (it stops a size or two past it)
    assert sweep_grid.with_overrides(spec, phi_max=120.0).phi_max_deg == 120.0
    ok = sweep_grid.with_overrides(spec, phi_max=120.0, growth="rolling")
    assert ok.phi_max_deg == 120.0 and ok.reach() == "phi = 120 deg"
    assert sweep_grid.SweepSpec.from_json(ok.to_json()) == ok
    # specs without phi_max keep their old JSON (files written before it resume)
    assert "phi_max" not in spec.as_dict()
    # the published marches go on as far as their states stay admissible
    assert sweep_grid.preset("published").phi_max == PHI_MAX_CEILING_DEG


@pytest.mark.parametrize("phi_deg, theta_deg, curvature",
                         [(60.0, 120.0, 0.0), (120.0, 35.0, 2.0), (160.0, 4.0, -1.5)])
def test_the_wedge_angle_of_a_curved_free_surface(phi_deg, theta_deg, curvature):
    """contact.wedge_angle against geometry: a free surface leaving the
    contact line on a circular arc whose tangent there makes theta with the
    sphere's bonded side, measured through the gel.  The bonded side's
    direction is taken from a bonded point just behind the line on the
    sphere, and the three free nodes sit on the arc as a P2 edge's nodes do
    (mid-side, vertex, mid-side), so a wrong tangent or sign shows."""
    from contactst.solver.contact import sphere_centre, wedge_angle
    delta, h = 0.7, 0.04
    centre = sphere_centre(delta)
    on_sphere = lambda p: centre + np.array([np.sin(p), -np.cos(p)])
    phi = np.radians(phi_deg)
    line = on_sphere(phi)
    behind = on_sphere(phi - 1e-6) - line
    behind /= np.hypot(*behind)
    outward = (line - centre) / np.hypot(*(line - centre))
    theta = np.radians(theta_deg)
    d0 = np.cos(theta) * behind + np.sin(theta) * outward   # the arc's tangent at the line
    n0 = np.array([-d0[1], d0[0]])
    if curvature:
        arc = [line + d0 * np.sin(curvature * t) / curvature
               + n0 * (1 - np.cos(curvature * t)) / curvature for t in (h, 2 * h, 3 * h)]
    else:
        arc = [line + d0 * t for t in (h, 2 * h, 3 * h)]
    points = np.vstack([on_sphere(0.0), on_sphere(phi / 2), line, arc])
    assert wedge_angle(points, delta, first_free=3) == pytest.approx(theta_deg, abs=0.2)


def test_the_wedge_at_large_s_is_youngs_angle():
    """The shipped table's march at s = 100: the gel's wedge at the contact
    line is Young's angle of the liquid limit, arccos(W/sigma - 1), within
    1.5 deg wherever that exists (W/sigma from 0.2 to 1.95)."""
    from contactst._query.table import shipped_table
    from contactst.solver.contact import sphere_centre, wedge_angle
    with h5py.File(shipped_table()) as f:
        g = f["marches/015_s=100"]
        ws, delta = g["W_over_sigma"][:], g["d_raw"][:]
        rows = np.nonzero((ws >= 0.2) & (ws <= 1.95))[0]
        assert rows.size >= 20
        for i in rows:
            r, z = g["profiles_r"][i], g["profiles_z"][i]
            points = np.column_stack([r[np.isfinite(r)], z[np.isfinite(r)]])
            gap = np.hypot(*(points - sphere_centre(delta[i])).T) - 1.0
            theta = wedge_angle(points, delta[i], int(np.argmax(gap > 1e-7)))
            assert abs(theta - np.degrees(np.arccos(ws[i] - 1.0))) < 1.5, (i, theta, ws[i])
