"""`contactst fit`: W and sigma recovered from synthetic beads, honest
intervals and identifiability, the table's reach, and bad input.

Oracles: the known (W, sigma) the synthetic beads were generated with
(from the FE surface itself, contactst._query, plus 3% multiplicative
Gaussian noise on d and a, fixed seeds), never the fit's own output.  The
beads are a Style-like set: ten radii log-spaced from 3 to
30 um, (W, sigma) = (60, 40) mN/m, E = 3, 85, 250, 500 kPa.  Only the beads
the table answers at the true (W, sigma) are kept, and each test asserts
how many that is: on the softest gel (3 kPa) the beads sit past the
equator (phi = 84-111 deg), which the shipped table reaches from s = 2 up
(rolling marches); it answers all ten there.  The counts are lower
bounds."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from contactst.cli.main import app
from contactst._fit.core import MIN_BEADS, BadData, Surface, fit_beads, fitted_curves
from contactst._fit.data import Beads, read_beads
from contactst._fit.synthetic import synthetic_beads
from contactst._query.interpolant import INSIDE, Interpolant, build_grid
from contactst._query.table import read_marches, shipped_table

runner = CliRunner()
W_TRUE, SIGMA_TRUE = 0.060, 0.040            # N/m
R_BEADS = np.geomspace(3e-6, 30e-6, 10)      # m
NOISE = 0.03


@pytest.fixture(scope="module")
def interp() -> Interpolant:
    return Interpolant(build_grid(read_marches(shipped_table())))


@pytest.fixture(scope="module")
def surface(interp) -> Surface:
    return Surface(interp)


@pytest.fixture(autouse=True)
def private_cache(tmp_path_factory, monkeypatch):
    # one cache per module run, so the CLI builds the grid once, not per test
    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "fit-cache"))


def beads_for(interp, E, seed=1, sigma=SIGMA_TRUE, R=R_BEADS):
    return synthetic_beads(interp, W_TRUE, sigma, E, R, noise=NOISE, seed=seed)


def inside(ci, value):
    return ci[0] <= value <= ci[1]


def write_csv(path, header, rows):
    path.write_text(",".join(header) + "\n" + "".join(",".join(map(str, r)) + "\n" for r in rows))
    return path


def beads_csv(path, beads, scale=1e6, errors=False):
    """The beads as a CSV in micrometres (the experimentalist's unit)."""
    header = ["R", "d", "a"] + (["d_err", "a_err"] if errors else [])
    rows = []
    for i in range(len(beads)):
        row = [f"{v[i] * scale:.6g}" for v in (beads.R, beads.d, beads.a)]
        if errors:
            row += [f"{NOISE * beads.d[i] * scale:.6g}", f"{NOISE * beads.a[i] * scale:.6g}"]
        rows.append(row)
    return write_csv(path, header, rows)


# ---------------------------------------------------------------- the surface

def test_continued_surface_is_the_query_inside_the_reach(interp, surface):
    X, s = np.meshgrid(np.geomspace(1e-4, 10, 60), np.r_[0.0, np.geomspace(1e-3, 100, 59)])
    d, a, code, _ = interp.evaluate(X, s)
    dc, ac = surface.continued(X, s)
    ok = code == INSIDE
    assert ok.sum() > 1000
    np.testing.assert_allclose(dc[ok], d[ok], rtol=1e-12)
    np.testing.assert_allclose(ac[ok], a[ok], rtol=1e-12)
    # beyond the reach it is finite (no NaN below engulfment), for the iterations
    assert np.isfinite(dc[~ok & (X < 2 * s)]).all()
    assert np.isfinite(ac[~ok & (X < 2 * s)]).all()


# ---------------------------------------------------------------- the must-show cases

def test_soft_gel_3kPa_recovers_W_and_sigma(interp, surface):
    """(60, 40) mN/m on E = 3 kPa: W and sigma within 5%, the truths inside
    the 95% intervals.  All ten beads are inside the table (d/R 0.73-1.27,
    contact line at 84-111 deg); with fewer than two the fit would refuse,
    and the test says so as an expected failure instead of passing."""
    beads, left_out = beads_for(interp, 3e3)
    n = len(beads)
    assert n >= 1 and n + left_out.size == R_BEADS.size  # 10 of 10 on the shipped table
    if n < MIN_BEADS:
        with pytest.raises(BadData, match=f"{n} bead"):
            fit_beads(beads, surface)
        pytest.xfail(f"only {n} of {R_BEADS.size} beads (R = {beads.R * 1e6} um) inside the "
                     "table's reach at E = 3 kPa: the rest are past the equator")
    r = fit_beads(beads, surface)
    assert abs(r.W / W_TRUE - 1) < 0.05, (r.W, r.ci)
    assert abs(r.sigma / SIGMA_TRUE - 1) < 0.05, (r.sigma, r.ci)
    assert inside(r.ci["W"], W_TRUE) and inside(r.ci["sigma"], SIGMA_TRUE)
    assert r.status["W"] == "constrained" and r.status["sigma"] == "constrained"


@pytest.mark.parametrize("E", [85e3, 250e3, 500e3])
def test_stiffer_gels_recover_W_with_the_truth_inside_the_intervals(interp, surface, E):
    beads, left_out = beads_for(interp, E)
    assert len(beads) == 10 and left_out.size == 0  # every bead inside the reach
    r = fit_beads(beads, surface)
    assert r.n_used == 10 and not r.excluded
    assert abs(r.W / W_TRUE - 1) < 0.05
    assert inside(r.ci["W"], W_TRUE) and inside(r.ci["sigma"], SIGMA_TRUE)
    assert inside(r.profile["W"], W_TRUE) and inside(r.profile["sigma"], SIGMA_TRUE)
    assert r.starts_agree
    assert r.status["W"] == "constrained"


def test_stiff_gel_500kPa_reports_sigma_poorly_constrained(interp, surface):
    """Elasticity-dominated: surface tension takes 3-12% of the adhesion
    energy, so sigma moves d and a by < 1% per 10% (while W is pinned to
    +-4%).  Its interval is reported as wide, not as a precise value: for
    seed 1 the status is 'poorly constrained' (95% interval wider than a
    factor 2), and over 20 seeds sigma is flagged (poorly constrained or
    unconstrained) in most while W never is."""
    r = fit_beads(beads_for(interp, 500e3)[0], surface)
    assert r.status["sigma"] != "constrained" and r.status["W"] == "constrained"
    assert "poorly constrained" in r.statement["sigma"] or "unconstrained" in r.statement["sigma"]
    assert r.surface_share[1] < 0.15
    flagged, span_W, span_s = 0, [], []
    for seed in range(20):
        r = fit_beads(beads_for(interp, 500e3, seed=seed)[0], surface)
        flagged += r.status["sigma"] != "constrained"
        assert r.status["W"] == "constrained"
        span_W.append(np.log(r.ci["W"][1] / r.ci["W"][0]))
        span_s.append(np.log(r.ci["sigma"][1] / r.ci["sigma"][0]))
    assert flagged >= 15, flagged
    assert np.median(span_s) > 5 * np.median(span_W)


def test_large_beads_on_the_stiff_gel_leave_sigma_unconstrained(interp, surface):
    """R = 100-300 um on 500 kPa: surface tension takes 1-2% of the adhesion
    energy; sigma gets only an upper bound (no value), W stays within 5%."""
    beads, _ = beads_for(interp, 500e3, R=np.geomspace(100e-6, 300e-6, 10))
    assert len(beads) == 10
    r = fit_beads(beads, surface)
    assert r.surface_share[1] < 0.03
    assert r.status["sigma"] in ("upper bound", "unconstrained")
    assert inside((r.prior["sigma"][0], r.profile["sigma"][1]), SIGMA_TRUE)
    assert r.status["W"] == "constrained" and abs(r.W / W_TRUE - 1) < 0.05


def test_liquid_like_beads_determine_only_W_over_sigma(interp, surface):
    """(W, sigma) = (20, 40) mN/m on E = 1 kPa, R = 1-5 um (s = 8 to 40):
    surface tension takes over 95% of the adhesion energy, d/R -> W/sigma,
    so W is reported unconstrained and sigma bounded from below only, while
    W/sigma (printed, dimensionless) is found within 5%."""
    beads, _ = synthetic_beads(interp, 0.020, 0.040, 1e3, np.geomspace(1e-6, 5e-6, 10),
                               noise=NOISE, seed=1)
    assert len(beads) >= 8  # 8 of 10 on the shipped table
    r = fit_beads(beads, surface)
    assert r.surface_share[0] > 0.9
    assert r.status["W"] in ("unconstrained", "lower bound")
    assert r.status["sigma"] in ("unconstrained", "lower bound")
    assert abs(r.W_over_sigma / 0.5 - 1) < 0.05 and inside(r.W_over_sigma_ci, 0.5)


def test_coverage_of_the_95_percent_intervals_over_40_seeds(interp, surface):
    """At 85 kPa (every bead inside today's table): the true W and sigma
    lie inside the Jacobian 95% intervals for at least 35 of 40 seeds each
    (35 or more with probability 0.986 if the coverage is 95%; 38 and 37 of
    40 on the shipped table)."""
    hits = {"W": 0, "sigma": 0}
    for seed in range(40):
        r = fit_beads(beads_for(interp, 85e3, seed=seed)[0], surface)
        hits["W"] += inside(r.ci["W"], W_TRUE)
        hits["sigma"] += inside(r.ci["sigma"], SIGMA_TRUE)
    assert hits["W"] >= 35 and hits["sigma"] >= 35, hits


def test_jkr_edge_sigma_zero_gives_an_upper_bound(interp, surface):
    """sigma = 0 (JKR): the fit reaches the prior's lower bound and reports
    only an upper bound on sigma, and W within 5%.  The table answers all
    10 beads at s = 0 (a/R up to 0.71)."""
    beads, _ = beads_for(interp, 500e3, sigma=0.0, seed=3)
    assert len(beads) >= 7
    r = fit_beads(beads, surface)
    assert r.status["sigma"] == "upper bound"
    assert r.profile["sigma"][2]  # reaches the prior's lower bound
    assert "upper bound" in r.statement["sigma"]
    assert abs(r.W / W_TRUE - 1) < 0.05 and inside(r.ci["W"], W_TRUE)


def test_given_uncertainties_are_used_as_weights(interp, surface, tmp_path):
    beads, _ = beads_for(interp, 85e3)
    b = read_beads(beads_csv(tmp_path / "b.csv", beads, errors=True), units="um")
    b.mu[:] = 85e3 / 3
    r = fit_beads(b, surface)
    assert r.weighted and r.chi2 is not None and 0.2 < r.chi2 / r.dof < 3
    assert "given uncertainties" in r.ci_detail
    assert inside(r.ci["W"], W_TRUE) and inside(r.ci["sigma"], SIGMA_TRUE)


def test_bootstrap_intervals(interp, surface):
    r = fit_beads(beads_for(interp, 85e3)[0], surface, bootstrap=60, seed=0)
    assert r.ci_method == "bootstrap" and "60 residual resamples" in r.ci_detail
    assert inside(r.ci["W"], W_TRUE) and inside(r.ci["sigma"], SIGMA_TRUE)
    assert r.ci["W"][0] < r.W < r.ci["W"][1]


def test_several_gels_each_or_shared(interp, surface):
    parts = [beads_for(interp, E, seed=i)[0] for i, E in enumerate((85e3, 250e3, 500e3))]
    for b, g in zip(parts, "ABC"):
        b.gel[:] = g
    allb = type(parts[0])(*(np.concatenate([getattr(p, k) for p in parts])
                            for k in parts[0].__dataclass_fields__))
    from contactst._fit import fit

    each = [fit(allb, gel=g) for g in allb.gels]
    assert [r.gels for r in each] == [["A"], ["B"], ["C"]]
    shared = fit(allb, shared=True)
    assert shared.gels == ["A", "B", "C"] and shared.n_used == 30
    assert abs(shared.W / W_TRUE - 1) < 0.05
    assert inside(shared.ci["W"], W_TRUE) and inside(shared.ci["sigma"], SIGMA_TRUE)
    # one W and sigma from three gels is tighter than from the stiffest alone
    span = lambda r: r.ci["sigma"][1] / r.ci["sigma"][0]  # noqa: E731
    assert span(shared) < span(each[2])
    curves = fitted_curves(shared, surface)
    assert set(curves) == {"A", "B", "C"} and len(curves["A"]["R"]) == 60


# ---------------------------------------------------------------- the table's reach

def cut_table(src_path, path, a_max):
    """The shipped table's marches cut at a/R = a_max (by the contact line's
    polar angle, phi <= asin(a_max), so that a table reaching past the
    equator, where a/R falls again, is cut the same way): a table whose
    reach ends inside the beads' range, whatever the shipped table reaches."""
    with h5py.File(src_path, "r") as src, h5py.File(path, "w") as dst:
        dst.attrs["format"] = "contactst-sweep"
        for name, g in src["marches"].items():
            if "G" not in g:
                continue
            keep = g["phi"][()] <= np.arcsin(a_max)
            h = dst.create_group(f"marches/{name}")
            h.attrs["s"] = g.attrs["s"]
            for k in ("W_over_muR", "d_over_R", "a_over_R", "phi", "G"):
                h[k] = g[k][()][keep]
    return path


@pytest.fixture(scope="module")
def short_table(tmp_path_factory):
    return cut_table(shipped_table(), tmp_path_factory.mktemp("short") / "short.h5", 0.8)


@pytest.fixture(scope="module")
def tiny_table(tmp_path_factory):
    return cut_table(shipped_table(), tmp_path_factory.mktemp("tiny") / "tiny.h5", 0.3)


def test_beads_outside_the_reach_are_named_and_the_rest_fitted(interp, short_table, tmp_path):
    """85 kPa beads (a/R from 0.56 to 0.91 at the truth) on a table cut at
    a/R = 0.8: the small beads are outside, named by R and reason, and the
    large ones are fitted, W still within 5%."""
    beads, _ = beads_for(interp, 85e3)
    csv = beads_csv(tmp_path / "b.csv", beads)
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "-E", "85e3", "--table",
                              str(short_table), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)["fits"][0]
    excluded = {round(e["R"] * 1e6, 2) for e in out["excluded"]}
    a_true = beads.a / beads.R
    clearly_out = {round(R * 1e6, 2) for R, aR in zip(beads.R, a_true) if aR > 0.85}
    clearly_in = {round(R * 1e6, 2) for R, aR in zip(beads.R, a_true) if aR < 0.72}
    assert len(clearly_out) == 2 and len(clearly_in) == 4
    assert clearly_out <= excluded and not (clearly_in & excluded)
    assert all("past the largest computed contact" in e["reason"] for e in out["excluded"])
    assert out["n_used"] == 10 - len(excluded)
    assert abs(out["W"]["best_fit"] / W_TRUE - 1) < 0.05
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "-E", "85e3", "--table",
                              str(short_table)])
    assert "not fitted" in res.stdout and "past the largest computed contact" in res.stdout


