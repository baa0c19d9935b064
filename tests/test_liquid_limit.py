"""The liquid limit past the equator, the s -> infinity oracle (PHYSICS.md,
eqs 7-8): d/R = W/sigma, phi = arccos(1 - W/sigma), a/R = sin phi, for
W/sigma <= 2.

At finite s the FE sits off it by order 1/s, as eq (12)'s elastic term says
(the FE: -2.9% in d at s = 100, W/sigma = 1.65), so the oracle is met three
ways: the table's large-s marches extrapolated in 1/s land on it, a march at
s = 1000 meets it directly, and the departure scales like 1/s between
s = 100 and 1000.  Those two marches run on a coarser mesh (q = 1.12):
its larger cells at the contact line fold later (research/past-equator-notes.md,
section 10), so it reaches 146 deg with every state unfolded."""

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from contactst.figures.liquid import liquid_extrapolation
from contactst._query.table import shipped_table
from contactst.solver import MeshOptions, SolverOptions, run_march
from contactst.theory import liquid_contact_radius, liquid_depth

REACH_MESH = MeshOptions(q=1.12, r_fine=3.5)


@pytest.mark.parametrize("s_min, degree", [(10.0, 3), (15.0, 3), (20.0, 3), (20.0, 2)])
def test_large_s_marches_extrapolate_onto_the_liquid_limit_past_the_equator(s_min, degree):
    """The extrapolation must not hang on which marches go in: 9, 7 or 6 of
    them (table and held-out marches, s = 10-100, 15-100, 20-100), cubic in
    1/s, and quadratic from s = 20 as the docs' figure draws it.  From
    s = 10 a quadratic is 0.6% off at W/sigma = 1.65 (the 1/s^3 term of the
    s = 10 march, 15% off the limit there).  Tolerances: 0.5% in d and
    0.3 deg in phi, a tenth of the s = 100 march's own departure at
    W/sigma = 1.65 (2.9% and 2.3 deg); measured 0.24% / 0.22 deg at most."""
    w = np.linspace(0.2, 1.65, 30)  # 1.65: phi_liquid 130.5 deg
    ex = liquid_extrapolation(shipped_table(), w, s_min=s_min, degree=degree)
    assert np.all(ex["n_marches"] >= 6)
    assert np.max(np.abs(ex["d_inf"] / ex["d_liquid"] - 1)) < 5e-3
    assert np.max(np.abs(ex["phi_inf_deg"] - ex["phi_liquid_deg"])) < 0.3


def reach_march(s):
    """A coarse-tip march past the equator, with min J at the P2 nodes of
    every recorded state (through the march's on_size hook)."""
    nodal_J = []
    r = run_march(s, 150.0, SolverOptions(mesh=REACH_MESH, growth="rolling"),
                  on_size=lambda gel, st, size: nodal_J.append(gel.bulk.min_nodal_jacobian(st.x)))
    return r, np.asarray(nodal_J)


@pytest.fixture(scope="module")
def reach_marches():
    return {s: reach_march(s) for s in (100.0, 1000.0)}


def test_s1000_meets_the_liquid_limit_to_146_degrees(reach_marches):
    r, nodal_J = reach_marches[1000.0]
    w = r.W_over_sigma
    past = np.degrees(r.phi) > 90  # three states: 99, 119, 146 deg
    assert np.degrees(r.phi[-1]) > 145 and w[-1] > 1.8
    assert np.all(nodal_J > 0)  # no state folded at a P2 node
    # order 1/s off the limit: 0.34% in d at s = 1000
    assert np.max(np.abs(r.d_over_R[past] / liquid_depth(w[past]) - 1)) < 5e-3
    phi_liq = np.degrees(np.arccos(1 - w[past]))
    assert np.max(np.abs(np.degrees(r.phi[past]) - phi_liq)) < 0.6
    assert np.max(np.abs(r.a_over_R[past] / liquid_contact_radius(w[past]) - 1)) < 1.5e-2
    # energy: the rolling work against the stored energy, to the last state
    assert np.max(np.abs(r.Gamma_work[past] / r.Gamma[past] - 1)) < 5e-3


def test_departure_from_the_liquid_limit_scales_like_one_over_s(reach_marches):
    """d/(W/sigma) - 1 at s = 100 is ten times that at s = 1000 (leading
    order in 1/s), from below the equator to W/sigma 1.8 (phi_liquid 143 deg);
    the 1/s^2 term allows 8-12.  And d within 4% of W/sigma at s = 100 up
    to there."""
    dev = {}
    w = np.array([0.5, 1.0, 1.4, 1.8])
    for s, (r, _) in reach_marches.items():
        ok = np.isfinite(r.G) & (r.W_over_sigma > 0.1)
        dev[s] = PchipInterpolator(r.W_over_sigma[ok], r.d_over_R[ok])(w) / w - 1
    ratio = dev[100.0] / dev[1000.0]
    assert np.all((ratio > 8) & (ratio < 12)), ratio
    assert np.all(np.abs(dev[100.0]) < 0.04)
