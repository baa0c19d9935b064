"""A sweep file's triads as CSV, for readers without HDF5, and as a small
HDF5 copy without the surface profiles and load curves, to ship or mail."""

from __future__ import annotations

import csv
import os
from pathlib import Path

import h5py
import numpy as np

from contactst._query.table import fingerprint

from .grid import ROLES, label_index

COLUMNS = ("s", "phi_deg", "a_over_R", "d_over_R", "W_over_muR", "W_over_sigma",
           "Gamma", "Gamma_work", "G_noise", "d_noise")


def export_csv(table: Path, out) -> int:
    """Write one row per contact size of every stored march (table marches
    only, not the held-out ones) to the open text stream `out`; return the
    number of rows.  The first columns are the grid's dimensions (s, then
    thickness and poisson where the sweep has them).  W_over_sigma is 'inf'
    at s = 0.  Plain CSV, header row
    first and no comment lines (numpy's and spreadsheets' readers differ on
    those); provenance stays in the HDF5 file's attributes."""
    try:
        f = h5py.File(table, "r")
    except OSError:
        raise ValueError(f"{table} is not a readable HDF5 file") from None
    w = csv.writer(out, lineterminator="\n")
    n = 0
    with f:
        if f.attrs.get("format") != "contactst-sweep":
            raise ValueError(f"{table} is not a contactst sweep file")
        params = [str(p) for p in f.attrs.get("parameters", ["s"])]
        w.writerow(params + list(COLUMNS[1:]))
        for _, g in sorted(f["marches"].items(), key=lambda kv: label_index(kv[0])):
            if "G" not in g:
                continue
            cols = {"phi_deg": np.degrees(g["phi"][()])}
            for k in COLUMNS[2:]:
                cols[k] = g[k][()]
            point = [repr(float(g.attrs[p])) for p in params]
            for i in range(cols["phi_deg"].size):
                if not np.isfinite(cols["W_over_muR"][i]):
                    continue
                w.writerow(point + [repr(float(cols[k][i])) for k in COLUMNS[1:]])
                n += 1
    return n


# The root attribute that marks a triads-only copy (the sweep will not resume
# it): the source file's content hash.
COPY_OF = "triads_only_of"


def export_triads_h5(table: Path, out: Path) -> int:
    """Write a copy of the sweep file `table` to `out` that keeps every
    attribute, /grid, /triads and, of every march (table and held-out), its
    attributes and its per-contact-size datasets (phi, a, d, W, Gamma, G,
    ...), but not the surface profiles or the load curves (two-dimensional
    datasets): what the query and the fit read, in about a fifteenth of the
    size for marches of 80 contact sizes.  The copy records its source's
    content hash (root attribute triads_only_of) and the sweep refuses to
    resume it.  Written to a
    temporary file and renamed, so `out` is never half written.  Returns the
    number of march groups copied."""
    table, out = Path(table), Path(out)
    try:
        src = h5py.File(table, "r")
    except OSError:
        raise ValueError(f"{table} is not a readable HDF5 file") from None
    if out.resolve() == table.resolve():
        src.close()
        raise ValueError("the copy must not overwrite its source")
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    n = 0
    try:
        with src, h5py.File(tmp, "w") as dst:
            if src.attrs.get("format") != "contactst-sweep":
                raise ValueError(f"{table} is not a contactst sweep file")
            for k, v in src.attrs.items():
                dst.attrs[k] = v
            dst.attrs[COPY_OF] = fingerprint(table)
            for name in ("grid", "triads"):
                if name in src:
                    src.copy(src[name], dst, name=name)
            for role in ROLES:
                if role not in src:
                    continue  # a file written before the role existed
                group = dst.create_group(role)
                for label, g in src.get(role, {}).items():
                    h = group.create_group(label)
                    for k, v in g.attrs.items():
                        h.attrs[k] = v
                    for k, ds in g.items():
                        if isinstance(ds, h5py.Dataset) and ds.ndim <= 1:
                            h.create_dataset(k, data=ds[()])
                    n += 1
        os.replace(tmp, out)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return n

