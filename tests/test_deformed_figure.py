"""The deformed-gel figure: its snapshot sits on the model's geometry, and it draws."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from contactst.figures import deformed  # noqa: E402


@pytest.fixture(scope="module")
def snap():
    return deformed.snapshot(1.0, 20.0, "loading", mesh_ratio=1.3)


def test_the_contact_line_is_on_the_sphere_and_on_the_gel(snap):
    c = deformed.contact_point(snap)
    # the contact point lies on the sphere (centre at z = 1 - delta) by construction;
    # a node of the deformed gel must sit there too: the contact line is a mesh node
    gap = np.min(np.hypot(*(snap.points - c).T))
    assert gap < 1e-9
    assert np.hypot(c[0], c[1] - (1 - snap.delta)) == pytest.approx(1.0)


def test_the_figure_draws(snap, tmp_path):
    from contactst.figures.style import save_png

    path = save_png(deformed.fig_deformed([snap]), tmp_path / "d.png", 50)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
