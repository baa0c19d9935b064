"""The query against the shipped table: accuracy on held-out FE solves, the
closed-form limits, the round trip, and every kind of bad input and limit.

Oracles: FE marches the interpolant never saw (the table's /holdout group:
s between the grid's, contact sizes between the table's), JKR at s = 0 and
the liquid limit at the largest s (theory), and the table's own rows for the
round trip (which checks the inversion, not the physics)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from contactst.cli.main import app
from contactst._query.answer import answer
from contactst._query.cache import load_interpolant
from contactst._query.holdout import across_seam, held_out
from contactst._query.interpolant import ABOVE, BELOW, INSIDE, Interpolant, build_grid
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


# Just below the growth seam's s the query reads the loading side; this close,
# the reach there (linear in s from the march below) is the seam march's own.
JUST_BELOW = 1 - 1e-12


def query_s(m, interp) -> np.ndarray:
    """Each table row's s as the query is asked it: the loading march at the
    growth seam's s just below that s."""
    return np.where((m.branch == BELOW) & (m.s >= interp.seam_s), m.s * JUST_BELOW, m.s)


def test_round_trip_returns_the_table_rows(table, interp):
    """The spline is exact at the rows; what is left is the grid's reading:
    d to 0.1%, the contact line's angle to 0.15 deg (past the equator a =
    R sin phi falls steeply, its relative error cot phi times the angle's;
    below the equator a to 0.1%)."""
    m = read_marches(table)
    s = query_s(m, interp)
    d, a, code, _ = interp.evaluate(m.W_over_muR, s)
    assert np.all(code == INSIDE)
    assert np.max(np.abs(d / m.d_over_R - 1)) < 1e-3
    assert np.max(np.abs(interp.contact_angle(m.W_over_muR, s, d) - m.phi_deg)) < 0.15
    below = m.phi_deg <= 90.0
    assert np.max(np.abs(a / m.a_over_R - 1)[below]) < 1e-3


def test_the_spline_map_follows_the_layers_s():
    """Marches all at large s get the sheared map, whatever the table's
    seam (a rolling sweep from s = 10 up has none); LARGE_S is where growth
    'auto' rolls."""
    from contactst._query.interpolant import LARGE_S, spline_map
    from contactst.solver.options import AUTO_ROLLING_FROM_S

    assert LARGE_S == AUTO_ROLLING_FROM_S
    assert spline_map(np.array([10.0, 20.0, 100.0])) == "large s"
    assert spline_map(np.array([2.0, 5.0])) == "large s"
    assert spline_map(np.array([0.0, 1.0, 10.0])) == "small s"


def test_held_out_fe_solves_within_one_percent(table, interp):
    h = held_out(table, interp)
    held, inside, seam = h.rows, h.inside, h.across_seam
    # the held-out marches lie between the table's in s and contact size;
    # the few rows past a neighbouring march's largest contact are outside
    assert inside.sum() >= 20 and len(np.unique(held.s[inside])) >= 5
    # Across the seam of growth 'auto' too (a held-out march between a
    # loading and a rolling march): the table has both procedures at the
    # seam's s and reads each side from its own (interpolant, the growth seam).
    assert seam.any() and (~seam & inside).sum() > 5 * (seam & inside).sum()
    for part, tol in ((~seam, 0.01), (seam, 0.005)):
        k = inside & part
        assert h.err_d[k].max() < tol, (h.err_d[k].max(), held.s[k][h.err_d[k].argmax()])
        assert h.err_a[k].max() < tol, (h.err_a[k].max(), held.s[k][h.err_a[k].argmax()])


def test_across_seam_is_between_a_march_below_it_and_one_at_or_above_it():
    march_s = np.array([0.0, 1.0, 1.5, 2.0, 3.0])
    s = np.array([0.5, 1.2, 1.75, 2.0, 2.5, 3.0])
    np.testing.assert_array_equal(across_seam(march_s, s, seam_s=2.0),
                                  [False, False, True, False, False, False])


