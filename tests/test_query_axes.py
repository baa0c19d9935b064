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
from contactst._query.holdout import held_out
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
    h = held_out(table.path, table.interpolant)
    assert table.interpolant.axis == axis
    return h.rows, h.inside, h.across_seam, h.err_d, h.err_a


def test_held_out_marches_within_one_percent(axis_table):
    """Every held-out contact the query answers away from the growth seam:
    a within 1%; d within 1%, and 1.1% on the thinnest layers where a
    held-out march nears the reach of the loading side (s = 0.5, h/R = 1.5,
    50-55 deg: the loading march at the seam's s on h/R = 1 stops at
    a/R = 0.64, so the spline of that layer near s = 1 rests on fewer
    large contacts)."""
    axis, table = axis_table
    held, inside, seam, err_d, err_a = held_out_errors(axis, table)
    # every held-out march answered over most of its contacts
    assert inside.mean() > 0.95 and len(np.unique(held.s[inside])) == 7
    k = inside & ~seam
    assert err_d[k].max() < (0.011 if axis == "thickness" else 0.01), \
        (err_d[k].max(), held.s[k][err_d[k].argmax()])
    assert err_a[k].max() < 0.01, (err_a[k].max(), held.s[k][err_a[k].argmax()])


def test_held_out_across_the_seam(axis_table):
    """s = 1.5 lies between the last loading march (s = 1) and the first
    rolling one (s = 2).  The tables hold the loading march at s = 2 too
    (/seam), and the query reads s < 2 from the loading side alone, so the
    held-out march there is answered within 1%, as elsewhere."""
    axis, table = axis_table
    assert table.interpolant.seam_s == ROLLING_FROM_S
    held, inside, seam, err_d, err_a = held_out_errors(axis, table)
    k = inside & seam
    assert k.sum() > 100
    assert err_d[k].max() < 0.01 and err_a[k].max() < 0.01


@pytest.mark.parametrize("s", [0.0, 1.0, 10.0])
def test_a_deep_layer_and_an_incompressible_gel_are_the_half_space(axis_table, half_space, s):
    axis, table = axis_table
    X = np.geomspace(1e-4, 0.05 if s == 0 else 3.0, 30)
    given = {"thickness": 100 * R} if axis == "thickness" else {"poisson": 0.5}
    a = table.query(W=X * MU * R, sigma=s * MU * R, mu=MU, R=R, outside="mask", **given)
    b = half_space.query(W=X * MU * R, sigma=s * MU * R, mu=MU, R=R, outside="mask")
    # The half-space table's loading marches pass the equator, these tables'
    # stop before it, and a march's last rows' W depends on the rows after
    # them through the local fit of G (by up to 1.5% at s = 1:
    # benchmarks/query_reach.py, equator_fit): compared below 70 deg there.
    ok = a.valid & b.valid & ((b.phi < 70.0) | (s >= 2.0))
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


def test_arrays_of_thickness_and_nu_broadcast_against_scalars():
    t = Table(shipped_table("thickness"))
    r = t.query(1e-3, 1e-3, R, mu=MU, thickness=[5 * R, 10 * R])
    assert r.d.shape == (2,) and r.d[0] < r.d[1]  # the thinner layer is the stiffer
    p = Table(shipped_table("poisson"))
    r = p.query(1e-3, 1e-3, R, mu=MU, poisson=[0.3, 0.45])
    assert r.d.shape == (2,) and np.all(r.valid)


def test_the_half_spaces_own_values_read_the_half_space(half_space):
    a = contactst.query(W=0.01, sigma=0.01, E=3e3, R=R, thickness=np.inf, poisson=0.5)
    b = half_space.query(W=0.01, sigma=0.01, E=3e3, R=R)
    assert a.d == b.d and a.source == b.source


def test_the_reach_at_a_layers_own_value_is_that_layers():
    """Within round-off of h/R = 2 the reach is h/R = 2's, not the smaller
    of it and its neighbour's."""
    t = Table(shipped_table("thickness")).interpolant
    s = np.array([1.0, 1.0])
    lo, hi = t.limits(s, np.array([2.0, np.nextafter(2.0, 0.0)]))
    assert hi[0] == pytest.approx(hi[1], rel=1e-9)


