"""The query and the fit on the shipped tables over a layer's thickness h/R
and over Poisson's ratio nu.

Oracles: the tables' held-out FE marches (at s and h/R or nu the
interpolant never saw, on a mesh shifted by half a ring); the half-space
table, which a deep layer and nu = 1/2 must reproduce; the liquid limit,
where neither the layer (h >> d) nor nu matters; E = 2 mu (1 + nu)."""

import numpy as np
import pytest
from typer.testing import CliRunner

import contactst
from contactst._fit import fit
from contactst._fit.synthetic import synthetic_beads
from contactst._query import Table
from contactst._query.interpolant import INSIDE
from contactst._query.table import read_marches, shipped_table
from contactst.cli.main import app

ROLLING_FROM_S = 2.0  # growth 'auto': loading below, rolling from here
MU, R = 1e3, 1e-5     # Pa, m: the dimensionless inputs are what is tested


@pytest.fixture(scope="module", params=["thickness", "poisson"])
def axis_table(request):
    return request.param, Table(shipped_table(request.param))


@pytest.fixture(scope="module")
def half_space():
    return Table()


def held_out_errors(axis, table):
    held = read_marches(table.path, "holdout")
    d, a, code, _ = table.interpolant.evaluate(held.W_over_muR, held.s, getattr(held, axis))
    inside = code == INSIDE
    s_tab = table.interpolant.grid.march_s
    j = np.clip(np.searchsorted(s_tab, held.s, side="right") - 1, 0, s_tab.size - 2)
    seam = (s_tab[j] < ROLLING_FROM_S) & (s_tab[j + 1] >= ROLLING_FROM_S)
    return held, inside, seam, np.abs(d / held.d_over_R - 1), np.abs(a / held.a_over_R - 1)


def test_held_out_marches_within_one_percent(axis_table):
    axis, table = axis_table
    held, inside, seam, err_d, err_a = held_out_errors(axis, table)
    # every held-out march answered over most of its contacts
    assert inside.mean() > 0.95 and len(np.unique(held.s[inside])) == 7
    k = inside & ~seam
    assert err_d[k].max() < 0.01, (err_d[k].max(), held.s[k][err_d[k].argmax()])
    assert err_a[k].max() < 0.01, (err_a[k].max(), held.s[k][err_a[k].argmax()])


def test_held_out_across_the_seam(axis_table):
    """s = 1.5 lies between the last loading march (s = 1) and the first
    rolling one (s = 2).  On the thinnest layer the loading march at s = 1
    stops at a contact-line angle of 55 deg and the rolling march at s = 2
    reaches 85 deg, so between them the spline of h/R = 1 past 55 deg rests
    on the rolling march alone: the held-out march at h/R = 1.5 is answered
    within 3.5% there (benchmarks/query-axes-result.json), within 1% below
    45 deg.  A growth procedure common to all s would remove the seam."""
    axis, table = axis_table
    held, inside, seam, err_d, err_a = held_out_errors(axis, table)
    k = inside & seam
    assert k.sum() > 100
    assert err_d[k].max() < 0.04 and err_a[k].max() < 0.01
    low = k & (held.phi_deg < 45)
    assert err_d[low].max() < 0.01


@pytest.mark.parametrize("s", [0.0, 1.0, 10.0])
def test_a_deep_layer_and_an_incompressible_gel_are_the_half_space(axis_table, half_space, s):
    axis, table = axis_table
    X = np.geomspace(1e-4, 0.05 if s == 0 else 3.0, 30)
    given = {"thickness": 100 * R} if axis == "thickness" else {"poisson": 0.5}
    a = table.query(W=X * MU * R, sigma=s * MU * R, mu=MU, R=R, outside="mask", **given)
    b = half_space.query(W=X * MU * R, sigma=s * MU * R, mu=MU, R=R, outside="mask")
    ok = a.valid & b.valid
    assert ok.sum() >= 20
    tol = 5e-3 if axis == "thickness" else 2e-3
    np.testing.assert_allclose(a.d[ok], b.d[ok], rtol=tol)
    np.testing.assert_allclose(a.a[ok], b.a[ok], rtol=tol)


