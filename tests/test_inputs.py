"""Bad input is refused with a message naming the problem, from the API and the CLI."""

import math

import numpy as np

import pytest
from typer.testing import CliRunner

from contactst.cli.main import app
from contactst.solver import run_march


@pytest.mark.parametrize("s", [-1.0, math.nan, math.inf, 1e6])
def test_bad_s_is_refused(s):
    with pytest.raises(ValueError, match="s ="):
        run_march(s, 10.0)


@pytest.mark.parametrize("phi", [0.0, -5.0, 171.0, math.nan])
def test_contact_size_out_of_reach_is_refused(phi):
    with pytest.raises(ValueError, match="phi"):
        run_march(1.0, phi)


def test_cli_refuses_negative_s():
    result = CliRunner().invoke(app, ["solve", "--s", "-1"])
    assert result.exit_code != 0
    assert "s must be" in result.output


def test_cli_refuses_contact_past_its_reach():
    result = CliRunner().invoke(app, ["solve", "--s", "1", "--phi-max", "175"])
    assert result.exit_code == 2
    assert "phi" in result.output


def test_cli_refuses_unknown_growth():
    for cmd in (["solve", "--s", "1", "--phi-max", "10"],
                ["sweep", "--preset", "quick", "--s", "1", "-o", "never-written.h5"]):
        result = CliRunner().invoke(app, cmd + ["--growth", "sliding"])
        assert result.exit_code == 2 and "--growth" in result.output
    import os
    assert not os.path.exists("never-written.h5")


def test_failed_step_is_recorded_not_raised(monkeypatch):
    """A march that cannot go on keeps what it finished and says why."""
    import contactst.solver.loading as march
    from contactst.solver import MeshOptions, SolverOptions
    from contactst.solver.equilibrium import ConvergenceError

    real = march.solve_state
    calls = {"n": 0}

    def flaky(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] > 60:
            raise ConvergenceError("injected failure")
        return real(*args, **kwargs)

    monkeypatch.setattr(march, "solve_state", flaky)
    r = run_march(1.0, 20.0, SolverOptions(mesh=MeshOptions(q=1.15), a_seed=0.03))
    assert r.failure is not None and "injected failure" in r.failure
    assert r.phi.size > 0
    assert r.phi.size == r.d_over_R.size == r.Gamma.size
    assert np.all(np.isfinite(r.d_raw))


def test_cli_json_rows():
    import json
    result = CliRunner().invoke(app, ["solve", "--s", "1", "--phi-max", "6",
                                      "--mesh-ratio", "1.12", "--json", "--quiet"])
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in result.output.splitlines() if line.startswith("{")]
    assert len(rows) >= 9
    for key in ("a_over_R", "d_over_R", "W_over_muR", "W_over_sigma", "Gamma", "G"):
        assert all(isinstance(r[key], float) for r in rows)
    assert all(r["W_over_sigma"] == pytest.approx(r["W_over_muR"] / 1.0) for r in rows)
