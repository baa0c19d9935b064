"""The deformed gel written by `solve --save-states`, read back with meshio and
held against the model's constraints: bonded nodes on the sphere,
incompressibility, a fixed far boundary."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

meshio = pytest.importorskip("meshio")


@pytest.fixture(scope="module")
def states(tmp_path_factory):
    from contactst.cli.main import app

    out = tmp_path_factory.mktemp("states")
    result = CliRunner().invoke(app, ["solve", "-s", "1", "--phi-max", "12", "--mesh-ratio", "1.2",
                                      "--quiet", "--json", "--save-states", str(out)])
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in result.output.splitlines() if line.startswith("{")]
    return out, rows


def test_one_file_per_contact_size_with_an_index(states):
    out, rows = states
    index = json.loads((out / "states.json").read_text())
    assert len(index) == len(rows) == len(list(out.glob("size_*.vtu")))
    assert [e["phi_deg"] for e in index] == pytest.approx([r["phi_deg"] for r in rows])
    pvd = (out / "states.pvd").read_text()
    assert pvd.count("<DataSet ") == len(rows)


def test_bonded_nodes_lie_on_the_sphere_and_the_gel_keeps_its_volume(states):
    out, _ = states
    entry = json.loads((out / "states.json").read_text())[-1]
    mesh = meshio.read(out / entry["file"])
    x = mesh.points[:, :2]
    X = x - mesh.point_data["displacement"][:, :2]
    centre = np.array([0.0, 1.0 - entry["delta_over_R"]])
    # the contact: surface nodes whose current radius is inside the contact line
    bonded = (X[:, 1] == 0) & (x[:, 0] < entry["a_over_R"] - 1e-9)
    assert bonded.sum() >= 5
    np.testing.assert_allclose(np.hypot(*(x[bonded] - centre).T), 1.0, atol=1e-9)
    # incompressible: J = 1 up to the P2/P1 discretisation of the constraint,
    # which is weakest at the contact edge's singularity
    dev = np.abs(mesh.point_data["J"] - 1)
    assert np.quantile(dev, 0.95) < 5e-3 and dev.max() < 0.1
    # the far boundary does not move
    far = np.hypot(*X.T) > 0.999 * np.hypot(*X.T).max()
    assert np.abs(mesh.point_data["displacement"][far]).max() == 0.0
    assert mesh.cells[0].type == "triangle6"
