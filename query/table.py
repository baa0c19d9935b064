"""A sweep file's triads as plain arrays, and where the shipped table lives."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from .interpolant import ABOVE, AXIS_DEFAULTS, BELOW, table_axis  # the half-space's thickness and nu

SHIPPED_TABLE = "contactst-table.h5"
# The shipped tables over a further parameter (triads-only copies of the
# `thickness` and `poisson` presets' sweeps: make axis-tables).
SHIPPED_AXIS_TABLES = {"thickness": "contactst-thickness-table.h5",
                       "poisson": "contactst-poisson-table.h5"}
# On a compressible gel the no-slip contact remembers how it was made: the
# march's first contact, of radius a_seed, is bonded at once, and the
# contact grown from it carries that seed's tangential displacements until
# it has grown well past it (on an incompressible gel a normal load moves
# no surface point sideways, and there is nothing to remember).  At nu =
# 0.3, s = 0 the depth is 9% off where it settles at a_seed, 0.4% at 2
# a_seed and 0.2% at 2.5 a_seed, the same with a_seed halved
# (benchmarks/seed_memory.py), so rows below SEED_MEMORY a_seed of a
# compressible march are not table rows.
SEED_MEMORY = 2.5


@dataclass(frozen=True)
class Marches:
    """Rows of one or more marches: every array has one entry per contact size."""

    s: np.ndarray           # s = sigma/(mu R) of the march the row belongs to
    W_over_muR: np.ndarray
    d_over_R: np.ndarray
    a_over_R: np.ndarray
    phi_deg: np.ndarray
    thickness: np.ndarray = field(default=None)  # h/R of the march's layer (inf: half-space)
    poisson: np.ndarray = field(default=None)    # the gel's Poisson's ratio
    branch: np.ndarray = field(default=None)     # BELOW or ABOVE the growth seam (interpolant)

    def __post_init__(self):
        for name, default in AXIS_DEFAULTS.items():
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.full(self.s.shape, default))
        if self.branch is None:
            object.__setattr__(self, "branch", np.full(self.s.shape, BELOW))

    def __len__(self) -> int:
        return self.s.size

    def select(self, mask: np.ndarray) -> "Marches":
        return Marches(*(getattr(self, k)[mask] for k in self.__dataclass_fields__))


def shipped_table(axis: str = "") -> Path:
    """The table installed with contactst (data/ in the source tree): the
    half-space's, or with `axis` ('thickness', 'poisson') the one over it."""
    name = SHIPPED_AXIS_TABLES[axis] if axis else SHIPPED_TABLE
    return Path(str(resources.files("contactst.data").joinpath(name)))


def off_half_space(name: str, value) -> bool:
    """Whether a layer thickness or Poisson's ratio (None or NaN: not given)
    is anywhere other than the half-space's own (inf, 0.5: AXIS_DEFAULTS)."""
    if value is None:
        return False
    v = np.asarray(value, float)
    return bool(np.any(~np.isnan(v) & (v != AXIS_DEFAULTS[name])))


def default_table(thickness=None, poisson=None) -> Path:
    """The shipped table a query without --table reads: over h/R where a
    layer's thickness (other than inf) is given, over nu where a Poisson's
    ratio (other than 0.5) is, else the half-space's; a ValueError for both
    (no table spans both)."""
    layer, compressible = off_half_space("thickness", thickness), off_half_space("poisson", poisson)
    if layer and compressible:
        raise ValueError("no shipped table spans both a layer's thickness and Poisson's ratio: "
                         "give one of them")
    return shipped_table("thickness" if layer else "poisson" if compressible else "")


