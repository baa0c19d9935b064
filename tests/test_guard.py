"""The guard's cell-by-cell check and the exemption of the contact line's cells."""

import numpy as np
import pytest

from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.solver.gel import Gel
from contactst.solver.guard import ENERGY_TOLERANCE, Guard, Inadmissible, check_size


@pytest.fixture(scope="module")
def gel():
    return Gel(0.0, MeshOptions(q=1.3, r_inner=0.01, domain_radius=10.0))


def _folded_at(gel, node):
    """A state with the cells holding surface node `node` turned inside
    out (the node pushed far below its neighbours), every other cell
    untouched."""
    x = gel.reference_state()
    x[gel.n_nodes + node] = -3.0
    return x


def _surface_node_near(gel, r):
    nodes = gel.surface_nodes[gel.surface_nodes < gel.mesh.p.shape[1]]  # vertices
    return int(nodes[np.argmin(np.abs(gel.X[0, nodes] - r))])


def test_the_guard_refuses_an_inverted_cell_anywhere_without_the_exemption(gel):
    node = _surface_node_near(gel, 0.5)
    x = _folded_at(gel, node)
    with pytest.raises(Inadmissible, match=r"^elements nearly inverted \(min J = "):
        Guard(gel.bulk, gel.surface_nodes).check(x, np.array([node]))
    with pytest.raises(Inadmissible, match="a cell is folded at a node"):
        Guard(gel.bulk, gel.surface_nodes, nodal=True).check(x, np.array([node]))
    Guard(gel.bulk, gel.surface_nodes, nodal=True).check(gel.reference_state(), np.array([node]))


def test_cells_at_the_contact_line_are_exempt_and_counted(gel):
    node = _surface_node_near(gel, 0.5)
    inner = _surface_node_near(gel, 0.1)
    x = _folded_at(gel, node)
    guard = Guard(gel.bulk, gel.surface_nodes, nodal=True, tip_rings=1)
    # the contact line is the bonded surface node farthest out
    guard.check(x, np.array([inner, node]))
    assert guard.tip_states == 1
    tip = guard.tip_cells(node)
    assert tip.sum() == np.any(gel.bulk.ub.element_dofs == node, axis=0).sum() > 0
    # a contact line elsewhere does not excuse these cells
    with pytest.raises(Inadmissible, match="outside the contact line's cells"):
        guard.check(x, np.array([inner]))
    assert guard.tip_states == 1


def test_each_ring_adds_the_cells_around_the_last(gel):
    node = _surface_node_near(gel, 0.5)
    sizes = [Guard(gel.bulk, gel.surface_nodes, tip_rings=k).tip_cells(node) for k in (1, 2, 3)]
    for small, big in zip(sizes, sizes[1:]):
        assert np.all(big[small]) and big.sum() > small.sum()


def test_a_contact_line_between_two_vertices_exempts_the_cells_of_both(gel):
    """A mid-side contact node: its ring holds every cell at either end of its
    surface edge, so no fewer cells than a vertex's."""
    k = int(np.nonzero(gel.surface_nodes == _surface_node_near(gel, 0.5))[0][0])
    vertex, mid, nxt = (int(n) for n in gel.surface_nodes[k:k + 3])
    assert mid >= gel.mesh.p.shape[1] > max(vertex, nxt)
    guard = Guard(gel.bulk, gel.surface_nodes, tip_rings=1)
    ring = guard.tip_cells(mid)
    for end in (vertex, nxt):
        holds = np.any(gel.bulk.ub.element_dofs == end, axis=0)
        assert np.all(ring[holds])


def test_a_size_is_refused_when_its_contact_line_falls_back_or_its_energy_balance_fails():
    check_size(None, 0.3, 1.0, np.nan)            # nothing to compare: accepted
    check_size(0.3, 0.31, 1.0, 1.0 + 0.5 * ENERGY_TOLERANCE)
    with pytest.raises(Inadmissible, match="crossed the axis"):
        check_size(2.6, -2.7, 1.0, 1.0)           # the contact node past the sphere's top
    for gamma in (0.0, np.nan):
        with pytest.raises(Inadmissible, match="stored energy"):
            check_size(0.3, 0.31, gamma, 1.0)
    with pytest.raises(Inadmissible, match="did not advance"):
        check_size(2.45, 2.40, 1.0, 1.0)
    with pytest.raises(Inadmissible, match="off the stored energy"):
        check_size(0.3, 0.31, 1.0, 1.0 - 2 * ENERGY_TOLERANCE)