def test_too_few_beads_inside_the_reach_is_refused_with_them_named(interp, tiny_table, tmp_path):
    """Every bead past a table cut at a/R = 0.3: exit 1, each bead named."""
    beads, _ = beads_for(interp, 85e3)
    csv = beads_csv(tmp_path / "b.csv", beads)
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "-E", "85e3", "--table",
                              str(tiny_table)])
    assert res.exit_code == 1, res.output
    assert "cannot be fitted on this table" in res.stderr
    assert "R = 3 um" in res.stderr and "R = 30 um" in res.stderr
    assert res.stderr.count("past the largest computed contact") == 10


# ---------------------------------------------------------------- the command

def test_cli_text_json_and_plot(interp, tmp_path):
    beads, _ = beads_for(interp, 500e3)
    csv = beads_csv(tmp_path / "b.csv", beads)
    png = tmp_path / "fit.png"
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "--youngs-modulus", "500e3",
                              "--plot", str(png)])
    assert res.exit_code == 0, res.output
    assert "mN/m" in res.stdout and "poorly constrained" in res.stdout
    assert png.stat().st_size > 10_000
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "--shear-modulus",
                              str(500e3 / 3), "--json"])
    assert res.exit_code == 0
    out = json.loads(res.stdout)
    f = out["fits"][0]
    assert f["W"]["unit"] == "N/m" and f["sigma"]["status"] == "poorly constrained"
    assert f["W"]["ci"][0] < f["W"]["value"] < f["W"]["ci"][1]
    assert len(f["beads"]) == 10 and f["beads"][0]["d_residual"] is not None
    assert f["ci_method"] == "jacobian" and out["failed"] == []