def test_each_side_of_the_growth_seam_reads_its_own_march(table, interp):
    """At the seam's s the table holds the loading march (/seam) and the
    rolling one (/marches).  A thin-plate spline passes through its rows, so
    just below the seam the query returns the loading march's states and at
    the seam the rolling one's, to the grid's bilinear error (1.4e-4 in d at
    the table's rows); and the two differ by more than that near the equator,
    where no-slip contact remembers how it was made."""
    seam_s = interp.seam_s
    assert seam_s == AUTO_ROLLING_FROM_S
    m = read_marches(table)
    for branch, s_query in ((BELOW, seam_s * JUST_BELOW), (ABOVE, seam_s)):
        rows = (m.s == seam_s) & (m.branch == branch) & (m.a_over_R > 0.02)
        assert rows.sum() >= 60
        d, a, code, _ = interp.evaluate(m.W_over_muR[rows], s_query)
        assert np.all(code == INSIDE)
        np.testing.assert_allclose(d, m.d_over_R[rows], rtol=1e-3)
        np.testing.assert_allclose(a, m.a_over_R[rows], rtol=2e-3)
    # (the rolling side reaches the equator and a size past it only)
    near_equator = (m.s == seam_s) & (m.branch == BELOW) & (m.phi_deg > 70) & (m.phi_deg < 95)
    below = interp.evaluate(m.W_over_muR[near_equator], seam_s * JUST_BELOW)[0]
    above = interp.evaluate(m.W_over_muR[near_equator], seam_s)[0]
    assert np.max(np.abs(above / below - 1)) > 5e-3


def test_the_seam_side_of_a_query_is_its_s(table, interp):
    """Where a query reads the table's reach and nearest march: below the
    seam the loading marches' (at the seam's s, /seam's), from it up the
    rolling ones'; the two marches at the seam's s end apart (by degrees,
    so the checks to 1e-6 below tell the branches apart)."""
    seam_s = interp.seam_s
    m = read_marches(table)
    ends = [m.phi_deg[(m.s == seam_s) & (m.branch == b)].max() for b in (BELOW, ABOVE)]
    assert abs(ends[0] - ends[1]) > 1.0
    below, above = interp.phi_limit(np.array([seam_s * JUST_BELOW, seam_s]))
    assert [below, above] == pytest.approx(ends, rel=1e-6)
    assert interp.nearest_march(seam_s * 0.99)["phi_hi"] == pytest.approx(below)
    assert interp.nearest_march(seam_s * 1.01)["phi_hi"] == pytest.approx(above)
    with pytest.raises(ValueError, match="growth seam"):
        interp.layer_weights(np.nan)


def test_table_rows_past_liquid_engulfment_are_answered(table, interp):
    """At small s elasticity carries part of the adhesion energy, so the FE
    has equilibria with W/sigma >= 2 (where a liquid would engulf the
    sphere); inside the table those are answered, not refused."""
    m = read_marches(table)
    rows = (m.s > 0) & (m.W_over_muR / np.where(m.s > 0, m.s, 1) >= 2.0)
    assert rows.sum() >= 5
    mu, R = 1e3, 1e-5
    s = query_s(m, interp)
    res = answer(m.W_over_muR[rows] * mu * R, s[rows] * mu * R, mu, R, interp)
    assert all(e is None for e in res["error"])
    np.testing.assert_allclose(res["d_over_R"], m.d_over_R[rows], rtol=1e-3)


