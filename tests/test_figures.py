"""The figures render from the shipped table, and the claims they carry hold
on the query surface behind them (theory as the oracle)."""

import numpy as np
import pytest

from contactst._query.cache import load_interpolant
from contactst._query.table import shipped_table
from contactst.theory import jkr_depth_from_w


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("CONTACTST_CACHE_DIR", str(tmp_path / "cache"))


def test_all_figures_render(tmp_path):
    pytest.importorskip("matplotlib")
    from contactst.figures.paper import FIGURES, make_all

    written = make_all(shipped_table(), tmp_path)
    # the shipped table reaches past the equator (rolling from s = 2 up) and
    # has marches at s >= 20, so the continuity and liquid-limit figures are
    # drawn too
    assert [p.stem for p in written] == list(FIGURES) + ["equator", "liquid"]
    for p in written:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000


def test_fig4a_claim_depth_rises_from_jkr_to_the_liquid_limit():
    """Paper, Fig 4a: at W/sigma = 1, d/R follows JKR as s -> 0 and rises
    to the liquid limit d/R = W/sigma = 1 as s grows."""
    interp = load_interpolant(shipped_table())
    s = np.geomspace(2e-3, 100, 80)
    d, _, code, _ = interp.evaluate(s, s)  # W/(mu R) = s at W/sigma = 1
    assert np.all(code == 0)
    assert np.all(np.diff(d) > 0)
    assert d[0] == pytest.approx(jkr_depth_from_w(s[0]), rel=0.05)
    # ... and at s = 100 is within 4% of the liquid limit (the tolerance of
    # issue 6's liquid-limit must-show), from below: elasticity still
    # carries part of the energy
    assert 0.96 < d[-1] < 1.0
