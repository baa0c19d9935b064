"""The query against the shipped table: accuracy on held-out FE solves, the
closed-form limits, the round trip, and every kind of bad input and limit.

Oracles: FE marches the interpolant never saw (the table's /holdout group:
s between the grid's, contact sizes between the table's), JKR at s = 0 and
the liquid limit at the largest s (theory), and the table's own rows for the
round trip (which checks the inversion, not the physics)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from contactst.cli.main import app
from contactst._query.answer import answer
from contactst._query.cache import load_interpolant
from contactst._query.interpolant import INSIDE, Interpolant, build_grid
from contactst._query.table import read_marches, shipped_table
from contactst.solver.march import AUTO_ROLLING_FROM_S
from contactst.theory import jkr_contact_radius, jkr_depth_from_w, liquid_contact_radius

runner = CliRunner()


@pytest.fixture(scope="module")
def table():
    path = shipped_table()
    assert path.is_file(), f"the shipped table {path} is missing (make table)"
    return path


@pytest.fixture(scope="module")
def interp(table, tmp_path_factory) -> Interpolant:
    return Interpolant(build_grid(read_marches(table)))


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path / "cache"))


def test_round_trip_returns_the_table_rows(table, interp):
    m = read_marches(table)
    d, a, code, _ = interp.evaluate(m.W_over_muR, m.s)
    assert np.all(code == INSIDE)
    assert np.max(np.abs(d / m.d_over_R - 1)) < 1e-3
    assert np.max(np.abs(a / m.a_over_R - 1)) < 1e-3


def test_held_out_fe_solves_within_one_percent(table, interp):
    held = read_marches(table, "holdout")
    d, a, code, _ = interp.evaluate(held.W_over_muR, held.s)
    inside = code == INSIDE
    # the held-out marches lie between the table's in s and contact size;
    # the few rows past a neighbouring march's largest contact are outside
    assert inside.sum() >= 20 and len(np.unique(held.s[inside])) >= 5
    # Across the seam of growth 'auto' (a held-out march between a loading
    # and a rolling march) the two procedures' own difference adds to the
    # interpolation error: on the same mesh at s = 1 they differ by up to
    # 1.9% in W near the equator (README, The model), so 2% there; 1%
    # everywhere else.
    t = interp.grid.march_s
    j = np.clip(np.searchsorted(t, held.s, side="right") - 1, 0, t.size - 2)
    seam = (t[j] < AUTO_ROLLING_FROM_S) & (t[j + 1] >= AUTO_ROLLING_FROM_S)
    assert seam.any() and (~seam & inside).sum() > 5 * (seam & inside).sum()
    for part, tol in ((~seam, 0.01), (seam, 0.02)):
        k = inside & part
        err_d = np.abs(d[k] / held.d_over_R[k] - 1)
        err_a = np.abs(a[k] / held.a_over_R[k] - 1)
        assert err_d.max() < tol, (err_d.max(), held.s[k][err_d.argmax()])
        assert err_a.max() < tol, (err_a.max(), held.s[k][err_a.argmax()])


def test_table_rows_past_liquid_engulfment_are_answered(table, interp):
    """At small s elasticity carries part of the adhesion energy, so the FE
    has equilibria with W/sigma >= 2 (where a liquid would engulf the
    sphere); inside the table those are answered, not refused."""
    m = read_marches(table)
    rows = (m.s > 0) & (m.W_over_muR / np.where(m.s > 0, m.s, 1) >= 2.0)
    assert rows.sum() >= 5
    mu, R = 1e3, 1e-5
    res = answer(m.W_over_muR[rows] * mu * R, m.s[rows] * mu * R, mu, R, interp)
    assert all(e is None for e in res["error"])
    np.testing.assert_allclose(res["d_over_R"], m.d_over_R[rows], rtol=1e-3)


def test_contact_angle_of_held_out_solves(table, interp):
    """phi (the index that stays monotonic past the equator) against the
    held-out FE marches, and against a = R sin phi on the sphere."""
    held = read_marches(table, "holdout")
    d, a, code, _ = interp.evaluate(held.W_over_muR, held.s)
    inside = code == INSIDE
    phi = interp.contact_angle(held.W_over_muR[inside], held.s[inside], d[inside])
    err = np.abs(phi / held.phi_deg[inside] - 1)
    assert err.max() < 0.01, (err.max(), held.s[inside][err.argmax()])
    np.testing.assert_allclose(np.sin(np.radians(phi)), a[inside], rtol=0.01)


def test_s0_small_contacts_agree_with_jkr(interp):
    # between the table's rows (W/(mu R) spaced by q^3 there); a/R <= 0.2,
    # where the FE is within 1% of JKR in W (README, verification)
    W = np.geomspace(1e-5, 1.2e-3, 23)
    d, a, code, _ = interp.evaluate(W, np.zeros_like(W))
    assert np.all(code == INSIDE)
    np.testing.assert_allclose(a, jkr_contact_radius(W), rtol=0.005)
    np.testing.assert_allclose(d, jkr_depth_from_w(W), rtol=0.02)


def test_largest_s_approaches_the_liquid_limit(interp):
    s = interp.s_max
    assert s >= 50
    # W/sigma from 0.1 to past the equator (1: the equator in the liquid;
    # the shipped table's s = 100 march stops at 1.65, contact line 128 deg)
    Y = np.linspace(0.1, 1.65, 32)
    d, a, code, _ = interp.evaluate(Y * s, np.full_like(Y, s))
    assert np.all(code == INSIDE)
    np.testing.assert_allclose(d, Y, rtol=0.04)
    np.testing.assert_allclose(a, liquid_contact_radius(Y), rtol=0.04)


def test_sigma_zero_works_and_E_is_3_mu(table):
    kw = dict(W=1e-3, sigma=0.0, R=1e-5)
    interp = load_interpolant(table)
    r_mu = answer(kw["W"], 0.0, 1e5, kw["R"], interp)
    assert r_mu["error"][()] is None and np.isinf(r_mu["W_over_sigma"])
    out = runner.invoke(app, ["query", "-W", "1e-3", "--sigma", "0", "-E", "3e5", "-R", "1e-5", "--json"])
    assert out.exit_code == 0, out.output
    row = json.loads(out.output)
    assert set(row) >= {"d", "a", "d_over_R", "a_over_R", "W_over_muR", "W_over_sigma", "s", "regime"}
    assert row["W_over_sigma"] is None and row["s"] == 0 and row["regime"] == "elasticity-dominated"
    assert row["d"] == pytest.approx(float(r_mu["d"]), rel=1e-12)
    assert row["d"] == pytest.approx(row["d_over_R"] * 1e-5, rel=1e-12)


def test_human_output_has_units():
    out = runner.invoke(app, ["query", "-W", "0.05", "--sigma", "0.04", "-E", "85e3", "-R", "10e-6"])
    assert out.exit_code == 0, out.output
    assert " m " in out.output and "d/R =" in out.output and "regime:" in out.output
    assert "N/m" in out.output and "Pa" in out.output


FIELD_OPTS = {"W": "-W", "sigma": "--sigma", "mu": "--mu", "R": "-R"}
GOOD = {"W": "0.05", "sigma": "0.04", "mu": "3e4", "R": "1e-5"}


BAD_INPUTS = [(f, v) for f in FIELD_OPTS for v in ("nan", "-1", "0", "abc", "inf")
              if (f, v) != ("sigma", "0")]  # sigma = 0 is valid


@pytest.mark.parametrize("field, value", BAD_INPUTS)
def test_bad_input_names_the_field(field, value):
    args = ["query"]
    for f, opt in FIELD_OPTS.items():
        args += [opt, value if f == field else GOOD[f]]
    out = runner.invoke(app, args)
    assert out.exit_code == 2, out.output
    names = {"W": "work of adhesion", "sigma": "surface tension", "mu": "shear modulus", "R": "radius"}
    assert names[field] in out.output.lower() or FIELD_OPTS[field] in out.output


def test_missing_or_conflicting_moduli():
    out = runner.invoke(app, ["query", "-W", "0.05", "--sigma", "0.04", "-R", "1e-5"])
    assert out.exit_code == 2 and "--shear-modulus or --youngs-modulus" in out.output
    out = runner.invoke(app, ["query", "-W", "0.05", "--sigma", "0.04", "-R", "1e-5", "--mu", "1e3", "-E", "3e3"])
    assert out.exit_code == 2 and "not both" in out.output


def test_limits_are_named_with_the_nearest_valid_value(interp):
    s_max = interp.s_max
    # s beyond the table: sigma/(mu R) = 2 s_max
    out = runner.invoke(app, ["query", "-W", "1e-3", "--sigma", str(2 * s_max * 1e3 * 1e-5),
                              "--mu", "1e3", "-R", "1e-5"])
    assert out.exit_code == 1 and "largest s" in out.output and "largest valid sigma" in out.output
    # a contact beyond the largest computed (W/(mu R) = 100 at s = 1)
    out = runner.invoke(app, ["query", "-W", "1.0", "--sigma", "0.01", "--mu", "1e3", "-R", "1e-5"])
    assert out.exit_code == 1 and "beyond the largest computed" in out.output
    assert "nearest valid W" in out.output
    # a contact smaller than the smallest computed
    out = runner.invoke(app, ["query", "-W", "1e-12", "--sigma", "0.0", "--mu", "1e3", "-R", "1e-5"])
    assert out.exit_code == 1 and "smaller than the smallest computed" in out.output
    # --extrapolate answers from eqs 12-13 and says so
    out = runner.invoke(app, ["query", "-W", "1e-12", "--sigma", "0.0", "--mu", "1e3", "-R", "1e-5",
                              "--json", "--extrapolate"])
    row = json.loads(out.output)
    assert out.exit_code == 0 and "extrapolated" in row["source"] and row["d"] > 0
    # W/sigma >= 2: a liquid engulfs the sphere, no equilibrium, even extrapolated
    out = runner.invoke(app, ["query", "-W", "0.1", "--sigma", "0.04", "--mu", "10", "-R", "1e-5",
                              "--extrapolate"])
    assert out.exit_code == 1 and "no equilibrium" in out.output


def test_batch_keeps_order_and_flags_bad_rows(tmp_path, interp):
    import csv
    import io

    csv_in = ("R,E,W,sigma\n"
              "1e-5,3e3,0.03,0.04\n"
              "2e-5,85e3,0.02,0.04\n"
              "3e-5,abc,0.05,0.04\n"
              "1e-5,3e3,0.05,-0.04\n"
              "1e-5,3e3,0.05,0,extra\n")
    out = runner.invoke(app, ["query", "--batch", "-"], input=csv_in)
    assert out.exit_code == 1 and "3 of 5 rows failed" in out.stderr
    body = list(csv.DictReader(io.StringIO(out.stdout)))
    assert list(body[0])[:4] == ["R", "E", "W", "sigma"] and {"d", "a", "error"} <= set(body[0])
    assert [b["R"] for b in body] == ["1e-5", "2e-5", "3e-5", "1e-5", "1e-5"]
    assert body[0]["error"] == "" and float(body[0]["d"]) > 0 and float(body[0]["a"]) > 0
    assert "E" in body[2]["error"] and "not a number" in body[2]["error"]
    assert "surface tension" in body[3]["error"]
    assert "5 cells, the header 4" in body[4]["error"]
    for b in body[2:]:
        assert b["d"] == "" and b["a"] == ""
    single = runner.invoke(app, ["query", "-W", "0.02", "--sigma", "0.04", "-E", "85e3", "-R", "2e-5", "--json"])
    assert float(body[1]["d"]) == pytest.approx(json.loads(single.output)["d"], rel=1e-7)
    # JSON lines to a file
    src = tmp_path / "in.csv"
    src.write_text(csv_in)
    dst = tmp_path / "out.jsonl"
    out = runner.invoke(app, ["query", "--batch", str(src), "--format", "jsonl", "-o", str(dst)])
    assert out.exit_code == 1
    rows = [json.loads(x) for x in dst.read_text().splitlines()]
    assert len(rows) == 5 and rows[1]["error"] is None and rows[2]["error"] and rows[2]["d"] is None
    # an unwritable output is a clean error
    out = runner.invoke(app, ["query", "--batch", str(src), "-o", str(tmp_path / "no" / "x.csv")])
    assert out.exit_code == 2 and "cannot write" in out.output


def test_batch_fed_its_own_answers_returns_fresh_ones():
    import csv
    import io

    first = runner.invoke(app, ["query", "--batch", "-"], input="W,sigma,mu,R\n1e-4,0,1e3,1e-5\n")
    assert first.exit_code == 0, first.output
    stale = first.stdout.replace(first.stdout.splitlines()[1].split(",")[5], "999")  # a -> 999
    again = runner.invoke(app, ["query", "--batch", "-"], input=stale)
    row = next(csv.DictReader(io.StringIO(again.stdout)))
    assert row["input_a"] == "999" and float(row["a"]) < 1
    assert row["a"] == next(csv.DictReader(io.StringIO(first.stdout)))["a"]


def test_batch_header_must_name_the_inputs():
    out = runner.invoke(app, ["query", "--batch", "-"], input="R,W\n1e-5,0.05\n")
    assert out.exit_code == 2 and "sigma" in out.output and "mu or E" in out.output


def test_cache_is_used_and_a_corrupt_cache_is_rebuilt(table, tmp_path, monkeypatch):
    from contactst._query import cache

    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path / "c"))
    first = load_interpolant(table)
    (path,) = list((tmp_path / "c").glob("grid-*.npz"))
    real_build = cache.build_grid

    def must_not_build(*a, **k):
        raise AssertionError("the grid was rebuilt although it is cached")

    monkeypatch.setattr(cache, "build_grid", must_not_build)
    second = load_interpolant(table)  # read from the cache, or this raises
    np.testing.assert_array_equal(first.grid.c_d, second.grid.c_d)
    monkeypatch.setattr(cache, "build_grid", real_build)
    for junk in (b"", b"garbage", path.read_bytes()[:100]):
        path.write_bytes(junk)
        third = load_interpolant(table)
        np.testing.assert_array_equal(first.grid.c_phi, third.grid.c_phi)


def test_theory_flag_sets_the_closed_forms_beside_the_answer():
    out = runner.invoke(app, ["query", "-W", "1e-5", "--sigma", "0", "--mu", "1e3", "-R", "1e-5",
                              "--json", "--theory"])
    assert out.exit_code == 0, out.output
    row = json.loads(out.output)
    th = row["theory"]
    assert th["liquid"] == {"d_over_R": None, "a_over_R": None}  # sigma = 0
    # s = 0: eqs 12-13 are JKR exactly, and the FE answer is close to both
    assert th["eqs 12-13"]["d_over_R"] == pytest.approx(th["JKR"]["d_over_R"], rel=1e-9)
    assert th["JKR"]["a_over_R"] == pytest.approx(row["a_over_R"], rel=0.01)
    human = runner.invoke(app, ["query", "-W", "1e-5", "--sigma", "0", "--mu", "1e3", "-R", "1e-5",
                                "--theory"])
    assert "JKR" in human.output and "%" in human.output