def test_tip_rings_is_checked():
    for bad in (-1, 1.5, 9, True):
        with pytest.raises(ValueError, match="tip_rings"):
            run_march(0.0, 10.0, SolverOptions(tip_rings=bad))


def test_a_march_goes_on_past_the_fold_with_the_same_states_and_its_energy_balance():
    """s = 0 on a coarse mesh: the guard alone stops the march where the cell
    at the contact edge inverts; with the contact line's cells exempt it
    goes on from the same states, and the work done still equals the
    stored energy (eq 10) at every size where it is checked."""
    mesh = MeshOptions(q=1.15)
    guarded = run_march(0.0, 90.0, SolverOptions(mesh=mesh))
    exempt = run_march(0.0, 90.0, SolverOptions(mesh=mesh, tip_rings=2, energy_check_every=1))
    assert "elements nearly inverted" in guarded.failure
    n = guarded.phi.size
    assert exempt.phi.size > n and exempt.a_over_R[-1] > 0.95
    np.testing.assert_array_equal(exempt.Gamma[:n], guarded.Gamma[:n])
    np.testing.assert_array_equal(exempt.d_raw[:n], guarded.d_raw[:n])
    assert not exempt.tip_states[:n].any() and exempt.tip_states[n:].all()
    balance = np.abs(exempt.Gamma_work / exempt.Gamma - 1.0)
    assert np.isfinite(balance[n:]).any() and np.nanmax(balance) < ENERGY_TOLERANCE


def test_growth_auto_exempts_the_contact_line_in_its_loading_marches_only():
    mesh = MeshOptions(q=1.15)
    for s, rings in ((0.5, 2), (2.0, 0)):
        r = run_march(s, 10.0, SolverOptions(mesh=mesh, growth="auto", tip_rings=2))
        assert r.options["tip_rings"] == rings and r.options["growth"] == "auto"


def test_tip_rings_from_the_command_line_and_the_python_api(tmp_path):
    """`contactst solve --tip-rings` and `contactst.solve(tip_rings=)` run the
    exempt march, and `contactst sweep --tip-rings` stores its options and
    tip_states."""
    import json

    import h5py
    from typer.testing import CliRunner

    import contactst
    from contactst.cli.main import app

    runner = CliRunner()
    out = runner.invoke(app, ["solve", "--s", "0", "--phi-max", "90", "--mesh-ratio", "1.15",
                              "--tip-rings", "2", "--json", "--quiet"])
    assert out.exit_code == 0, out.output
    rows = [json.loads(line) for line in out.output.splitlines() if line.startswith("{")]
    assert rows[-1]["a_over_R"] > 0.95 and rows[-1]["tip_states"] > 0
    assert rows[0]["tip_states"] == 0
    table = runner.invoke(app, ["solve", "--s", "0", "--phi-max", "90", "--mesh-ratio", "1.15",
                                "--tip-rings", "2", "--quiet"])
    assert table.exit_code == 0 and "contact line's cells folded (--tip-rings)" in table.output
    r = contactst.solve(0.0, 90.0, mesh_ratio=1.15, tip_rings=2)
    assert r.tip_states.any() and r.a_over_R[-1] == pytest.approx(rows[-1]["a_over_R"])
    with pytest.raises(ValueError, match="tip_rings"):
        contactst.solve(0.0, 10.0, mesh_ratio=1.15, tip_rings=7)
    path = tmp_path / "t.h5"
    # (q = 1.3 on the published mesh's coarser angles is 0.22% off in its
    # energy balance at a/R = 0.26, which would end the march before 0.3)
    res = runner.invoke(app, ["sweep", "--s", "0", "--a-max", "0.25", "--mesh-ratio", "1.3",
                              "--growth", "loading", "--tip-rings", "1", "-o", str(path),
                              "--quiet", "--jobs", "1"])
    assert res.exit_code == 0, res.output
    with h5py.File(path) as f:
        g = f["marches/000_s=0"]
        assert json.loads(g.attrs["solver_options"])["tip_rings"] == 1
        assert g["tip_states"].shape == g["phi"].shape


def test_a_sweep_grown_by_rolling_does_not_take_the_presets_exemption():
    from contactst._api import sweep_spec

    assert sweep_spec("published").solver.tip_rings == 2
    assert sweep_spec("published", growth="rolling").solver.tip_rings == 0
    assert sweep_spec("published", growth="rolling", tip_rings=1).solver.tip_rings == 1
    assert sweep_spec("published", growth="loading", phi_max_deg=90).solver.tip_rings == 2