def test_unconstrained_sigma_has_no_value_in_json(interp, tmp_path):
    beads, _ = beads_for(interp, 500e3, sigma=0.0, seed=3)
    csv = beads_csv(tmp_path / "b.csv", beads)
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "-E", "500e3", "--json"])
    s = json.loads(res.stdout)["fits"][0]["sigma"]
    assert s["status"] == "upper bound" and s["value"] is None and s["upper_bound"] > 0
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "-E", "500e3"])
    lines = res.stdout.splitlines()
    assert any(ln.startswith("  sigma: sigma < ") for ln in lines)
    assert not any(ln.startswith("  sigma =") for ln in lines)  # no spurious value


GOOD = [["3", "0.52", "1.96"], ["10", "0.85", "5.0"], ["30", "1.2", "10"]]


@pytest.mark.parametrize("header, rows, args, message", [
    (["d", "a"], [r[1:] for r in GOOD], ["--units", "um"], "lacks column(s) R"),
    (["R", "depth_um"], [r[:2] for r in GOOD], ["--units", "um"], "d and/or a"),
    (["R", "d", "a"], [["-3", "0.5", "2"]] + GOOD[1:], ["--units", "um"], "R must be > 0"),
    (["R", "d", "a"], [GOOD[0]], ["--units", "um"], "1 bead(s) with 2 measured value(s)"),
    (["R", "d", "a"], GOOD, [], "pass --units um"),
    (["R", "d", "a"], [[f"{float(x) * 1e-6:g}" for x in r] for r in GOOD], ["--units", "um"],
     "drop --units"),
    (["R", "d", "a"], [["3e-6", "0.5", "2e-6"]] + [[f"{float(x) * 1e-6:g}" for x in r]
                                                   for r in GOOD[1:]], [], "same units"),
    (["R", "d", "a"], [["3", "x", "2"]] + GOOD[1:], ["--units", "um"], "'x' is not a number"),
    (["R", "d", "a", "d_err"], [r + ["0.02"] for r in GOOD], ["--units", "um"],
     "not for all"),
])
def test_bad_input_is_refused_with_a_clear_message(tmp_path, header, rows, args, message):
    csv = write_csv(tmp_path / "bad.csv", header, rows)
    res = runner.invoke(app, ["fit", str(csv), "-E", "500e3"] + args)
    assert res.exit_code == 2, res.output
    assert res.stderr.startswith("error:") and message in res.stderr, res.stderr


