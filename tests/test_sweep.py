"""The sweep: HDF5 layout read with plain h5py, resume after a real kill,
failures recorded, foreign files refused, Dask equal to the local backend.

Every sweep here is tiny (a/R <= 0.06 on the coarse quick mesh, ~3 s per
march): these tests are about the store and the scheduling, not the physics
(which test_march.py and test_verification.py check against theory)."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from contactst.cli.main import app
from contactst._sweep import StoreError, parse_s_values, preset, run_sweep, with_overrides
from contactst._query.interpolant import INSIDE, Interpolant, build_grid
from contactst._sweep.grid import SweepSpec

TINY_S = (0.0, 0.316227766016838, 1.0, 2.0)  # one s that %g would round
HOLDOUT_S = (0.7,)
TINY_ARGS = ["--preset", "quick", "--s", ",".join(map(str, TINY_S)), "--a-max", "0.06",
             "--holdout-s", "0.7"]


def tiny_spec(s_values=TINY_S, holdout_s=HOLDOUT_S) -> SweepSpec:
    return with_overrides(preset("quick"), s_values=s_values, a_max=0.06, holdout_s=holdout_s)


# The sweeps these tests compare run with one BLAS/PARDISO thread, as the
# workers of loky and Dask do: with more, PARDISO's rounding changes from run
# to run, and with it, now and then, when Newton refreshes a factorisation
# (the stored counts) and the energy check that depends on it.
ONE_THREAD = os.environ | {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """An uninterrupted tiny sweep, computed in a process of its own."""
    path = tmp_path_factory.mktemp("ref") / "ref.h5"
    done = subprocess.run(_sweep_cmd(path), capture_output=True, text=True, timeout=300,
                          env=ONE_THREAD)
    assert done.returncode == 0, done.stderr
    assert _n_stored(path) == len(TINY_S) + len(HOLDOUT_S)
    return path


def march_content(path: Path) -> dict:
    """Every dataset of the file (marches, triads, grid) by name."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
    return out


def assert_same_content(a: Path, b: Path) -> None:
    """Equal to solver tolerance.  Not bitwise: PARDISO's rounding depends on
    the number of threads a worker has (ONE_THREAD), and the fit residuals (G_noise,
    d_noise ~ 1e-5 of the values they fit) are differences that magnify it to
    ~1e-8; so 1e-7 relative, or 1e-9 of a dataset's largest entry."""
    ca, cb = march_content(a), march_content(b)
    assert sorted(ca) == sorted(cb)
    for name in ca:
        ref = ca[name]
        scale = np.max(np.abs(ref[np.isfinite(ref)])) if np.any(np.isfinite(ref)) else 0.0
        np.testing.assert_allclose(cb[name], ref, rtol=1e-7, atol=1e-9 * scale, err_msg=name)


# --- layout ---------------------------------------------------------------------