@pytest.mark.parametrize("h_over_R", [1.5, 10.0])
def test_the_fit_on_held_out_fe_beads_recovers_w_and_sigma(h_over_R):
    """Beads the interpolant never saw: each is a contact of a held-out FE
    march at h/R = 1.5 or 10 (s = 0.5, 1.5, 4, 15), at one W and sigma, so
    its radius is sigma/(mu s) and its layer h/R times that; the fit with
    each bead's h returns W and sigma within the table's held-out error.
    W/sigma = 0.4 keeps every bead inside the table (at 0.5 the one at
    s = 1.5, h/R = 1.5 lies past the loading side's reach there)."""
    from contactst._fit.core import fit_beads
    from contactst._fit.data import Beads
    from contactst._fit.surface import Surface

    table = Table(shipped_table("thickness"))
    held = read_marches(table.path, "holdout")
    W_over_sigma, sigma = 0.4, 1e-2
    rows = []
    for s in (0.5, 1.5, 4.0, 15.0):
        k = (held.s == s) & (held.thickness == h_over_R)
        X = W_over_sigma * s
        lnX = np.log(held.W_over_muR[k])
        assert lnX[0] < np.log(X) < lnX[-1]
        Rb = sigma / (MU * s)
        d = np.exp(np.interp(np.log(X), lnX, np.log(held.d_over_R[k]))) * Rb
        a = np.exp(np.interp(np.log(X), lnX, np.log(held.a_over_R[k]))) * Rb
        rows.append((Rb, d, a))
    Rb, d, a = (np.array(c) for c in zip(*rows))
    n = Rb.size
    beads = Beads(R=Rb, d=d, a=a, d_err=np.full(n, np.nan), a_err=np.full(n, np.nan),
                  mu=np.full(n, MU), gel=np.full(n, "", dtype=object), line=np.arange(n) + 2,
                  h=h_over_R * Rb)
    r = fit_beads(beads, Surface(table.interpolant, source=str(table.path)))
    assert r.n_used == n
    assert r.W == pytest.approx(W_over_sigma * sigma, rel=0.02)
    assert r.sigma == pytest.approx(sigma, rel=0.02)


def test_the_modulus_of_beads_follows_nu_once():
    """An E column turns into mu through the nu given, and loading the same
    beads again with it does not turn it twice."""
    from contactst._fit import load_beads

    cols = {"R": [1e-5, 2e-5, 3e-5], "d": [1e-6, 2e-6, 3e-6], "E": [3e3, 3e3, 3e3]}
    b = load_beads(cols, poisson=0.3)
    np.testing.assert_allclose(b.mu, 3e3 / 2.6)
    again = load_beads(b, poisson=0.3)
    np.testing.assert_allclose(again.mu, 3e3 / 2.6)
    np.testing.assert_allclose(load_beads(cols).mu, 1e3)


def test_beads_outside_the_tables_layers_are_left_out():
    """Beads of 0.7 to 3 R on a film of 2 R: those at h/R < 1 are outside the
    table and named; the others are fitted."""
    table = Table(shipped_table("thickness"))
    radii = R * np.geomspace(0.7, 3.0, 10)
    beads, left = synthetic_beads(table.interpolant, 5e-3, 1e-2, 3e3, radii[radii <= 2 * R],
                                  noise=0.0, thickness=2 * R)
    outside = radii[radii > 2 * R]
    cols = {"R": np.concatenate([beads.R, outside]),
            "d": np.concatenate([beads.d, 0.3 * outside]),
            "a": np.concatenate([beads.a, 0.8 * outside])}
    r = fit(cols, E=3e3, thickness=2 * R)
    assert r.n_used == len(beads) and len(r.excluded) == outside.size
    assert all("h/R" in why for *_, why in r.excluded)
    assert r.W == pytest.approx(5e-3, rel=1e-3)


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
