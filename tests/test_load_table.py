"""The shipped table under load (data/contactst-load-table.h5) against
theory and against its held-out marches: JKR under load at s = 0, the
liquid-like pull-off at s = 100, the zero-load table at P = 0, and the
interpolation in s against marches it never saw."""

from __future__ import annotations

import numpy as np
import pytest

from contactst._query.under_load import LoadTable, OutsideLoadTable
from contactst.theory import (jkr_approach, jkr_contact_radius, jkr_load,
                              jkr_pull_off_displacement, jkr_pull_off_load, liquid_pull_off)

W_VALUES = (3e-4, 1e-3, 3e-3)  # W/(mu R): JKR contact radii a0/R = 0.10, 0.15, 0.22
# for the curve itself one decade lower: at W/(mu R) = 3e-3 the contacts of
# a/R = 0.2 are near a0, where the sphere is no longer JKR's paraboloid (a
# rigid sphere's Hertzian approach, (a/2) ln((R + a)/(R - a)), is 1.4% above
# a^2/R at a = 0.2 R) and delta(a) departs from JKR's by 2.4%
CURVE_W_VALUES = (1e-4, 3e-4, 1e-3)


@pytest.fixture(scope="module")
def table():
    return LoadTable()


@pytest.fixture(scope="module")
def held(table):
    return LoadTable(table.path, group="holdout")


def test_the_table_covers_the_published_s_grid(table):
    from contactst._sweep.grid import BASE_S

    np.testing.assert_allclose(table.s_values, BASE_S)


@pytest.mark.parametrize("w", W_VALUES)
def test_pull_off_at_s0_is_jkrs(table, w):
    c = table.curve(0.0, w)
    P_c, a_c = jkr_pull_off_load(w)
    P, a = c.pull_off_load_control()
    assert P / P_c - 1 == pytest.approx(0, abs=0.03)
    _, a_d, delta_d = jkr_pull_off_displacement(w)
    delta, _, _ = c.pull_off_displacement_control()
    assert delta / delta_d - 1 == pytest.approx(0, abs=0.03)


@pytest.mark.parametrize("w", CURVE_W_VALUES)
def test_small_contacts_at_s0_follow_jkr_under_load(table, w):
    """P(a) and delta(a) within 2% for a/R <= 0.2, each relative to the
    larger of the JKR value and its pull-off scale (near P = 0 or delta = 0
    a plain relative error means nothing)."""
    c = table.curve(0.0, w)
    a = c.a_over_R
    P_c, _ = jkr_pull_off_load(w)
    _, _, delta_c = jkr_pull_off_displacement(w)
    P, d = jkr_load(a, w), jkr_approach(a, w)
    eP = (c.P - P) / np.maximum(np.abs(P), abs(P_c))
    ed = (c.delta - d) / np.maximum(np.abs(d), abs(delta_c))
    small = a <= 0.2
    assert small.sum() >= 10 and a[small].max() > 0.8 * min(0.2, 1.5 * jkr_contact_radius(w))
    assert np.max(np.abs(eP[small])) < 0.02 and np.max(np.abs(ed[small])) < 0.02


def test_liquid_like_pull_off_at_s100(table):
    """At s = 100 the sphere comes off at pi W R (W/sigma = 0.01 to 0.1)."""
    for w in (1.0, 3.0, 10.0):
        P, _ = table.curve(100.0, w).pull_off_load_control()
        assert P / liquid_pull_off(w) - 1 == pytest.approx(0, abs=0.05)


@pytest.mark.parametrize("s, rtol", [(0.0, 1e-3), (0.1, 1e-3), (1.0, 1e-3), (10.0, 2e-3)])
def test_at_zero_load_the_curve_passes_through_the_zero_load_table(table, s, rtol):
    """At W = a zero-load table row's G, the curve's state at P = 0 is that
    row's a and d: within 0.1% below s = 2 (the same loading marches), and
    within 0.2% from s = 2 up, where the zero-load table rolls the contact
    (0.14% measured at s = 10, a/R = 0.33)."""
    from contactst._query.table import shipped_table, stored_marches

    zero = next(m for m in stored_marches(shipped_table(), ("marches",),
                                          ["a_over_R", "d_over_R", "G"]) if m["s"] == s)
    i = int(np.nonzero(table.s_values == s)[0][0])
    checked = 0
    for k in range(5, zero["G"].size, 5):
        if zero["a_over_R"][k] > 0.4:
            break
        c = table.march_curve(i, zero["G"][k])
        if zero["a_over_R"][k] <= c.a_over_R[0] * (1 + 1e-6):
            # a zero-load contact smaller than the curve's first state, or
            # that state itself (its P = 0 is the curve's end, not between
            # two of its states)
            continue
        # the curve's points are contact sizes 12% apart: P = 0 between them
        # on a cubic spline in a (a straight line is 0.6% off in a at s = 0)
        a0, d0 = c.at_zero_load()
        assert a0 == pytest.approx(zero["a_over_R"][k], rel=rtol)
        assert d0 == pytest.approx(zero["d_over_R"][k], rel=rtol)
        checked += 1
    assert checked >= 5


def held_out_pairs(held):
    """(s, w) of each held-out march at two W/(mu R) where its curve forms."""
    out = []
    for j, s in enumerate(held.s_values):
        found = []
        for w in np.geomspace(1e-4, 30.0, 27):
            try:
                c = held.march_curve(j, w)
                c.pull_off_load_control()
                c.pull_off_displacement_control()
            except ValueError:
                continue
            found.append(w)
        if found:
            out += [(j, s, found[len(found) // 3]), (j, s, found[(2 * len(found)) // 3])]
    return out


def test_interpolated_pull_offs_match_held_out_marches(table, held):
    pairs = held_out_pairs(held)
    assert {round(s, 6) for _, s, _ in pairs} == {round(s, 6) for s in held.s_values}
    for j, s, w in pairs:
        ref = held.march_curve(j, w)
        c = table.curve(s, w)
        P_ref, _ = ref.pull_off_load_control()
        P, _ = c.pull_off_load_control()
        assert P / P_ref - 1 == pytest.approx(0, abs=0.01), (s, w)


def test_limits_are_loud(table):
    with pytest.raises(OutsideLoadTable, match="outside the table under load"):
        table.curve(200.0, 1.0)
    import contactst

    # W/(mu R) = 1e-7: the pull-off contacts are below the smallest marched
    with pytest.raises(OutsideLoadTable, match="no pull-off"):
        contactst.curve(W=1e-7, sigma=0.0, mu=1.0, R=1.0)


def test_just_off_the_grid_the_table_answers_what_it_answers_on_it(table):
    """s = 1 +- 0.1% at W/(mu R) = 0.1, where the march at s = 0.3 has no
    zero-load state (its contacts past a/R = 0.25 cannot be pulled): the
    pull-off scale takes over, and the curve agrees with the march's own."""
    P_on, _ = table.curve(1.0, 0.1).pull_off_load_control()
    for s in (0.999, 1.001):
        P, _ = table.curve(s, 0.1).pull_off_load_control()
        assert P == pytest.approx(P_on, rel=0.005)