def test_layout_read_with_plain_h5py(reference):
    with h5py.File(reference, "r") as f:
        assert f.attrs["format"] == "contactst-sweep"
        for key in ("contactst_version", "git_commit", "created", "updated", "units",
                    "definitions", "sweep_spec", "numpy", "scikit_fem", "linear_solver", "mkl"):
            assert key in f.attrs, key
        spec = json.loads(f.attrs["sweep_spec"])
        assert spec["s_values"] == list(TINY_S) and spec["solver"]["mesh"]["q"] == 1.15
        np.testing.assert_array_equal(f["grid/s"][()], TINY_S)
        groups = sorted(f["marches"])
        assert [float(f["marches"][g].attrs["s"]) for g in groups] == list(TINY_S)
        rows_a, rows_d = f["triads/contact_radius"][()], f["triads/depth"][()]
        assert list(f["triads/contact_radius"].attrs["columns"]) == ["a_over_R", "W_over_muR", "W_over_sigma"]
        assert list(f["triads/depth"].attrs["columns"]) == ["d_over_R", "W_over_muR", "W_over_sigma"]
        params = f["triads/parameters"][()]
        n = 0
        for g in groups:
            grp = f["marches"][g]
            assert grp.attrs["status"] == "complete" and grp.attrs["wall_time"] > 0
            # the worker's peak resident memory: at least the libraries it
            # has loaded, and far below the machine's
            assert 50 * 2**20 < grp.attrs["peak_memory"] < 8 * 2**30
            m = grp["phi"].shape[0]
            assert m >= 7  # enough contact sizes for the G fit
            s = float(grp.attrs["s"])
            np.testing.assert_array_equal(rows_a[n:n + m, 0], grp["a_over_R"][()])
            np.testing.assert_array_equal(rows_d[n:n + m, 0], grp["d_over_R"][()])
            np.testing.assert_array_equal(rows_a[n:n + m, 1], grp["G"][()])
            np.testing.assert_array_equal(params[n:n + m, 0], s)
            if s == 0:
                assert np.all(np.isinf(rows_a[n:n + m, 2]))
            else:
                np.testing.assert_allclose(rows_a[n:n + m, 2], grp["G"][()] / s, rtol=1e-15)
            assert grp["unload_P"].shape == (m, grp["unload_delta"].shape[1])
            assert grp["profiles_r"].shape == grp["profiles_z"].shape
            n += m
        assert rows_a.shape == (n, 3) == rows_d.shape
        # held-out marches: apart from the triads, on the half-ring-shifted mesh
        (held,) = f["holdout"].values()
        assert float(held.attrs["s"]) == 0.7 and 0.7 not in params[:, 0]
        q, r0 = spec["solver"]["mesh"]["q"], spec["solver"]["mesh"]["r_inner"]
        r_held = json.loads(held.attrs["solver_options"])["mesh"]["r_inner"]
        assert r_held == pytest.approx(r0 * np.sqrt(q), rel=1e-12)
        a_table = f["marches/002_s=1/a_over_R"][()]
        a_held = held["a_over_R"][()]
        inner = a_held[(a_held > a_table[0]) & (a_held < a_table[-1])]
        # each held-out contact size lies strictly between two of the table's
        idx = np.searchsorted(a_table, inner)
        assert np.all(inner > a_table[idx - 1] * 1.02) and np.all(inner < a_table[idx] / 1.02)


# --- resume after interruption -------------------------------------------------------

def _sweep_cmd(path: Path) -> list[str]:
    return [sys.executable, "-m", "contactst.cli.main", "sweep", "-o", str(path), "--jobs", "1",
            "--quiet", *TINY_ARGS]


def _n_stored(path: Path) -> int:
    try:
        with h5py.File(path, "r") as f:
            return len(f["marches"]) + len(f["holdout"])
    except (OSError, KeyError):
        return 0


