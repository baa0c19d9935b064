"""Every script in examples/ runs and gives its number, checked against theory."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_example_has_a_test():
    tested = {"ex01_march", "ex02_query", "ex03_fit", "ex04_dask_sweep", "ex05_past_equator",
              "ex06_force_curve"}
    assert {p.stem for p in EXAMPLES.glob("ex*.py")} == tested


def test_march_meets_jkr():
    # coarse mesh (q = 1.15): 2.1% above JKR at a/R = 0.05 on this mesh, 0.2% converged
    assert abs(load("ex01_march").main()) < 0.03


def test_past_the_equator_meets_the_liquid_limit():
    # s = 1000: the finite-s departure from d = W/sigma is about 0.3% (it scales like 1/s)
    assert abs(load("ex05_past_equator").main()) < 0.01


def test_sweep_on_a_dask_cluster(tmp_path):
    pytest.importorskip("distributed")
    assert abs(load("ex04_dask_sweep").main(str(tmp_path / "d.h5"))) < 0.05


def test_query_from_python_near_eq12():
    # in the transition Style et al.'s interpolation is within a few percent
    # of the large-deformation FE (0.9% for this bead)
    assert abs(load("ex02_query").main()) < 0.03


def test_fit_intervals_contain_the_truth():
    ex = load("ex03_fit")
    (w_lo, w_hi), (s_lo, s_hi) = ex.main()
    assert w_lo < ex.TRUE_W < w_hi and s_lo < ex.TRUE_SIGMA < s_hi


def test_force_curve_pull_off_is_jkrs():
    # a stiff gel, s = 3e-6: small-strain JKR's 1.5 pi W R (1.489 on the coarse mesh)
    assert abs(load("ex06_force_curve").main()) < 0.015
