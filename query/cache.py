"""The query's interpolation grid, built once per table and kept on disk.

Key: a content hash of the table file and of the code that builds the grid
(the interpolant and the closed forms), so a changed table or a changed
method never reads a stale grid.  Location:
$CONTACTST_CACHE_DIR, else $XDG_CACHE_HOME/contactst, else
~/.cache/contactst.  A cache that cannot be written is skipped (the grid is
then built at every call, about a second)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .interpolant import GRID_U, GRID_V, KAPPA, Grid, Interpolant, build_grid
from .table import fingerprint, read_marches

CACHE_VERSION = f"2-{GRID_U}x{GRID_V}-kappa={KAPPA:g}"


def _code_hash() -> str:
    import hashlib

    from contactst.theory import closed_forms

    from . import interpolant

    h = hashlib.sha256()
    for mod in (interpolant, closed_forms):
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()[:10]


def cache_dir() -> Path:
    if os.environ.get("CONTACTST_CACHE_DIR"):
        return Path(os.environ["CONTACTST_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "contactst"


def load_interpolant(table: Path, use_cache: bool = True) -> Interpolant:
    table = Path(table)
    if not table.is_file():
        raise ValueError(f"table {table} does not exist")
    key = f"{fingerprint(table)}-{_code_hash()}-{CACHE_VERSION}"
    path = cache_dir() / f"grid-{key}.npz"
    if use_cache and path.is_file():
        try:
            with np.load(path) as z:
                return Interpolant(Grid(**{k: z[k] for k in Grid.__dataclass_fields__}))
        except Exception:  # noqa: BLE001 - any unreadable cache (empty, truncated zip): rebuild
            pass
    grid = build_grid(read_marches(table))
    if use_cache:
        _save(path, grid)
    return Interpolant(grid)


def _save(path: Path, grid: Grid) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp.npz")
        with open(tmp, "wb") as fh:
            np.savez(fh, **grid.arrays())
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError:
        pass