def test_the_liquid_limit_ignores_the_layer_and_nu(axis_table, half_space):
    """s = 100: the answer is the liquid's, whatever the layer (h >> d) or
    nu, within 2%."""
    axis, table = axis_table
    s, X = 100.0, np.geomspace(1.0, 60.0, 20)
    ref = half_space.query(W=X * MU * R, sigma=s * MU * R, mu=MU, R=R, outside="mask")
    for value in ((2.0, 5.0, 20.0) if axis == "thickness" else (0.3, 0.4)):
        given = {"thickness": value * R} if axis == "thickness" else {"poisson": value}
        a = table.query(W=X * MU * R, sigma=s * MU * R, mu=MU, R=R, outside="mask", **given)
        ok = a.valid & ref.valid & (ref.d_over_R < 0.5)
        assert ok.sum() >= 10
        np.testing.assert_allclose(a.d[ok], ref.d[ok], rtol=0.02)
        np.testing.assert_allclose(a.a[ok], ref.a[ok], rtol=0.02)


def test_youngs_modulus_turns_into_mu_through_nu():
    E, nu = 3e3, 0.3
    a = contactst.query(W=0.01, sigma=0.01, E=E, R=R, poisson=nu)
    b = contactst.query(W=0.01, sigma=0.01, mu=E / (2 * (1 + nu)), R=R, poisson=nu)
    assert a.d == b.d and a.mu == pytest.approx(E / 2.6) and a.E == pytest.approx(E)
    assert "poisson" in a.source


def test_the_shipped_table_follows_the_inputs():
    r = contactst.query(W=0.01, sigma=0.01, E=3e3, R=R, thickness=2 * R)
    assert "thickness" in r.source and r.thickness == 2 * R
    with pytest.raises(ValueError, match="both"):
        contactst.query(W=0.01, sigma=0.01, E=3e3, R=R, thickness=2 * R, poisson=0.4)
    with pytest.raises(ValueError, match="no thickness"):
        contactst.query(W=0.01, sigma=0.01, E=3e3, R=R, thickness=2 * R, table=shipped_table())
    with pytest.raises(ValueError, match="outside the table's h/R"):
        contactst.query(W=0.01, sigma=0.01, E=3e3, R=R, thickness=0.5 * R)
    with pytest.raises(ValueError, match="does not extrapolate"):
        contactst.query(W=0.01, sigma=0.01, E=3e3, R=R, thickness=2 * R, extrapolate=True)


def test_the_command_line_takes_a_layer_and_nu(tmp_path):
    runner = CliRunner()
    out = runner.invoke(app, ["query", "-W", "0.01", "--sigma", "0.01", "-E", "3e3", "-R", "1e-5",
                              "--thickness", "2e-5"])
    assert out.exit_code == 0, out.output
    assert "h/R = 2" in out.output and "thickness-table" in out.output
    batch = tmp_path / "in.csv"
    batch.write_text("W,sigma,E,R,nu\n0.01,0.01,3e3,1e-5,0.3\n0.01,0.01,3e3,1e-5,0.7\n")
    out = runner.invoke(app, ["query", "--batch", str(batch)])
    assert out.exit_code == 1  # the second row's nu is refused, the first answered
    rows = out.stdout.strip().splitlines()
    assert rows[1].split(",")[-1] == "" and "Poisson's ratio" in rows[2]
    r = contactst.query(W=0.01, sigma=0.01, E=3e3, R=1e-5, poisson=0.3)
    assert f"{r.d:.8g}" in rows[1]


def test_the_fit_on_a_film_recovers_w_and_sigma_when_h_is_given():
    """Beads of 0.7 to 1.4 R on one film of h = 2 R (h/R from 1.4 to 2.9),
    made from the thickness table's FE surface: with h given the fit
    returns W and sigma; read as if on the half-space it does not (the film
    stiffens the gel: W and sigma come out low)."""
    table = Table(shipped_table("thickness"))
    W, sigma, E = 5e-3, 1e-2, 3e3  # W/(mu R) = 0.5, s = 1 at R (mu = 1 kPa)
    radii = R * np.geomspace(0.7, 1.4, 8)
    beads, left = synthetic_beads(table.interpolant, W, sigma, E, radii, noise=0.0,
                                  thickness=2 * R)
    assert left.size == 0
    cols = {"R": beads.R, "d": beads.d, "a": beads.a}
    r = fit(cols, E=E, thickness=2 * R)
    assert r.W == pytest.approx(W, rel=1e-3) and r.sigma == pytest.approx(sigma, rel=1e-3)
    ignored = fit(cols, E=E)
    assert ignored.W < 0.9 * W and ignored.sigma < 0.9 * sigma
    with pytest.raises(ValueError, match="both"):
        fit(cols, E=E, thickness=2 * R, poisson=0.4)