def test_contact_angle_of_held_out_solves(table, interp):
    """phi (the index that stays monotonic past the equator) against the
    held-out FE marches, and against a = R sin phi on the sphere."""
    held = read_marches(table, "holdout")
    d, a, code, _ = interp.evaluate(held.W_over_muR, held.s)
    inside = code == INSIDE
    phi = interp.contact_angle(held.W_over_muR[inside], held.s[inside], d[inside])
    # within 1%, and near the equator (60-100 deg) within 2.5 deg: there
    # a = R sin phi barely moves with phi, the rows are 8-15 deg apart, and
    # the largest loading contacts at 0.3 < s < 1 (the held-out s = 0.5:
    # 74 and 82 deg) are answered within 0.7% in a and d but 1.3 and 2.3 deg
    # in phi (before the loading marches passed the equator, 0.8 deg)
    ref = held.phi_deg[inside]
    near = (ref > 60) & (ref < 100)
    err = np.abs(phi - ref) / np.where(near, np.maximum(0.01 * ref, 2.5), 0.01 * ref)
    assert err.max() < 1, (err.max(), held.s[inside][err.argmax()])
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
    # s = 400, W/sigma = 2.5: close to the liquid, eq (12) sinks the sphere
    # past its diameter (d/R = 2.49): engulfed, no equilibrium, even extrapolated
    out = runner.invoke(app, ["query", "-W", "0.1", "--sigma", "0.04", "--mu", "10", "-R", "1e-5",
                              "--extrapolate"])
    assert out.exit_code == 1 and "no equilibrium" in out.output and "engulf" in out.output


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


def test_cache_is_used_and_a_corrupt_cache_is_rebuilt(table, interp, tmp_path, monkeypatch):
    """A table without a grid file beside it: the grid is built once, then
    read from the cache; an unreadable cache file is rebuilt.  (The build
    itself stands in with the fixture's grid: the test is about the cache.)"""
    import shutil

    from contactst._query import cache

    builds = []

    def build(marches):
        builds.append(len(marches))
        return interp.grid

    monkeypatch.setattr(cache, "build_grid", build)
    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path / "c"))
    table = Path(shutil.copy(table, tmp_path / "copy.h5"))  # no grid file beside it
    first = load_interpolant(table)
    (path,) = list((tmp_path / "c").glob("grid-*.npz"))
    second = load_interpolant(table)  # read from the cache
    assert len(builds) == 1
    np.testing.assert_array_equal(first.grid.c_d, second.grid.c_d)
    for n, junk in enumerate((b"", b"garbage", path.read_bytes()[:100]), start=2):
        path.write_bytes(junk)
        third = load_interpolant(table)
        assert len(builds) == n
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


# ---------------------------------------------------------------- extrapolation and engulfment

def eq12_root(w, s):
    """Eq (12), (16/sqrt 3) d^(3/2) + 2 pi s d - 2 pi w = 0, solved for d/R
    by bracketing (independently of contactst.theory's Newton iteration)."""
    from scipy.optimize import brentq

    f = lambda d: 16 / np.sqrt(3) * d ** 1.5 + 2 * np.pi * s * d - 2 * np.pi * w  # noqa: E731
    return brentq(f, 0.0, max(w / s if s > 0 else np.inf, 1.0) * 10, xtol=1e-14, rtol=1e-13)


def test_extrapolation_where_elasticity_holds_the_sphere_answers_with_eq12():
    """s = 0.1, W/(mu R) = 1 (W/sigma = 10, past the table's largest
    contact there): a liquid would engulf the sphere, but elasticity holds
    it, and eq (12) has its root at d/R = 0.74, well short of 2."""
    from contactst._query import query

    r = query(W=1.0, sigma=0.1, mu=1.0, R=1.0, extrapolate=True)
    assert r.valid and r.extrapolated and "eqs (12)-(13)" in r.source
    assert r.W_over_sigma == pytest.approx(10.0)
    assert r.d_over_R == pytest.approx(eq12_root(1.0, 0.1), rel=1e-10)
    assert 0 < r.a_over_R < 1 and r.d == pytest.approx(r.d_over_R * 1.0)
    out = runner.invoke(app, ["query", "-W", "1", "--sigma", "0.1", "--mu", "1", "-R", "1",
                              "--extrapolate", "--json"])
    assert out.exit_code == 0, out.output
    row = json.loads(out.output)
    assert "extrapolated" in row["source"] and row["d_over_R"] == pytest.approx(r.d_over_R)
    # without --extrapolate it is past the table's largest contact at s = 0.1
    out = runner.invoke(app, ["query", "-W", "1", "--sigma", "0.1", "--mu", "1", "-R", "1"])
    assert out.exit_code == 1 and "beyond the largest computed" in out.output


