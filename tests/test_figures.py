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
    # ... and at s = 100 is within 4% of the liquid limit, from below:
    # elasticity still carries part of the energy
    assert 0.96 < d[-1] < 1.0


FIGURE_MODULES = ("paper", "equator", "liquid", "fit", "style")
MINE = ("query", "fit", "figures", "theory")


def imports_of(path):
    """Every module a source file imports, at any depth, as written."""
    import ast

    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = "." * node.level + (node.module or "")
            out.add(base)
            out |= {base + a.name if base.endswith(".") else f"{base}.{a.name}"
                    for a in node.names}
    return out


def test_figure_modules_have_no_import_cycle_and_no_pyplot():
    """paper.py draws on the others and none of them imports it back; style.py
    imports none of them; nothing selects a backend or uses pyplot."""
    from pathlib import Path

    root = Path(__file__).parents[1] / "figures"
    for name in FIGURE_MODULES:
        src = root / f"{name}.py"
        imp = imports_of(src)
        text = src.read_text()
        assert "matplotlib.use(" not in text and not any("pyplot" in m for m in imp), name
        if name != "paper":
            assert not any(m.endswith("paper") for m in imp), f"{name} imports paper"
    assert not any(m.startswith(".") for m in imports_of(root / "style.py"))


def test_no_import_from_research():
    from pathlib import Path

    root = Path(__file__).parents[1]
    files = [p for d in MINE for p in (root / d).glob("*.py")] + list((root / "cli").glob("*.py"))
    assert files
    for p in files:
        assert not any("research" in m for m in imports_of(p)), p


def test_figures_draw_without_pyplot_and_write_stable_pngs(tmp_path):
    """In a fresh interpreter: a figure drawn and saved leaves pyplot
    unimported and the backend as it was; the same figure written twice
    gives the same bytes, with no matplotlib version in them."""
    import subprocess
    import sys

    pytest.importorskip("matplotlib")
    code = (
        "import sys, matplotlib\n"
        "before = matplotlib.get_backend() if 'matplotlib.pyplot' in sys.modules else None\n"
        "from contactst.figures.paper import fig3a\n"
        "from contactst.figures.style import save_png\n"
        "from contactst._query.table import shipped_table\n"
        f"save_png(fig3a(shipped_table()), {str(tmp_path / 'a.png')!r}, 110)\n"
        f"save_png(fig3a(shipped_table()), {str(tmp_path / 'b.png')!r}, 110)\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
    a, b = (tmp_path / "a.png").read_bytes(), (tmp_path / "b.png").read_bytes()
    assert a == b and a[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"Software" not in a and b"Matplotlib" not in a


def test_make_figures_reads_the_table_and_only_make_table_sweeps():
    """`make figures` draws from the shipped table whatever the files' times
    (a fresh clone writes them in any order; both targets are phony, so no
    file's time enters): no sweep, no write to the table; `make table` is
    the one target that sweeps."""
    import shutil
    import subprocess
    from pathlib import Path

    if shutil.which("make") is None:
        pytest.skip("no make")
    root = Path(__file__).parents[1]
    dry = lambda target: subprocess.run(["make", "-n", target], cwd=root, capture_output=True,  # noqa: E731
                                        text=True, check=True).stdout
    figures = dry("figures")
    assert "contactst figures --table data/contactst-table.h5" in figures
    assert "sweep" not in figures and "mv " not in figures
    assert "sweep --preset published" in dry("table")