def test_an_unknown_length_unit_is_refused_with_the_choices(tmp_path):
    """--units is a choice: the command line refuses anything else (exit 2)
    and names the valid units."""
    csv = write_csv(tmp_path / "bad.csv", ["R", "d", "a"], GOOD)
    res = runner.invoke(app, ["fit", str(csv), "-E", "500e3", "--units", "inch"])
    assert res.exit_code == 2, res.output
    assert "inch" in res.stderr and all(f"'{u}'" in res.stderr for u in ("m", "mm", "um", "nm"))


@pytest.mark.parametrize("extra, file_E, message", [
    ([], False, "missing the gel's modulus"),
    (["-E", "500e3", "--mu", "1e5"], False, "not both"),
    (["-E", "500e3"], True, "keep one"),
    (["-E", "3"], False, "modulus is in Pa"),
    (["-E", "-5"], False, "> 0 Pa"),
])
def test_modulus_errors(tmp_path, extra, file_E, message):
    header = ["R", "d", "a"] + (["E"] if file_E else [])
    rows = [r + (["500e3"] if file_E else []) for r in GOOD]
    csv = write_csv(tmp_path / "m.csv", header, rows)
    res = runner.invoke(app, ["fit", str(csv), "--units", "um"] + extra)
    assert res.exit_code == 2 and message in res.stderr, res.stderr