def test_engulfment_bound_is_youngs_in_the_liquid_limit():
    """Far into the liquid regime (s = 1e5) eq (12) is the liquid limit,
    d/R = W/sigma, and the engulfment refusal falls at Young's bound
    W/sigma = 2: answered at 1.98, refused at 2.02."""
    from contactst._query import OutsideTableError, query

    s = 1e5
    r = query(W=np.array([1.98, 2.02]) * s, sigma=s, mu=1.0, R=1.0, extrapolate=True,
              outside="mask")
    assert r.valid.tolist() == [True, False]
    assert r.d_over_R[0] == pytest.approx(1.98, rel=1e-3)  # liquid: d/R = W/sigma
    assert "engulf" in r.reason[1] and " m " in r.reason[1]
    with pytest.raises(OutsideTableError, match="engulf"):
        query(W=2.02 * s, sigma=s, mu=1.0, R=1.0, extrapolate=True)


# ---------------------------------------------------------------- the human output's lines

def test_human_error_stands_on_its_own_line():
    """No answer: the inputs and then 'error: ...' on a line of its own, all
    on stderr (stdout carries answers only), so that however the two
    streams are joined (the test runner, 2>&1, or stdout stripped of its
    last newline and stderr appended) the error never runs into a line."""
    args = ["query", "-W", "1.0", "--sigma", "0.01", "--mu", "1e3", "-R", "1e-5"]
    out = runner.invoke(app, args)
    assert out.exit_code == 1 and out.stdout == ""
    lines = out.stderr.splitlines()
    assert lines[0].startswith("inputs: W = 1 N/m")
    assert lines[1].startswith("dimensionless:") and lines[1].endswith("W/sigma = 100")
    assert lines[2].startswith("error: W/(mu R) = 100: contact beyond the largest computed")
    merged = subprocess.run([sys.executable, "-m", "contactst.cli.main"] + args,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert merged.returncode == 1
    assert merged.stdout.splitlines()[1:3] == lines[1:3]
    apart = subprocess.run([sys.executable, "-m", "contactst.cli.main"] + args,
                           capture_output=True, text=True)
    assert (apart.stdout.rstrip() + apart.stderr).splitlines()[1:3] == lines[1:3]


# ---------------------------------------------------------------- the Python API

def test_api_answers_like_the_command_line():
    from contactst._query import query

    r = query(W=0.05, sigma=0.04, E=85e3, R=10e-6)
    out = runner.invoke(app, ["query", "-W", "0.05", "--sigma", "0.04", "-E", "85e3", "-R",
                              "10e-6", "--json"])
    row = json.loads(out.output)
    assert r.d == row["d"] and r.a == row["a"] and r.phi == row["phi_deg"]
    assert r.regime == row["regime"] == "transition" and r.source == str(shipped_table())
    assert "d = 2.127e-06 m" in runner.invoke(app, ["query", "-W", "0.05", "--sigma", "0.04",
                                                     "-E", "85e3", "-R", "10e-6"]).output


def test_api_scalars_in_scalars_out_and_arrays_broadcast():
    from contactst._query import QueryResult, query

    r = query(W=1e-3, sigma=0.0, mu=1e5, R=1e-5)
    assert isinstance(r, QueryResult)
    assert all(type(getattr(r, k)) is float for k in ("d", "a", "phi", "s", "W_over_muR"))
    assert type(r.regime) is str and type(r.valid) is bool and type(r.source) is str
    assert r.W_over_sigma == math.inf and r.s == 0 and r.E == pytest.approx(3e5)
    with pytest.raises(AttributeError):  # frozen
        r.d = 1.0
    R = np.array([[3e-6], [10e-6], [30e-6]])
    W = np.array([0.02, 0.05])
    many = query(W=W, sigma=0.04, E=85e3, R=R)
    assert many.d.shape == many.regime.shape == many.valid.shape == (3, 2)
    assert many.W.shape == (3, 2) and np.all(many.valid)
    one = query(W=0.05, sigma=0.04, E=85e3, R=10e-6)
    assert many.d[1, 1] == pytest.approx(one.d, rel=1e-14)  # SIMD may round the last bit
    # E = 3 mu, incompressible
    assert query(W=0.05, sigma=0.04, mu=85e3 / 3, R=10e-6).d == pytest.approx(one.d, rel=1e-14)


def test_api_jkr_limit_at_sigma_zero():
    """s = 0, small contacts: JKR (eq 1-2) within the tolerances of the
    interpolant's own test (0.5% in a, 2% in d)."""
    from contactst._query import query

    mu, R = 1e5, 1e-5
    w = np.geomspace(1e-5, 1e-3, 7)
    r = query(W=w * mu * R, sigma=0.0, mu=mu, R=R)
    np.testing.assert_allclose(r.a / R, jkr_contact_radius(w), rtol=0.005)
    np.testing.assert_allclose(r.d / R, jkr_depth_from_w(w), rtol=0.02)
    assert set(r.regime.tolist()) == {"elasticity-dominated"}


def test_api_outside_raises_or_masks():
    from contactst._query import OutsideTableError, query

    with pytest.raises(OutsideTableError) as exc:
        query(W=1e-3, sigma=2.0, mu=1e3, R=1e-5)  # s = 200 > the table's 100
    assert isinstance(exc.value, ValueError)
    msg = str(exc.value)
    assert "largest s = 100" in msg and "N/m" in msg
    r = query(W=np.array([1e-3, 1.0]), sigma=0.01, mu=1e3, R=1e-5, outside="mask")
    assert r.valid.tolist() == [True, False] and r.valid.dtype == bool
    assert np.isfinite(r.d[0]) and np.isnan(r.d[1]) and np.isnan(r.phi[1])
    assert r.reason[0] == "" and "beyond the largest computed" in r.reason[1]
    assert r.regime[1] == "" and r.reason.dtype.kind == "U"
    with pytest.raises(OutsideTableError, match=r"query 1 \(flat index\) of 2"):
        query(W=np.array([1e-3, 1.0]), sigma=0.01, mu=1e3, R=1e-5)


@pytest.mark.parametrize("kw, message", [
    (dict(W=-1.0, sigma=0.04, mu=1e3, R=1e-5), "work of adhesion W must be > 0 N/m"),
    (dict(W=0.05, sigma=np.array([0.04, -0.1]), mu=1e3, R=1e-5), "surface tension sigma must be >= 0"),
    (dict(W=0.05, sigma=0.04, mu=1e3, R=np.nan), "sphere radius R must be a finite number"),
    (dict(W=0.05, sigma=0.04, E=0.0, R=1e-5), "Young's modulus E must be > 0 Pa"),
    (dict(W=0.05, sigma=0.04, R=1e-5), "one of them"),
    (dict(W=0.05, sigma=0.04, mu=1e3, E=3e3, R=1e-5), "not both"),
    (dict(W="abc", sigma=0.04, mu=1e3, R=1e-5), "must be a number"),
])
def test_api_bad_input_names_the_field(kw, message):
    from contactst._query import OutsideTableError, query

    with pytest.raises(ValueError, match=message) as exc:
        query(**kw)
    assert not isinstance(exc.value, OutsideTableError)
    with pytest.raises(ValueError, match="outside must be"):
        query(W=0.05, sigma=0.04, mu=1e3, R=1e-5, outside="ignore")


def test_table_exposes_its_marches_and_provenance(table):
    from contactst._query import Table

    t = Table()
    assert t.path == table and Table(table).path == table
    m = read_marches(table)
    np.testing.assert_array_equal(t.s, np.unique(m.s))
    assert len(t.marches) == t.s.size
    assert sum(len(x) for x in t.marches + t.seam) >= len(m)
    assert [x.s for x in t.seam] == [2.0]
    assert json.loads(t.seam[0].attrs["solver_options"])["growth"] == "loading"
    # below the seam every march is grown under load through the equator
    below = [m for m in t.marches if m.s < 2.0] + list(t.seam)
    assert len(below) >= 7 and all(m.phi[-1] > 90.0 for m in below)
    first = t.marches[0]
    assert first.s == 0.0 and first.phi.shape == first.d_over_R.shape == first.W_over_muR.shape
    assert first.status in ("complete", "partial") and "solver_options" in first.attrs
    assert len(t.holdout) >= 5
    assert t.provenance["format"] == "contactst-sweep" and "git_commit" in t.provenance
    assert t.query(W=0.05, sigma=0.04, E=85e3, R=10e-6).d == pytest.approx(2.127e-6, rel=1e-3)
    with pytest.raises(ValueError, match="does not exist"):
        Table("no-such-table.h5")


# ---------------------------------------------------------------- the shipped grid file

def test_shipped_grid_file_is_current_and_read_without_building(table, interp, monkeypatch,
                                                                tmp_path):
    """The grid file beside the shipped table matches the table and the code
    (else: make query-grid), holds what a build from the table gives, and is
    what the first query after an install reads: nothing is built."""
    from contactst._query import cache

    key = cache.grid_key(table)
    shipped = cache.read_grid(cache.grid_file(table), key)
    assert shipped is not None, "data/contactst-table.grid.npz is stale or missing: make query-grid"
    for k in shipped.__dataclass_fields__:
        # to round-off of the array's scale: the build's last digits follow
        # the numpy/scipy release (8e-13 of entries of order 1 seen between
        # two) and, it seems, the BLAS kernels the CPU selects (the RBF solve
        # is ill-conditioned).  An array stored in single precision may then
        # differ in its last bit wherever the build's value sits near a
        # rounding boundary (a tenth of the corrections' entries, seen
        # between two installs of the same releases).
        ref = np.asarray(getattr(shipped, k))
        if ref.dtype.kind in "US":  # the further parameter's name
            assert str(getattr(interp.grid, k)) == str(ref), k
            continue
        scale = np.max(np.abs(ref[np.isfinite(ref)])) if np.isfinite(ref).any() else 0.0
        last_bit = 2 * np.finfo(ref.dtype).eps if ref.dtype.kind == "f" else 0.0
        np.testing.assert_allclose(getattr(interp.grid, k), ref, rtol=1e-12,
                                   atol=max(1e-10, last_bit) * scale, err_msg=k)

    def must_not_build(*a, **k):
        raise AssertionError("the grid was built although the table's grid file matches")

    monkeypatch.setattr(cache, "build_grid", must_not_build)
    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path / "empty"))
    load_interpolant(table)
    assert not (tmp_path / "empty").exists()


