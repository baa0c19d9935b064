"""The liquid limit past the equator, the s -> infinity oracle (PHYSICS.md,
eqs 7-8): d/R = W/sigma, phi = arccos(1 - W/sigma), a/R = sin phi, for
W/sigma <= 2.

At finite s the FE sits off it by order 1/s (eq 12's elastic term: -2.9% in
d at s = 100, W/sigma = 1.65), so the oracle is met two ways: by the table's
large-s marches extrapolated in 1/s, and by one march at s = 1000 directly.
The s = 1000 and s = 100 marches run on a coarser mesh (q = 1.12): its
larger cells at the contact line fold later (docs/past-equator-notes.md,
section 10), so it reaches 146 deg with every state unfolded."""

import numpy as np
import pytest

from contactst.figures.liquid import large_s_marches, liquid_extrapolation
from contactst.query.table import shipped_table
from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.theory import liquid_contact_radius, liquid_depth

REACH_MESH = MeshOptions(q=1.12, r_fine=3.5)


def test_large_s_marches_extrapolate_onto_the_liquid_limit_past_the_equator():
    table = shipped_table()
    w = np.linspace(0.2, 1.65, 30)  # 1.65: where s = 50 and 100 stop (phi 128 deg)
    ex = liquid_extrapolation(table, w, s_min=20.0)
    assert np.all(ex["n_marches"] >= 4)  # s = 20, 50, 70, 100
    assert np.max(np.abs(ex["d_inf"] / ex["d_liquid"] - 1)) < 5e-3
    assert np.max(np.abs(ex["phi_inf_deg"] - ex["phi_liquid_deg"])) < 0.3
    assert ex["phi_liquid_deg"][-1] > 125  # well past the equator
    # the extrapolation carries the information: s = 100 itself is 2-3% off
    s100 = next(m for m in large_s_marches(table) if m["s"] == 100)
    d100 = np.interp(1.6, s100["w"], s100["d"])
    assert 1 - d100 / 1.6 > 5 * abs(ex["d_inf"][np.argmin(abs(w - 1.6))] / 1.6 - 1)


@pytest.fixture(scope="module")
def march_s1000():
    return run_march(1000.0, 150.0, SolverOptions(mesh=REACH_MESH, growth="rolling"))


def test_s1000_meets_the_liquid_limit_to_146_degrees(march_s1000):
    r = march_s1000
    w = r.W_over_sigma
    past = np.degrees(r.phi) > 90
    assert np.degrees(r.phi[-1]) > 145 and w[-1] > 1.8
    assert np.all(r.quality[:, 1] > 0)  # no state folded at a P2 node
    # order 1/s off the limit: 0.34% in d at s = 1000
    assert np.max(np.abs(r.d_over_R[past] / liquid_depth(w[past]) - 1)) < 5e-3
    phi_liq = np.degrees(np.arccos(1 - w[past]))
    assert np.max(np.abs(np.degrees(r.phi[past]) - phi_liq)) < 0.6
    assert np.max(np.abs(r.a_over_R[past] / liquid_contact_radius(w[past]) - 1)) < 1.5e-2
    # energy: the rolling work against the stored energy, to the last state
    assert np.max(np.abs(r.gamma_work[past] / r.gamma_energy[past] - 1)) < 5e-3


def test_s100_depth_within_four_percent_of_the_liquid_limit_to_w_sigma_1_8():
    r = run_march(100.0, 150.0, SolverOptions(mesh=REACH_MESH, growth="rolling"))
    w = r.W_over_sigma
    past = np.degrees(r.phi) > 90
    assert w[-1] > 1.8 and np.all(r.quality[:, 1] > 0)
    assert np.max(np.abs(r.d_over_R[past] / w[past] - 1)) < 0.04