def _run_until_stored(path: Path, n: int, sig: int) -> int:
    """Start a real sweep process, send it `sig` once n points are stored."""
    # A shell without job control starts background commands with SIGINT
    # ignored, and Python then keeps it ignored: give the child the default
    # disposition back, so that it raises KeyboardInterrupt as under Ctrl-C.
    proc = subprocess.Popen(_sweep_cmd(path), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=ONE_THREAD,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while _n_stored(path) < n and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the sweep finished before it could be interrupted"
    proc.send_signal(sig)
    proc.communicate(timeout=60)
    return proc.returncode


def test_killed_sweep_leaves_valid_file_and_resumes_to_same_content(tmp_path, reference):
    path = tmp_path / "sweep.h5"
    # Ctrl-C: a clean stop with what is finished, exit status 130.
    assert _run_until_stored(path, 1, signal.SIGINT) == 130
    n_after_int = _n_stored(path)
    n_jobs = len(TINY_S) + len(HOLDOUT_S)
    assert 1 <= n_after_int < n_jobs
    # kill -9 of the resumed run: no chance to clean up; the file stays valid.
    assert _run_until_stored(path, n_after_int + 1, signal.SIGKILL) == -signal.SIGKILL
    n_after_kill = _n_stored(path)
    assert n_after_int < n_after_kill < n_jobs
    with h5py.File(path, "r") as f:  # valid, and its triads match its marches
        assert f["triads/depth"].shape[0] == sum(f["marches"][g]["phi"].shape[0] for g in f["marches"])
    done = subprocess.run(_sweep_cmd(path), capture_output=True, text=True, timeout=300,
                          env=ONE_THREAD)
    assert done.returncode == 0, done.stderr
    assert f"{n_jobs - n_after_kill} computed now" in done.stdout
    assert_same_content(reference, path)
    assert not list(tmp_path.glob(".*.tmp"))  # the killed writer's temporary is gone


def test_rerun_of_a_finished_sweep_computes_nothing(reference, tmp_path):
    path = tmp_path / "copy.h5"
    path.write_bytes(reference.read_bytes())
    summary = run_sweep(tiny_spec(), path, jobs=1)
    assert summary.finished == [] and summary.skipped == len(TINY_S) + len(HOLDOUT_S)


# --- refusals ----------------------------------------------------------------------------

def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_changed_grid_is_refused_and_overwrite_replaces(reference, tmp_path):
    path = tmp_path / "copy.h5"
    path.write_bytes(reference.read_bytes())
    before = _digest(path)
    other = tiny_spec((0.0, 3.0), ())
    with pytest.raises(StoreError, match="different sweep.*s_values"):
        run_sweep(other, path, jobs=1)
    assert _digest(path) == before
    result = CliRunner().invoke(app, ["sweep", "-o", str(path), "--quiet", *TINY_ARGS,
                                      "--mesh-ratio", "1.2"])
    assert result.exit_code == 2 and "solver.mesh" in result.output and "--overwrite" in result.output
    assert _digest(path) == before
    run_sweep(with_overrides(other, s_values=(3.0,), a_max=0.05), path, jobs=1, overwrite=True)
    with h5py.File(path, "r") as f:
        assert [float(f["marches"][g].attrs["s"]) for g in f["marches"]] == [3.0]


@pytest.mark.parametrize("kind", ["text", "foreign_hdf5", "truncated"])
def test_foreign_or_corrupt_output_is_refused_untouched(tmp_path, reference, kind):
    path = tmp_path / "out.h5"
    if kind == "text":
        path.write_text("a lab notebook, not a sweep\n")
    elif kind == "foreign_hdf5":
        with h5py.File(path, "w") as f:
            f["data"] = np.arange(3)
    else:
        path.write_bytes(reference.read_bytes()[:2048])
    before = _digest(path)
    for overwrite in (False, True):
        with pytest.raises(StoreError, match="refusing"):
            run_sweep(tiny_spec(), path, jobs=1, overwrite=overwrite)
        assert _digest(path) == before


# --- failures are recorded and the sweep goes on --------------------------------------------

def test_failing_march_is_recorded_and_reported(tmp_path, monkeypatch):
    import contactst.solver as solver

    real = solver.run_march

    def flaky(s, phi_max_deg, options, progress=None, **gel):
        if s == 0.5:
            raise MemoryError("injected: out of memory")
        r = real(s, phi_max_deg, options, progress, **gel)
        if s == 1.0:
            r.failure = "injected: stopped early"
        return r

    monkeypatch.setattr(solver, "run_march", flaky)
    path = tmp_path / "f.h5"
    result = CliRunner().invoke(app, ["sweep", "-o", str(path), "--jobs", "1", "--quiet",
                                      *TINY_ARGS[:3], "0,0.5,1", "--a-max", "0.06"])
    assert result.exit_code == 1
    assert "s = 0.5: failed" in result.output and "MemoryError" in result.output
    assert "s = 1: partial" in result.output and "stopped early" in result.output
    with h5py.File(path, "r") as f:
        st = {float(g.attrs["s"]): (g.attrs["status"], g.attrs["failure"]) for g in f["marches"].values()}
        assert st[0.0] == ("complete", "")
        assert st[0.5][0] == "failed" and "out of memory" in st[0.5][1]
        assert st[1.0] == ("partial", "injected: stopped early")
        # the failed point has no rows; the partial one keeps its contact sizes
        assert set(f["triads/parameters"][:, 0]) == {0.0, 1.0}
    # A rerun tries the failed march again (it may have been out of memory),
    # keeps the complete and the partial ones.
    monkeypatch.setattr(solver, "run_march", real)
    again = CliRunner().invoke(app, ["sweep", "-o", str(path), "--jobs", "1", "--quiet",
                                     *TINY_ARGS[:3], "0,0.5,1", "--a-max", "0.06"])
    assert "1 computed now" in again.output and again.exit_code == 1  # s = 1 stays partial
    with h5py.File(path, "r") as f:
        st = {float(g.attrs["s"]): g.attrs["status"] for g in f["marches"].values()}
    assert st == {0.0: "complete", 0.5: "complete", 1.0: "partial"}


# --- command line ----------------------------------------------------------------------------

@pytest.mark.parametrize("args, message", [
    (["--s", "-1"], "s = sigma/(mu R) must be"),
    (["--s", "abc"], "not a number"),
    (["--s", "log:1:0.1:3"], "0 < START < STOP"),
    (["--a-max", "1.5"], "a_max"),
    (["--jobs", "0"], "--jobs"),
    (["--backend", "spark"], "--backend"),
    (["--backend", "dask"], "--scheduler"),
    (["--preset", "huge"], "--preset"),
    (["--mesh-ratio", "1"], "mesh ratio q"),
    (["--mesh-ratio", "nan"], "mesh ratio q"),
])
def test_cli_refuses_bad_input(tmp_path, args, message):
    result = CliRunner().invoke(app, ["sweep", "-o", str(tmp_path / "x.h5"), "--preset", "quick", *args])
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert not (tmp_path / "x.h5").exists()


def test_grid_is_printed_before_work(tmp_path, reference):
    path = tmp_path / "copy.h5"
    path.write_bytes(reference.read_bytes())
    result = CliRunner().invoke(app, ["sweep", "-o", str(path), *TINY_ARGS])
    assert result.exit_code == 0, result.output
    assert "s = sigma/(mu R): 0, 0.316228, 1, 2" in result.output
    assert "5 of 5 marches" in result.output and "0 computed now" in result.output


def test_parse_s_values():
    assert parse_s_values(["0,0.1", "1"]) == (0.0, 0.1, 1.0)
    vals = parse_s_values(["log:0.01:100:5"])
    np.testing.assert_allclose(vals, [0.01, 0.1, 1, 10, 100])
    assert SweepSpec(s_values=(1, 0, 1)).s_values == (0.0, 1.0)  # sorted, unique


def test_each_march_stores_the_options_it_ran_with(tmp_path):
    path = tmp_path / "m.h5"
    spec = SweepSpec(s_values=(0.0,), holdout_s=(1.0,), a_max=0.04, solver=preset("quick").solver)
    assert SweepSpec.from_json(spec.to_json()) == spec
    run_sweep(spec, path, jobs=1)
    with h5py.File(path) as f:
        table = json.loads(f["marches/000_s=0"].attrs["solver_options"])["mesh"]
        held = json.loads(f["holdout/000_s=1"].attrs["solver_options"])["mesh"]
    assert table["q"] == held["q"] == 1.15
    # held out: shifted by half a ring, so its contact sizes fall between the table's
    assert held["r_inner"] == pytest.approx(table["r_inner"] * 1.15 ** 0.5)


def test_files_with_the_retired_experiment_switches_still_read():
    """Files of 0.1.0 record the past-equator switches; at the values that
    left the march as it is they read, at any other they are refused."""
    old = json.loads(preset("published").to_json())
    old["solver"] |= {"roll_path": "chord", "roll_edges": 1, "refine_max": 0, "max_edge": None,
                      "admissible": False, "nodal_guard": True}
    old["solver"]["mesh"] |= {"diagonal": "uniform", "diagonal_rows": None, "fan_r": None,
                              "fan_levels": 1}
    assert SweepSpec.from_json(json.dumps(old)) == preset("published")
    for where, key, value in (("solver", "refine_max", 2), ("mesh", "diagonal", "unionjack")):
        bad = json.loads(json.dumps(old))
        (bad["solver"] if where == "solver" else bad["solver"]["mesh"])[key] = value
        with pytest.raises(ValueError, match=key):
            SweepSpec.from_json(json.dumps(bad))
    with pytest.raises(ValueError, match="mesh_from_s"):
        SweepSpec.from_json(json.dumps(old | {"mesh_from_s": [[50, {"q": 1.12}]]}))


def test_growth_auto_across_its_seam_also_marches_the_seam_by_loading(tmp_path):
    """A grid grown by 'auto' on both sides of AUTO_ROLLING_FROM_S gets the
    seam's s once more, grown by loading (to the equator at most), in
    /seam and not in the triads; the query reads it as the side below the
    seam.  One procedure throughout (or one side only): no seam marches."""
    from contactst._query.interpolant import ABOVE, BELOW
    from contactst._query.table import read_marches
    from contactst.solver.options import AUTO_ROLLING_FROM_S

    spec = with_overrides(preset("quick"), s_values=(1.0, 2.0, 3.0), a_max=0.06, growth="auto")
    assert spec.seam_s == AUTO_ROLLING_FROM_S == 2.0
    assert [j.label for j in spec.jobs() if j.role == "seam"] == ["seam/000_s=2"]
    assert spec.solver_for("seam").growth == "loading"
    # one procedure, one side only, or a side with a single s: no seam
    for other in (with_overrides(spec, growth="loading"), with_overrides(spec, growth="rolling"),
                  with_overrides(spec, s_values=(2.0, 3.0)), with_overrides(spec, s_values=(0.0, 1.0)),
                  with_overrides(spec, s_values=(1.0, 2.0)), with_overrides(spec, s_values=(1.0, 3.0))):
        assert other.seam_s is None and other.seam_points() == []
    path = tmp_path / "seam.h5"
    summary = run_sweep(spec, path, jobs=1)
    assert len(summary.finished) == 4 and not summary.not_complete
    with h5py.File(path) as f:
        g = f["seam/000_s=2"]
        assert json.loads(g.attrs["solver_options"])["growth"] == "loading"
        rolled = f["marches/001_s=2"]
        assert json.loads(rolled.attrs["solver_options"])["growth"] == "auto"
        assert f["triads/parameters"].shape[0] == sum(
            int(np.isfinite(f[f"marches/{k}/W_over_muR"][()]).sum()) for k in f["marches"])
        n_seam = int(np.isfinite(g["W_over_muR"][()]).sum())
    rows = read_marches(path)
    assert int(np.sum((rows.s == 2.0) & (rows.branch == BELOW))) == n_seam
    assert set(rows.branch[rows.s == 3.0]) == {ABOVE} and set(rows.branch[rows.s == 1.0]) == {BELOW}
    # the spline passes through its rows: just below the seam the loading
    # march's states come back, at it the rolling march's
    interp = Interpolant(build_grid(rows))
    assert interp.seam_s == 2.0
    for branch, s_query in ((BELOW, 2.0 * (1 - 1e-9)), (ABOVE, 2.0)):
        k = (rows.s == 2.0) & (rows.branch == branch)
        d, _, code, _ = interp.evaluate(rows.W_over_muR[k], s_query)
        assert np.all(code == INSIDE)
        np.testing.assert_allclose(d, rows.d_over_R[k], rtol=2e-3)


def test_a_table_without_a_seam_is_one_spline(reference):
    """A sweep grown by one procedure has no /seam group, and its table is
    one spline: every row on one side, no seam, layer weights without s."""
    from contactst._query.interpolant import BELOW
    from contactst._query.table import read_marches

    with h5py.File(reference) as f:
        assert "seam" in f and len(f["seam"]) == 0
    rows = read_marches(reference)
    assert set(rows.branch) == {BELOW}
    interp = Interpolant(build_grid(rows))
    assert interp.seam_s == np.inf
    np.testing.assert_array_equal(interp.layer_weights(np.full(3, np.nan)), np.ones((3, 1)))
    d, _, code, _ = interp.evaluate(rows.W_over_muR, rows.s)
    assert np.all(code == INSIDE)
    np.testing.assert_allclose(d, rows.d_over_R, rtol=2e-3)


def test_the_shipped_table_reads_as_the_published_preset():
    from contactst._query.table import shipped_table

    with h5py.File(shipped_table()) as f:
        assert SweepSpec.from_json(str(f.attrs["sweep_spec"])) == preset("published")


# --- Dask --------------------------------------------------------------------------------------

def test_dask_local_cluster_gives_the_local_results(reference, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        path = tmp_path / "dask.h5"
        summary = run_sweep(tiny_spec(), path, backend="dask", scheduler=cluster.scheduler_address)
    assert len(summary.finished) == len(TINY_S) + len(HOLDOUT_S)
    hosts = {r["pid"] for r in summary.finished}
    assert os.getpid() not in hosts  # computed on the cluster's workers
    assert_same_content(reference, path)


def test_csv_export_holds_the_triads(reference, tmp_path):
    out = tmp_path / "t.csv"
    result = CliRunner().invoke(app, ["export", str(reference), "-o", str(out)])
    assert result.exit_code == 0, result.output
    rows = np.genfromtxt(out, delimiter=",", names=True)
    with h5py.File(reference, "r") as f:
        d = f["triads/depth"][()]
        s = f["triads/parameters"][:, 0]
    assert rows.size == d.shape[0]
    np.testing.assert_allclose(rows["d_over_R"], d[:, 0], rtol=1e-9)
    np.testing.assert_allclose(rows["W_over_muR"], d[:, 1], rtol=1e-9)
    np.testing.assert_array_equal(rows["s"], s)
    assert np.all(np.isinf(rows["W_over_sigma"][s == 0]))
    bad = CliRunner().invoke(app, ["export", str(tmp_path / "nothing.h5")])
    assert bad.exit_code == 2 and "not a readable HDF5 file" in bad.output


def test_overwrite_never_wipes_a_file_of_the_same_sweep(reference, tmp_path):
    path = tmp_path / "copy.h5"
    path.write_bytes(reference.read_bytes())
    summary = run_sweep(tiny_spec(), path, jobs=1, overwrite=True)
    assert summary.finished == [] and summary.skipped == len(TINY_S) + len(HOLDOUT_S)


def test_a_second_sweep_on_the_same_file_is_refused(tmp_path):
    from contactst._sweep.store import SweepLock

    path = tmp_path / "busy.h5"
    with SweepLock(path):
        with pytest.raises(StoreError, match="another sweep is writing"):
            run_sweep(tiny_spec(), path, jobs=1)
    assert not path.exists()


def test_unreachable_dask_scheduler_is_a_clean_error(tmp_path):
    pytest.importorskip("distributed")
    result = CliRunner().invoke(app, ["sweep", "-o", str(tmp_path / "d.h5"), "--quiet", *TINY_ARGS,
                                      "--backend", "dask", "--scheduler", "tcp://127.0.0.1:9"])
    assert result.exit_code == 2, result.output
    assert "cannot reach the Dask scheduler" in result.output


def test_heap_setting_takes_where_there_is_glibc():
    """run_point's allocator setting: accepted by glibc (Linux), refused
    quietly elsewhere."""
    import platform

    from contactst._sweep import memory

    ok = memory.serve_arrays_from_the_heap()
    assert ok == (platform.system() == "Linux" and platform.libc_ver()[0] == "glibc")


def test_peak_memory_sees_an_allocation_after_a_reset():
    """The per-march peak: after a reset, a 200 MB block must show in the
    peak, and once it is unmapped a second reset must let the peak fall.
    The block is an anonymous mapping with every page touched, so unmapping
    it gives its pages back whatever the allocator's state."""
    import mmap

    from contactst._sweep import memory

    if not memory.reset_peak():
        pytest.skip("this system cannot reset a process's peak memory")
    low = memory.peak_bytes()
    size = 200 * 2**20
    block = mmap.mmap(-1, size)
    np.frombuffer(block, dtype=np.uint8)[::mmap.PAGESIZE] = 1
    high = memory.peak_bytes()
    assert high >= low + 190 * 2**20
    block.close()
    assert memory.reset_peak()
    assert memory.peak_bytes() < high - 150 * 2**20


def test_the_band_is_for_the_rolling_marches_from_its_s_up():
    """From band_from_s up a march rolls on the band of finer rings past the
    equator with the contact line's cells exempt (held out: on the shifted
    mesh too); below it, and at the seam, the sweep's own options.  The key
    carries it (files without it read as before), and an explicit ring
    ratio or growth drops it."""
    from contactst._sweep.grid import BAND, BAND_TIP_RINGS, PUBLISHED_BAND_FROM_S
    from contactst.solver import SolverOptions

    spec = preset("published")
    assert spec.band_from_s == PUBLISHED_BAND_FROM_S
    on = spec.solver_for("marches", PUBLISHED_BAND_FROM_S)
    assert (on.mesh.q_outer, on.mesh.grade_start, on.mesh.grade_end, on.mesh.return_start,
            on.mesh.return_end) == (BAND["q_outer"], BAND["grade_start"], BAND["grade_end"],
                                    BAND["return_start"], BAND["return_end"])
    assert on.growth == "rolling" and on.tip_rings == BAND_TIP_RINGS
    held = spec.solver_for("holdout", 70.0)
    assert held.mesh.q_outer == BAND["q_outer"]
    assert held.mesh.r_inner == pytest.approx(spec.solver.mesh.r_inner * spec.solver.mesh.q ** 0.5)
    for role, s in (("marches", 1.5), ("holdout", 1.75), ("marches", 1.0), ("seam", 2.0)):
        off = spec.solver_for(role, s)
        assert off.mesh.q_outer is None and off.growth in ("auto", "loading")
    assert SweepSpec.from_json(spec.to_json()) == spec
    old = json.loads(spec.to_json())
    del old["band_from_s"], old["band"]
    assert SweepSpec.from_json(json.dumps(old)).band_from_s is None
    other = json.loads(spec.to_json())
    other["band"]["q_outer"] = 1.02
    with pytest.raises(ValueError, match="another band"):
        SweepSpec.from_json(json.dumps(other))
    assert with_overrides(spec, q=1.15).band_from_s is None
    assert with_overrides(spec, growth="loading").band_from_s is None
    assert with_overrides(spec, growth="auto").band_from_s == PUBLISHED_BAND_FROM_S
    from contactst._api import sweep_spec
    assert sweep_spec("published", tip_rings=0).band_from_s is None
    assert sweep_spec("published", tension_samples=8).band_from_s is None
    with pytest.raises(ValueError, match="tension samples"):
        replace(spec, solver=replace(spec.solver, tension_samples=8))
    assert with_overrides(spec, s_values=(20.0, 50.0)).band_from_s == PUBLISHED_BAND_FROM_S
    with pytest.raises(ValueError, match="band_from_s"):
        SweepSpec(s_values=(1.0,), band_from_s=1.0, solver=spec.solver)
    with pytest.raises(ValueError, match="rolling marches"):
        SweepSpec(s_values=(1.0,), band_from_s=20.0,
                  solver=SolverOptions(growth="loading"))
