"""`contactst curve` and contactst.curve: the force curve in SI units, its
pull-off against JKR's 1.5 pi W R on a stiff gel (s ~ 0), from the shipped
table under load and from a march of its own, and bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from contactst.cli.main import app

STIFF = ["-W", "0.02", "--sigma", "0.001", "-E", "1e6", "-R", "1e-3"]  # s = 3e-6


@pytest.fixture(scope="module")
def stiff_json():
    result = CliRunner().invoke(app, ["curve", *STIFF, "--format", "json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def test_pull_off_is_jkrs_on_a_stiff_gel(stiff_json):
    assert stiff_json["pull_off_over_piWR"] == pytest.approx(1.5, rel=0.015)
    W, R = 0.02, 1e-3
    assert stiff_json["pull_off_load_N"] == pytest.approx(-1.5 * np.pi * W * R, rel=0.015)
    # displacement control lets go at a smaller contact and a smaller pull
    assert stiff_json["pull_off_delta_a_m"] < stiff_json["pull_off_load_a_m"]
    assert -stiff_json["pull_off_delta_load_N"] < -stiff_json["pull_off_load_N"]


def test_stability_follows_the_slopes(stiff_json):
    rows = stiff_json["curve"]
    a = np.array([r["a"] for r in rows])
    P = np.array([r["P"] for r in rows])
    stable = np.array([r["stable_under_load"] for r in rows])
    # under load control a state is stable beyond the pull-off contact, not before it
    assert stable[a > 1.05 * stiff_json["pull_off_load_a_m"]].all()
    assert not stable[a < 0.95 * stiff_json["pull_off_load_a_m"]].any()
    assert np.all(np.diff(P[a > stiff_json["pull_off_load_a_m"]]) > 0)


def test_csv_has_a_row_per_state(stiff_json):
    result = CliRunner().invoke(app, ["curve", *STIFF, "--format", "csv"])
    assert result.exit_code == 0
    lines = result.output.strip().splitlines()
    assert lines[0].startswith("a_m,delta_m,P_N")
    assert len(lines) - 1 == len(stiff_json["curve"])


@pytest.mark.parametrize("args, message", [
    (["-W", "-0.01", "--sigma", "0.01", "-E", "1e5", "-R", "1e-5"], "W"),
    (["-W", "0.01", "--sigma", "0.01", "-R", "1e-5"], "modulus"),
])
def test_bad_input_exits_2(args, message):
    result = CliRunner().invoke(app, ["curve", *args])
    assert result.exit_code == 2 and message in result.output


def jkr_contact_under_load(P_dimless, w):
    """JKR's stable contact radius at load P (over mu R^2): the root of P(a) = P
    on the branch past the load-control pull-off."""
    from scipy.optimize import brentq

    from contactst.theory import jkr_load, jkr_pull_off_load

    _, a_c = jkr_pull_off_load(w)
    return brentq(lambda a: jkr_load(a, w) - P_dimless, a_c, 1.0)


@pytest.mark.parametrize("extra, P_N", [(["--load", "0"], 0.0),
                                        (["--density", "2500", "--fluid-density", "1000"],
                                         4 / 3 * np.pi * 1e-9 * 1500 * 9.80665)])
def test_query_under_load_meets_jkr_on_a_stiff_gel(extra, P_N):
    result = CliRunner().invoke(app, ["query", *STIFF, *extra, "--json"])
    assert result.exit_code == 0, result.output
    row = json.loads(result.output)
    assert row["P"] == pytest.approx(P_N, rel=1e-9, abs=1e-15)
    mu, R, W = 1e6 / 3, 1e-3, 0.02
    a_jkr = jkr_contact_under_load(P_N / (mu * R ** 2), W / (mu * R))
    assert row["a_over_R"] == pytest.approx(a_jkr, rel=0.02)


def test_query_under_load_refuses_what_it_cannot_answer():
    off = CliRunner().invoke(app, ["query", *STIFF, "--load", "-1e-3"])
    assert off.exit_code == 1 and "comes off" in off.output
    both = CliRunner().invoke(app, ["query", *STIFF, "--load", "0", "--displacement", "0"])
    assert both.exit_code == 2 and "one of" in both.output


@pytest.fixture(scope="module")
def load_table(tmp_path_factory):
    path = tmp_path_factory.mktemp("load") / "load.h5"
    result = CliRunner().invoke(app, ["sweep", "--s", "0", "--a-max", "0.3", "--mesh-ratio", "1.15",
                                      "--growth", "loading", "--tension-samples", "8",
                                      "-o", str(path), "--quiet", "--jobs", "1"])
    assert result.exit_code == 0, result.output
    return path


def test_a_stored_march_reads_back_as_it_was_computed(load_table):
    from contactst._sweep.store import read_march
    from contactst.solver import SolverOptions, run_march

    import math

    stored = read_march(load_table, "marches/000_s=0")
    from dataclasses import replace

    from contactst._sweep.grid import PUBLISHED_MESH, PUBLISHED_TIP_RINGS

    # the sweep's march: the published preset's options at q = 1.15, to a/R = 0.3
    live = run_march(0.0, math.degrees(math.asin(0.3)),
                     SolverOptions(mesh=replace(PUBLISHED_MESH, q=1.15), tension_samples=8,
                                   tip_rings=PUBLISHED_TIP_RINGS))
    assert stored.phi.size == live.phi.size
    for name in ("a_over_R", "G", "Gamma", "unload_delta", "unload_P", "tension_delta", "tension_P"):
        np.testing.assert_array_equal(getattr(stored, name), getattr(live, name), err_msg=name)


def test_curve_from_a_table_of_force_curves(load_table):
    result = CliRunner().invoke(app, ["curve", "-W", "0.02", "--sigma", "0", "-E", "1e6",
                                      "-R", "1e-3", "--table", str(load_table), "--format", "json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["pull_off_over_piWR"] == pytest.approx(1.5, rel=0.015)


def test_curve_refuses_tables_it_cannot_use(load_table):
    other_s = CliRunner().invoke(app, ["curve", *STIFF, "--table", str(load_table)])
    assert other_s.exit_code == 1 and "outside the table under load" in other_s.output
    assert "--march" in other_s.output
    shipped = CliRunner().invoke(app, ["curve", "-W", "0.02", "--sigma", "0", "-E", "1e6",
                                       "-R", "1e-3", "--table", "data/contactst-table.h5"])
    assert shipped.exit_code == 2 and "no marches under load" in shipped.output


def test_a_march_of_its_own_agrees_with_the_table(stiff_json):
    """--march (coarse mesh, q = 1.15) against the shipped table (q = 1.06)."""
    result = CliRunner().invoke(app, ["curve", *STIFF, "--march", "--format", "json"])
    assert result.exit_code == 0, result.output
    own = json.loads(result.output)
    assert own["source"].startswith("an FE march")
    assert stiff_json["source"].startswith("table under load")
    assert own["pull_off_over_piWR"] == pytest.approx(stiff_json["pull_off_over_piWR"], rel=0.01)


def test_a_state_on_the_branch_is_read_off_splines_between_the_points():
    """_on_branch against a smooth curve known in closed form, sampled at
    points 23% apart in a: x = a^3 + a rises with a, y = sin a."""
    from contactst._load import _on_branch

    a = np.geomspace(0.1, 1.0, 12)
    x, y = a ** 3 + a, np.sin(a)
    for a_true in (0.13, 0.37, 0.81):
        a_at, y_at = _on_branch(a_true ** 3 + a_true, a, x, y)
        assert a_at == pytest.approx(a_true, rel=2e-4)
        assert y_at == pytest.approx(np.sin(a_true), rel=2e-4)
    # too few points for a spline: the chord, still on the bracket
    a_at, _ = _on_branch(0.5 ** 3 + 0.5, a[::4], x[::4], y[::4])
    assert a[4] < a_at < a[8]
