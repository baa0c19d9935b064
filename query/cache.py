"""The query's interpolation grid: shipped beside the table, or built once
per table and kept on disk.

Building the grid (the spline evaluated on GRID_U x GRID_V
points, query/interpolant.py) takes seconds, so it is looked for first in a
grid file beside the table (`<table>.grid.npz`: `make table` and `make
query-grid` write data/contactst-table.grid.npz for the shipped table), then
in the user's cache, and built only when neither matches.  Both are keyed by
a content hash of the table file and of the code that builds the grid (the
interpolant and the closed forms), so a changed table or a changed method
never reads a stale grid.  The cache's location: $CONTACTST_CACHE_DIR, else
$XDG_CACHE_HOME/contactst, else ~/.cache/contactst.  A cache that cannot be
written is skipped (the grid is then built at every call).

Run as a module it writes the grid file of a table:

    python -m contactst._query.cache TABLE [-o GRID_FILE]
"""

from __future__ import annotations

import hashlib
import io
import os
import sys
import zipfile
from pathlib import Path

import numpy as np

from contactst.theory import closed_forms

from . import interpolant
from . import table as rows
from .interpolant import GRID_U, GRID_V, KAPPA, Grid, Interpolant, build_grid
from .table import fingerprint, read_marches

CACHE_VERSION = f"3-{GRID_U}x{GRID_V}-kappa={KAPPA:g}"
GRID_SUFFIX = ".grid.npz"


def code_hash() -> str:
    """Hash of the source of the code the grid's numbers depend on."""
    h = hashlib.sha256()
    # rows: which rows of a march are table rows (read_marches)
    for mod in (interpolant, closed_forms, rows):
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()[:10]


def grid_key(table: Path) -> str:
    """What a stored grid must have been made from: the table's content hash,
    the code's hash and the grid's layout."""
    return f"{fingerprint(table)}-{code_hash()}-{CACHE_VERSION}"


def cache_dir() -> Path:
    if os.environ.get("CONTACTST_CACHE_DIR"):
        return Path(os.environ["CONTACTST_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "contactst"


def grid_file(table: Path) -> Path:
    """Where a table's own grid file sits: beside it, `<name>.grid.npz`."""
    table = Path(table)
    return table.with_name(table.stem + GRID_SUFFIX)


def load_interpolant(table: Path, use_cache: bool = True, on_build=None) -> Interpolant:
    """The interpolant of a sweep file: from its grid file or the cache when
    their key matches (`use_cache`), else built (and cached).  `on_build`,
    if given, is called with the table's path just before a build (seconds
    per value of a further parameter): a hook to say so."""
    table = Path(table)
    if not table.is_file():
        raise ValueError(f"table {table} does not exist")
    if use_cache:
        key = grid_key(table)
        path = cache_dir() / f"grid-{key}.npz"
        for candidate in (grid_file(table), path):
            grid = read_grid(candidate, key)
            if grid is not None:
                return Interpolant(grid)
    if on_build is not None:
        on_build(table)
    grid = build_grid(read_marches(table))
    if use_cache:
        _save(path, grid, key)
    return Interpolant(grid)


def read_grid(path: Path, key: str | None = None) -> Grid | None:
    """The Grid stored at `path`, or None if there is none, it is unreadable
    (empty, truncated) or it was made for another key."""
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            if key is not None and ("key" not in z.files or str(z["key"]) != key):
                return None
            return Grid(**{k: z[k] for k in Grid.__dataclass_fields__})
    except Exception:  # noqa: BLE001 - any unreadable file (empty, truncated zip): not used
        return None


def write_grid(path: Path, grid: Grid, key: str) -> None:
    """The grid as an .npz file whose bytes depend only on its arrays and key
    (stored entries, fixed timestamps, fixed order), so that writing the same
    grid again leaves the file byte for byte as it was."""
    arrays = grid.arrays() | {"key": np.array(key)}
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())


def write_grid_file(table: Path, out: Path | None = None) -> Path:
    """Build a table's grid and write it beside the table (or to `out`)."""
    table = Path(table)
    out = Path(out) if out is not None else grid_file(table)
    grid = build_grid(read_marches(table))
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    write_grid(tmp, grid, grid_key(table))
    os.replace(tmp, out)
    return out


def _save(path: Path, grid: Grid, key: str) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp.npz")
        write_grid(tmp, grid, key)
        os.replace(tmp, path)
    except OSError:
        pass


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python -m contactst._query.cache",
                                 description="Write the query grid file of a sweep table.")
    ap.add_argument("table", type=Path)
    ap.add_argument("-o", "--out", type=Path, default=None,
                    help="grid file (default: beside the table, <name>.grid.npz)")
    args = ap.parse_args(argv)
    try:
        out = write_grid_file(args.table, args.out)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
