"""Bad input is refused with a message naming the problem, from the API and the CLI."""

import math

import pytest
from typer.testing import CliRunner

from contactst.cli.main import app
from contactst.solver import run_march


@pytest.mark.parametrize("s", [-1.0, math.nan, math.inf, 1e6])
def test_bad_s_is_refused(s):
    with pytest.raises(ValueError, match="s ="):
        run_march(s, 10.0)


@pytest.mark.parametrize("phi", [0.0, -5.0, 91.0, 150.0, math.nan])
def test_contact_size_out_of_reach_is_refused(phi):
    with pytest.raises(ValueError, match="phi"):
        run_march(1.0, phi)


def test_cli_refuses_negative_s():
    result = CliRunner().invoke(app, ["solve", "--s", "-1"])
    assert result.exit_code != 0
    assert "s must be" in result.output


def test_cli_refuses_contact_past_equator():
    result = CliRunner().invoke(app, ["solve", "--s", "1", "--phi-max", "120"])
    assert result.exit_code == 2
    assert "phi" in result.output