def test_grid_file_bytes_depend_only_on_the_grid(interp, tmp_path):
    from contactst._query import cache

    a, b = tmp_path / "a.npz", tmp_path / "b.npz"
    cache.write_grid(a, interp.grid, "key")
    cache.write_grid(b, interp.grid, "key")
    assert a.read_bytes() == b.read_bytes()
    assert cache.read_grid(a, "other key") is None and cache.read_grid(a, "key") is not None


def test_a_small_bead_on_a_stiff_gel_with_strong_adhesion_is_answered_from_the_table(table):
    """R = 10 um, W = 30 mN/m, sigma = 10 mN/m, E = 30 kPa: s = 0.1, W/(mu R)
    = 0.3, a contact of a/R ~ 0.85, beyond where the contact edge's cell
    folds.  Answered from the table (not extrapolated), and on the s = 0.1
    march's own contact at that W."""
    from contactst._query import query
    from scipy.interpolate import PchipInterpolator

    r = query(W=0.03, sigma=0.01, E=30e3, R=10e-6)
    assert r.valid and not r.extrapolated and r.s == pytest.approx(0.1)
    m = read_marches(table)
    k = m.s == 0.1
    for got, col in ((r.a_over_R, m.a_over_R), (r.d_over_R, m.d_over_R)):
        assert got == pytest.approx(float(PchipInterpolator(m.W_over_muR[k], col[k])(0.3)),
                                    rel=2e-3)