def test_different_moduli_need_a_gel_column(tmp_path):
    rows = [GOOD[0] + ["85e3"], GOOD[1] + ["500e3"], GOOD[2] + ["500e3"]]
    csv = write_csv(tmp_path / "m.csv", ["R", "d", "a", "E"], rows)
    res = runner.invoke(app, ["fit", str(csv), "--units", "um"])
    assert res.exit_code == 2 and "gel column" in res.stderr


def test_missing_file(tmp_path):
    res = runner.invoke(app, ["fit", str(tmp_path / "none.csv"), "-E", "3e3"])
    assert res.exit_code == 2 and "cannot read" in res.stderr


def test_the_example_data_set(tmp_path):
    """data/examples/style-like-beads.csv (W = 60, sigma = 40 mN/m, E = 85,
    250, 500 kPa, 3% noise): every gel's intervals and the shared fit's hold
    the truth; W within 5%."""
    from pathlib import Path

    csv = Path(__file__).parents[1] / "data" / "examples" / "style-like-beads.csv"
    for extra in ([], ["--shared"]):
        res = runner.invoke(app, ["fit", str(csv), "--units", "um", "--json"] + extra)
        assert res.exit_code == 0, res.output
        fits = json.loads(res.stdout)["fits"]
        assert len(fits) == (1 if extra else 3) and sum(f["n_used"] for f in fits) == 30
        for f in fits:
            assert abs(f["W"]["best_fit"] / W_TRUE - 1) < 0.05
            assert inside(f["W"]["ci"], W_TRUE) and inside(f["sigma"]["ci"], SIGMA_TRUE)


