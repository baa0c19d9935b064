"""Sweeps over more than s: the grid is every combination of s with the layer
thickness h/R or the Poisson's ratio, each march runs with its point's
values, and the file says which dimensions it has."""

import csv
import io
import math

import h5py
import numpy as np
import pytest

import contactst
from contactst._sweep import preset, run_sweep, with_overrides
from contactst._sweep.export import export_csv
from contactst._sweep.grid import SweepSpec
from contactst._sweep.store import read_march, read_status


def tiny(**axes) -> SweepSpec:
    return with_overrides(preset("quick"), s_values=(0.0, 1.0), a_max=0.06, **axes)


def test_points_are_every_combination():
    spec = with_overrides(preset("thickness"))
    assert spec.parameters == ("s", "thickness")
    assert len(spec.points()) == 13 * 5 and len(spec.holdout_points()) == 7 * 2
    assert spec.points()[:2] == [{"s": 0.0, "thickness": 1.0}, {"s": 0.0, "thickness": 2.0}]
    assert {p["thickness"] for p in spec.holdout_points()} == {1.5, 10.0}
    assert preset("poisson").parameters == ("s", "poisson")
    # a sweep over s alone keeps its old description, so its files resume
    assert "thickness_values" not in preset("published").as_dict()
    assert SweepSpec.from_json(spec.to_json()) == spec


@pytest.mark.parametrize("bad", [dict(thickness_values=(0.01,)), dict(poisson_values=(0.6,)),
                                 dict(poisson_values=(math.nan,)),
                                 dict(holdout_thickness=(2.0,))])
def test_bad_dimension_values_are_refused(bad):
    with pytest.raises(ValueError):
        SweepSpec(s_values=(0.0,), **bad)


@pytest.fixture(scope="module")
def layered(tmp_path_factory):
    path = tmp_path_factory.mktemp("axes") / "layers.h5"
    spec = tiny(thickness_values=(0.5, math.inf))
    summary = run_sweep(spec, path, jobs=1)
    assert len(summary.finished) == 4 and not summary.not_complete
    return path


def test_each_march_runs_on_its_own_layer(layered):
    with h5py.File(layered, "r") as f:
        assert list(f.attrs["parameters"]) == ["s", "thickness"]
        np.testing.assert_array_equal(f["grid/thickness"][()], [0.5, np.inf])
        cols = list(f["triads/parameters"].attrs["columns"])
        assert cols == ["s", "thickness"]
        assert set(map(tuple, f["triads/parameters"][()])) == {(0.0, 0.5), (0.0, np.inf),
                                                              (1.0, 0.5), (1.0, np.inf)}
        labels = sorted(f["marches"])
    thin = read_march(layered, f"marches/{labels[0]}")
    half = read_march(layered, f"marches/{labels[1]}")
    assert thin.thickness == 0.5 and half.thickness is None
    # the same march as run_march on the same layer
    direct = contactst.solve(0.0, options=preset("quick").solver, phi_max_deg=math.degrees(
        math.asin(0.06)), thickness=0.5)
    np.testing.assert_allclose(thin.G, direct.G, rtol=1e-7)
    rows = read_status(layered)
    assert {(r["s"], r["thickness"]) for r in rows} == {(0.0, 0.5), (0.0, math.inf),
                                                         (1.0, 0.5), (1.0, math.inf)}


def test_a_layered_sweep_resumes_with_nothing_to_do(layered):
    summary = run_sweep(tiny(thickness_values=(0.5, math.inf)), layered, jobs=1)
    assert summary.skipped == 4 and not summary.finished


def test_csv_export_names_the_dimensions(layered):
    out = io.StringIO()
    n = export_csv(layered, out)
    rows = list(csv.reader(io.StringIO(out.getvalue())))
    assert rows[0][:3] == ["s", "thickness", "phi_deg"] and len(rows) == n + 1
    assert {r[1] for r in rows[1:]} == {"0.5", "inf"}