def fingerprint(path: Path) -> str:
    """Content hash of a table file: the key of the query's cache."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()[:20]


def _open_sweep(path: Path):
    """The sweep file open for reading (h5py.File), or a ValueError saying why not."""
    import h5py

    try:
        f = h5py.File(path, "r")
    except OSError as err:
        raise ValueError(f"{path} is not a readable HDF5 file ({err})") from None
    if f.attrs.get("format") != "contactst-sweep":
        f.close()
        raise ValueError(f"{path} is not a contactst sweep file")
    return f


def table_parameters(attrs) -> list[str]:
    """The dimensions of a sweep file from its root attributes: ['s'], or
    ['s', 'thickness'], ['s', 'poisson'], ..."""
    return [_attr(p) for p in attrs.get("parameters", ["s"])]


def require_s_only(path: Path, attrs, what: str = "this reader") -> None:
    """A ValueError for a sweep over more than s (layers, Poisson's ratio),
    from the file's root attributes, where `what` reads tables over s alone
    (the incompressible half-space)."""
    params = table_parameters(attrs)
    if list(params) != ["s"]:
        raise ValueError(f"{path} is a sweep over ({', '.join(params)}); {what} reads tables "
                         "over s alone (the incompressible half-space)")


def _attr(value):
    """An HDF5 attribute as a plain Python value (str, number, list)."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray):
        return [_attr(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def provenance(path: Path) -> dict:
    """The sweep file's own attributes (contactst version, git commit,
    library versions, the sweep's specification, dates) as plain values."""
    with _open_sweep(path) as f:
        return {k: _attr(v) for k, v in f.attrs.items()}


def stored_marches(path: Path, groups=("marches",), names=None, attrs: bool = False,
                   axes: bool = False) -> list[dict]:
    """Every finished march (one with G) of the sweep file's `groups`, in
    grid order, as a dict of its datasets (all, or only `names`) plus its
    's' and 'group' (and, with `attrs`, its group's attributes under
    'attrs').  A file over more than s is read only with `axes`, which adds
    each march's 'thickness' and 'poisson' (AXIS_DEFAULTS where the file
    does not span them).  A ValueError if the file is not a readable contactst sweep
    file.  The one reader of march groups; h5py is imported here, not at
    the top, so that a query starts fast."""
    import h5py

    out = []
    with _open_sweep(path) as f:
        if not axes:
            require_s_only(path, f.attrs)
        for group in groups:
            # groups in grid order: their names start with the grid index (as
            # sweep.grid.label_index reads them; not imported, because
            # contactst._sweep pulls in the solver)
            for _, g in sorted(f.get(group, {}).items(),
                               key=lambda kv: int(kv[0].split("_", 1)[0])):
                if "G" not in g:
                    continue  # a failed march: no rows
                keys = [k for k in g if isinstance(g[k], h5py.Dataset)] if names is None else names
                m = {k: g[k][()] for k in keys} | {"s": float(g.attrs["s"]), "group": group}
                if axes:
                    m |= {name: float(g.attrs.get(name, default))
                          for name, default in AXIS_DEFAULTS.items()}
                if attrs:
                    m["attrs"] = {k: _attr(v) for k, v in g.attrs.items()}
                out.append(m)
    return out


def file_axis(path: Path) -> str:
    """The further parameter a sweep file's table spans ('' for none): the
    rule of interpolant.table_axis, read from its marches' attributes."""
    from types import SimpleNamespace

    ms = stored_marches(path, ("marches",), names=(), axes=True)
    return table_axis(SimpleNamespace(**{name: np.array([m[name] for m in ms])
                                         for name in AXIS_DEFAULTS}))


def _seed_radius(attrs: dict) -> float:
    """a/R of a march's first contact, from its solver options."""
    import json

    try:
        return float(json.loads(attrs["solver_options"])["a_seed"])
    except (KeyError, TypeError, ValueError):
        raise ValueError("a march of a compressible gel without its solver options' a_seed: "
                         "the rows it remembers cannot be told apart") from None


SEAM_GROUP = "seam"  # the loading marches at the growth seam's s (sweep.grid.seam_points)


def read_marches(path: Path, group: str = "marches") -> Marches:
    """The rows of every march in `group` ('marches': the table; 'holdout':
    the held-out marches) with a finite W, in grid order, with each row's
    layer thickness h/R and Poisson's ratio; on a compressible gel from
    SEED_MEMORY times the march's first contact on.

    The table's rows also include those of its /seam marches, if it has
    any: the loading marches at the s where growth 'auto' changes
    procedure.  Those and the rows below their s are the BELOW branch, the
    others the ABOVE one (interpolant: the growth seam)."""
    cols = {k: [] for k in ("s", "W_over_muR", "d_over_R", "a_over_R", "phi_deg", "branch",
                            *AXIS_DEFAULTS)}
    groups = (group, SEAM_GROUP) if group == "marches" else (group,)
    stored = stored_marches(path, groups, ("W_over_muR", "d_over_R", "a_over_R", "phi"),
                            attrs=True, axes=True)
    seam = [m["s"] for m in stored if m["group"] == SEAM_GROUP]
    seam_s = min(seam) if seam else np.inf
    for m in stored:
        W, d, a = m["W_over_muR"], m["d_over_R"], m["a_over_R"]
        # a row is usable only with all three finite and positive: one NaN
        # would spoil the whole spline
        ok = np.isfinite(W) & (W > 0) & np.isfinite(d) & (d > 0) & np.isfinite(a) & (a > 0)
        if m["poisson"] < 0.5:
            ok &= a >= SEED_MEMORY * _seed_radius(m["attrs"])
        cols["s"].append(np.full(int(ok.sum()), m["s"]))
        cols["W_over_muR"].append(W[ok])
        cols["d_over_R"].append(d[ok])
        cols["a_over_R"].append(a[ok])
        cols["phi_deg"].append(np.degrees(m["phi"][ok]))
        above = m["group"] != SEAM_GROUP and m["s"] >= seam_s
        cols["branch"].append(np.full(int(ok.sum()), ABOVE if above else BELOW))
        for name in AXIS_DEFAULTS:
            cols[name].append(np.full(int(ok.sum()), m[name]))
    if not cols["s"] or not sum(c.size for c in cols["s"]):
        raise ValueError(f"{path} has no finished marches in /{group}")
    return Marches(**{k: np.concatenate(v) for k, v in cols.items()})