def test_the_example_data_set_is_what_its_script_makes(tmp_path):
    """data/examples/make_example.py makes the shipped example file again,
    byte for byte, from the shipped table (its README says so): a remade
    table or query must remake the example too."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).parents[1]
    out = tmp_path / "beads.csv"
    done = subprocess.run([sys.executable, str(root / "data" / "examples" / "make_example.py"),
                           "-o", str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes() == (root / "data" / "examples" / "style-like-beads.csv").read_bytes()


def test_a_gel_the_table_cannot_fit_does_not_stop_the_others(interp, short_table, tmp_path):
    """Gel X's beads sink past the equator (d = 1.2 R, a = 0.95 R): outside a
    table cut at a/R = 0.8 whatever W and sigma; gel A is fitted anyway."""
    beads, _ = beads_for(interp, 85e3)
    rows = [["A", "85e3"] + [f"{v[i] * 1e6:.6g}" for v in (beads.R, beads.d, beads.a)]
            for i in range(len(beads))]
    rows += [["X", "3e3"] + [f"{f * R * 1e6:.6g}" for f in (1.0, 1.2, 0.95)] for R in beads.R]
    csv = write_csv(tmp_path / "g.csv", ["gel", "E", "R", "d", "a"], rows)
    res = runner.invoke(app, ["fit", str(csv), "--units", "um", "--table", str(short_table)])
    assert res.exit_code == 1
    assert "gel 'A': E = 85 kPa" in res.stdout and "W     =" in res.stdout
    assert "error: gel 'X': no set of 2 or more beads" in res.stderr


def test_spreadsheet_csv_bom_crlf_comments_and_aliases(tmp_path):
    """A spreadsheet's CSV: byte-order mark, CRLF line ends, comment lines,
    header aliases (radius, depth, contact_radius) and an unmeasured a."""
    p = tmp_path / "sheet.csv"
    p.write_bytes(b"\xef\xbb\xbf# beads of 2026-12-13\r\nradius,depth,contact_radius\r\n"
                  b"3,0.5244,1.958\r\n10.78,0.8495,\r\n30,1.212,10.03\r\n")
    b = read_beads(p, units="um")
    np.testing.assert_allclose(b.R, [3e-6, 10.78e-6, 30e-6])
    assert np.isnan(b.a[1]) and b.line.tolist() == [3, 4, 5]


@pytest.mark.parametrize("W_over_sigma", [0.5, 1.5])
def test_beads_from_held_out_fe_marches_recover_W_and_sigma(surface, W_over_sigma):
    """The oracle here is not the query surface: each bead is a state of one
    of the table's held-out FE marches (s = 0.005 to 70, never seen by the
    interpolant), read along that march at W/(mu R) = (W/sigma) s, on a gel
    of mu = 1 kPa with sigma = 40 mN/m, so R = sigma/(mu s) runs from 8 mm
    to 0.57 um.  At W/sigma = 1.5 the three smallest beads sink past the
    equator (contact lines near 98, 111 and 118 deg).  No noise: what is
    left is the query's interpolation error (< 1% in d and a on these
    marches), so W and
    sigma must come back within 1%."""
    held = read_marches(shipped_table(), "holdout")
    mu, sigma = 1e3, 0.040
    R, d, a = [], [], []
    for s in np.unique(held.s):
        k = held.s == s
        X = W_over_sigma * s
        lw = np.log(held.W_over_muR[k])
        if not lw.min() <= np.log(X) <= lw.max():
            continue  # past that march's reach (s = 3 at W/sigma = 1.5)
        o = np.argsort(lw)
        along = lambda y: np.exp(np.interp(np.log(X), lw[o], np.log(y[k][o])))  # noqa: E731
        Rb = sigma / (mu * s)
        R.append(Rb)
        d.append(along(held.d_over_R) * Rb)
        a.append(np.sin(np.radians(along(held.phi_deg))) * Rb)  # a turns over: go by phi
    n = len(R)
    assert n >= 5
    beads = Beads(R=np.array(R), d=np.array(d), a=np.array(a), d_err=np.full(n, np.nan),
                  a_err=np.full(n, np.nan), mu=np.full(n, mu), gel=np.full(n, "", dtype=object),
                  line=np.arange(n) + 2)
    r = fit_beads(beads, surface)
    assert r.n_used == n
    assert abs(r.W / (W_over_sigma * sigma) - 1) < 0.01, r.W
    assert abs(r.sigma / sigma - 1) < 0.01, r.sigma


# ---------------------------------------------------------------- the Python API

def test_api_fit_of_columns_recovers_W_and_sigma(interp):
    """fit() on a mapping of bead columns (micrometres, E in Pa): the true
    W inside its interval and within 5%, as from a file."""
    from contactst._fit import FitResult, fit

    beads, _ = beads_for(interp, 85e3)
    cols = {"R": beads.R * 1e6, "d": beads.d * 1e6, "a": beads.a * 1e6}
    r = fit(cols, E=85e3, units="um")
    assert isinstance(r, FitResult) and r.n_used == len(beads)
    assert abs(r.W / W_TRUE - 1) < 0.05 and inside(r.W_ci, W_TRUE)
    assert inside(r.sigma_ci, SIGMA_TRUE)
    assert r.W_ci == r.ci["W"] and r.sigma_ci == r.ci["sigma"]
    assert r.identifiability.startswith("W = ") and "sigma" in r.identifiability
    assert r.table == str(shipped_table()) and set(r.curves) == {""}
    # a numpy structured array of the same columns gives the same fit
    arr = np.zeros(len(beads), dtype=[("R", float), ("d", float), ("a", float)])
    for k in ("R", "d", "a"):
        arr[k] = cols[k]
    assert fit(arr, mu=85e3 / 3, units="um").W == pytest.approx(r.W, rel=1e-9)


def test_api_fit_of_a_file_is_the_command_line_fit(interp, tmp_path):
    from contactst._fit import fit

    beads, _ = beads_for(interp, 250e3)
    csv = beads_csv(tmp_path / "b.csv", beads)
    r = fit(csv, E=250e3, units="um")
    out = json.loads(runner.invoke(app, ["fit", str(csv), "--units", "um", "-E", "250e3",
                                         "--json"]).stdout)["fits"][0]
    assert out["W"]["best_fit"] == r.W and out["sigma"]["best_fit"] == r.sigma
    assert out["W"]["ci"] == list(r.W_ci) and out["sigma"]["statement"] == r.statement["sigma"]


def test_api_fit_refuses_ambiguous_or_bad_input(tmp_path):
    from contactst._fit import fit

    csv = write_csv(tmp_path / "g.csv", ["gel", "E", "R", "d", "a"],
                    [[g] + ["85e3"] + r for g in "AB" for r in GOOD])
    with pytest.raises(ValueError, match="2 gels .'A', 'B'.*gel=.*shared=True"):
        fit(csv, units="um")
    with pytest.raises(ValueError, match="no beads of gel 'C'"):
        fit(csv, units="um", gel="C")
    with pytest.raises(ValueError, match="not both"):
        fit({"R": [3, 10, 30], "d": [0.5, 0.8, 1.2]}, E=3e3, mu=1e3, units="um")
    with pytest.raises(ValueError, match="missing the gel's modulus"):
        fit({"R": [3, 10, 30], "d": [0.5, 0.8, 1.2]}, units="um")
    with pytest.raises(ValueError, match="lacks column"):
        fit({"radius": [3, 10, 30]}, E=3e3, units="um")
    with pytest.raises(ValueError, match="length unit must be one of"):
        fit(csv, units="inch", gel="A")
    with pytest.raises(ValueError, match="level must be between 0 and 1"):
        fit(csv, units="um", gel="A", level=95)


def test_beads_on_both_sides_of_the_growth_seam(surface):
    """Beads whose s = sigma/(mu R) runs from 1.6 to 2.4 are read on both
    sides of the growth seam at s = 2, where the table jumps (each side from
    its own marches); without noise the fit still returns the W and sigma
    the beads were made with, with every bead used."""
    E, sigma, W = 3e3, 0.02, 0.01
    R = sigma / (E / 3 * np.linspace(1.6, 2.4, 9))
    beads, out = synthetic_beads(surface.interp, W, sigma, E, R, noise=0.0)
    assert out.size == 0
    r = fit_beads(beads, surface)
    assert r.n_used == R.size
    assert r.W == pytest.approx(W, rel=1e-3) and r.sigma == pytest.approx(sigma, rel=1e-3)