def test_the_query_reads_a_table_over_layers(layered, tmp_path, monkeypatch):
    """The layered table answers at its own rows (the interpolant's nodes,
    each layer's spline exact there) for the layer's h = (h/R) R, and only
    with a thickness; a reader of tables over s alone refuses it by name."""
    from contactst._query.table import read_marches, stored_marches

    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path))
    built = []
    table = contactst.Table(layered, on_build=built.append)
    assert table.axis == "thickness"
    np.testing.assert_array_equal(table.axis_values, [0.5, np.inf])
    rows = read_marches(layered)
    mu, R = 1e3, 1e-5
    for h_over_R in (0.5, np.inf):
        m = rows.select((rows.thickness == h_over_R) & (rows.s == 1.0))
        res = table.query(W=m.W_over_muR * mu * R, sigma=1.0 * mu * R, mu=mu, R=R,
                          thickness=h_over_R * R)
        np.testing.assert_allclose(res.d_over_R, m.d_over_R, rtol=1e-3)
        np.testing.assert_allclose(res.a_over_R, m.a_over_R, rtol=1e-3)
    assert built == [layered]  # the grid was built once, and said so
    assert contactst.Table(layered, on_build=built.append).interpolant and len(built) == 1
    with pytest.raises(ValueError, match="layer thickness"):
        table.query(W=1e-3, sigma=1e-2, mu=mu, R=R)
    with pytest.raises(ValueError, match="no poisson"):
        table.query(W=1e-3, sigma=1e-2, mu=mu, R=R, thickness=R, poisson=0.4)
    with pytest.raises(ValueError, match="s alone"):
        stored_marches(layered)


def test_the_triads_only_copy_answers_as_the_file_and_is_not_resumed(layered, tmp_path,
                                                                     monkeypatch):
    from contactst._sweep.export import export_triads_h5
    from contactst._sweep.store import StoreError

    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path))
    copy = tmp_path / "copy.h5"
    assert export_triads_h5(layered, copy) == 4
    assert copy.stat().st_size < layered.stat().st_size / 2
    with h5py.File(copy, "r") as f:
        assert "profiles_r" not in f["marches"][sorted(f["marches"])[0]]
    q = dict(W=np.geomspace(3e-4, 1e-3, 5) * 1e-2, sigma=1e-2, mu=1e3, R=1e-5, thickness=5e-6,
             outside="mask")
    a, b = contactst.Table(layered).query(**q), contactst.Table(copy).query(**q)
    assert a.valid.sum() >= 3
    np.testing.assert_array_equal(a.d, b.d)
    with pytest.raises(StoreError, match="triads-only"):
        run_sweep(tiny(thickness_values=(0.5, math.inf)), copy, jobs=1)


def test_a_table_of_one_poisson_ratio_answers_only_that_ratio(tmp_path, monkeypatch):
    """A sweep at nu = 0.4 alone spans nu with one value: it answers at 0.4
    and refuses 0.45 or a query without nu, rather than answering them with
    its 0.4."""
    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path))
    path = tmp_path / "one.h5"
    summary = run_sweep(with_overrides(preset("quick"), s_values=(0.0, 1.0), a_max=0.1,
                                       poisson_values=(0.4,)), path, jobs=1)
    assert len(summary.finished) == 2
    table = contactst.Table(path)
    assert table.axis == "poisson"
    from contactst._query.table import read_marches

    rows = read_marches(path)
    k = rows.s == 1.0
    X = float(np.exp(np.log(rows.W_over_muR[k]).mean()))  # inside the reach at s = 1
    q = dict(W=X * 1e-2, sigma=1e-2, mu=1e3, R=1e-5, outside="mask")
    assert table.query(**q, poisson=0.4).valid
    r = table.query(**q, poisson=0.45)
    assert not r.valid and "outside the table's nu" in r.reason
    with pytest.raises(ValueError, match="Poisson's ratio"):
        table.query(**q)
