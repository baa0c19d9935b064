"""The sweep file (HDF5): layout, validation and atomic updates.

Layout (every quantity dimensionless; lengths over R, W over mu R or sigma,
Gamma over mu R^3, loads over mu R^2)::

    /                       attrs: format = "contactst-sweep", format_version,
                            sweep_spec (JSON: grid, a_max, solver and mesh
                            options), parameters (names of the grid's
                            dimensions), definitions, units, contactst_version,
                            git_commit, library versions, created, updated
    /grid/s                 (n_s,) the grid's s values, in order
    /grid/holdout_s         s of the held-out marches (may be empty)
    /grid/thickness, /grid/poisson, /grid/holdout_thickness, /grid/holdout_poisson
                            the values of the grid's further dimensions, when
                            it has them (h/R of a layer on a rigid base, inf:
                            the half-space; the small-strain Poisson's ratio);
                            the grid is every combination, s varying slowest
    /marches/<NNN>_s=<s>[_thickness=<h>][_poisson=<nu>]
                            one group per finished grid point
        attrs: the point's parameters (s[, thickness][, poisson]),
               status ("complete" | "partial" | "failed"), failure,
               wall_time [s], peak_memory [bytes: the worker's peak
               resident memory during the march], started, finished, host,
               pid, n_dofs,
               domain_radius, solver_options (JSON), contactst_version, git_commit
        phi, a_over_R, area, d_over_R, d_raw, d_noise, W_over_muR,
        W_over_sigma, Gamma, Gamma_work, G, G_noise, newton_iterations,
        factorizations              (n_sizes,)
        tip_states                  (n_sizes,) how many of the states behind
                                    each size were accepted with cells at
                                    the contact line failing the fold guard
                                    (SolverOptions.tip_rings; absent in
                                    files written before it: zeros)
        load_delta, load_P          (n_sizes,)  loading curve
        unload_delta, unload_P      (n_sizes, k) unloading curves (k = 0: grown
                                    at zero load, no unloading)
        profiles_r, profiles_z      (n_sizes, m) unloaded surface profiles
    /triads/contact_radius  (N, 3) a/R, W/(mu R), W/sigma   attrs: columns
    /triads/depth           (N, 3) d/R, W/(mu R), W/sigma   attrs: columns
    /triads/parameters      (N, P) the point each row came from (columns:
                            the root's `parameters`, s first)
    /triads/phi_deg         (N,)   contact-line polar angle of each row
    /holdout/<NNN>_s=<s>    held-out marches, laid out as /marches (not in
                            the triads): s between the grid's, on a mesh
                            shifted by half a ring, to test the query
    /seam/<NNN>_s=<s>       a grid grown with growth 'auto' across the s where
                            it changes procedure: the points at that s once
                            more, grown by loading (to a size or two past
                            the equator), laid out
                            as /marches (not in the triads): the side of the
                            seam below it (SweepSpec.seam_points)

W/sigma is +inf at s = 0 (IEEE infinity).  The triads are rebuilt from the
march groups at every update, so they always match them.

Atomicity: every update copies the file, changes the copy and renames it over
the original (os.replace), so the file on disk is always a complete, valid
sweep file, whatever kills the writer.  Only the parent process writes.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import h5py
import numpy as np

from contactst.solver.records import STORED

from . import provenance
from .grid import AXES, PARAMETERS, ROLES, Job, SweepSpec, label_index

FORMAT = "contactst-sweep"
FORMAT_VERSION = 1

DEFINITIONS = {
    "s": "sigma/(mu R)",
    "a_over_R": "contact radius a over sphere radius R (unloaded equilibrium)",
    "d_over_R": "depth of the sphere's lowest point below the undeformed surface, over R",
    "W_over_muR": "work of adhesion W over mu R: equilibrium W = G = dGamma/dA",
    "W_over_sigma": "work of adhesion over surface tension (inf at s = 0)",
    "phi": "polar angle of the contact line on the sphere, rad (deg in /triads/phi_deg)",
    "area": "contact area on the sphere over R^2, 2 pi (1 - cos phi)",
    "Gamma": "stored energy U_E + sigma (A_gel - A_gel,0) of the unloaded state, over mu R^3",
    "Gamma_work": "load/unload work integral (eq 10), over mu R^3; the energy check, "
                  "NaN at sizes it skips (solver option energy_check_every)",
    "G": "energy release rate dGamma/dA over mu R",
    "load_delta": "sphere displacement delta over R on the loading curve",
    "load_P": "load P over mu R^2 on the loading curve",
}

class StoreError(Exception):
    """The output file cannot be used (foreign, corrupt, or another sweep's)."""


def open_for_sweep(path: Path, spec: SweepSpec, overwrite: bool = False) -> set[str]:
    """Make `path` a sweep file of `spec`; return the labels already done.

    A missing file is created.  An existing one must be a contactst sweep file
    of the same spec (same grid, contact range and solver options), else it
    is refused untouched, unless `overwrite` (then it is replaced by an empty
    sweep file of the new spec; a file of the same spec is resumed, never
    wiped).  Marches stored as 'failed' (an exception, no data: out of
    memory, say) are not done: a rerun tries them again; 'partial' ones are
    kept (a march that stops early stops at the same place when rerun)."""
    path = Path(path)
    _remove_stale_temporaries(path)
    if path.exists():
        stored_spec, done = _inspect(path)
        if stored_spec == spec.as_dict():
            return done
        if not overwrite:
            raise StoreError(f"{path} holds a different sweep: " + _spec_difference(
                stored_spec, spec.as_dict()) + ". Choose another output file, or pass "
                "--overwrite to replace it.")
    _replace(path, lambda f: _initialise(f, spec), start_empty=True)
    return set()


class SweepLock:
    """An exclusive lock on a sweep file for the length of a run, so that two
    sweeps cannot both copy-and-replace it and lose each other's marches.
    (flock on a side file: released by the kernel when the process dies.)"""

    def __init__(self, path: Path):
        self.path = Path(path).with_name(f".{Path(path).name}.lock")
        self._fh = None

    def __enter__(self):
        import fcntl

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.path, "w")
        try:
            fcntl.flock(self._fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._fh.close()
            raise StoreError(f"another sweep is writing {self.path.name[1:-5]} "
                             f"(lock {self.path}); wait for it or use another output file") from None
        return self

    def __exit__(self, *exc):
        import fcntl

        fcntl.flock(self._fh, fcntl.LOCK_UN)
        self._fh.close()
        self.path.unlink(missing_ok=True)
        return False


def write_march(path: Path, job: Job, record: dict) -> None:
    """Add one finished march (a record from runner.run_point) atomically."""

    def update(f: h5py.File) -> None:
        if job.label in f:
            del f[job.label]
        g = f.create_group(job.label)
        for k, v in job.point.items():
            g.attrs[k] = v
        for k in ("status", "wall_time", "started", "finished", "host", "pid"):
            g.attrs[k] = record[k]
        if record.get("peak_memory") is not None:
            g.attrs["peak_memory"] = record["peak_memory"]
        g.attrs["failure"] = record["failure"] or ""
        for k, v in provenance.software().items():
            g.attrs[k] = v
        result = record["result"]
        if result is not None:
            g.attrs["n_dofs"] = result.n_dofs
            g.attrs["domain_radius"] = result.options["domain_radius"]
            g.attrs["solver_options"] = json.dumps(result.options, sort_keys=True)
            for name in STORED:
                g.create_dataset(name, data=np.asarray(getattr(result, name)))
        _rebuild_triads(f)
        f.attrs["updated"] = provenance.now()

    _replace(path, update)


def read_status(path: Path) -> list[dict]:
    """One dict per stored grid point: label, parameters, status, failure, wall time."""
    out = []
    with h5py.File(path, "r") as f:
        groups = [(role, label, g) for role in ROLES
                  for label, g in f.get(role, {}).items()]
        for role, label, g in groups:
            row = {"label": f"{role}/{label}", "role": role, "status": str(g.attrs["status"]),
                   "failure": str(g.attrs["failure"]), "wall_time": float(g.attrs["wall_time"]),
                   "peak_memory": int(g.attrs["peak_memory"]) if "peak_memory" in g.attrs
                   else None,
                   "n_sizes": int(g["phi"].shape[0]) if "phi" in g else 0}
            row.update({k: float(g.attrs[k]) for k in _parameters(f)})
            out.append(row)
    return out


def read_march(path: Path, label: str):
    """A stored march as the MarchResult it was written from (solver/records.py):
    every dataset under its own name; the fixed-contact curves' tension part
    empty where the file has none (files written before it existed)."""
    from contactst.solver.records import MarchResult

    with h5py.File(path, "r") as f:
        if label not in f or "phi" not in f[label]:
            raise StoreError(f"{path} has no finished march {label!r}")
        g = f[label]
        n = g["phi"].shape[0]
        data = {name: g[name][()] for name in STORED if name in g
                and name not in ("W_over_muR", "W_over_sigma")}
        for name in ("tension_delta", "tension_P"):
            data.setdefault(name, np.zeros((n, 0)))
        options = json.loads(str(g.attrs["solver_options"]))
        h = float(g.attrs.get("thickness", np.inf))
        return MarchResult(s=float(g.attrs["s"]), n_dofs=int(g.attrs["n_dofs"]), options=options,
                           wall_time=float(g.attrs["wall_time"]),
                           failure=str(g.attrs["failure"]) or None,
                           thickness=None if np.isinf(h) else h,
                           poisson=float(g.attrs.get("poisson", 0.5)), **data)


# --- internals ---------------------------------------------------------------

def _initialise(f: h5py.File, spec: SweepSpec) -> None:
    f.attrs["format"] = FORMAT
    f.attrs["format_version"] = FORMAT_VERSION
    f.attrs["sweep_spec"] = spec.to_json()
    f.attrs["parameters"] = list(spec.parameters)
    f.attrs["definitions"] = json.dumps(DEFINITIONS, sort_keys=True)
    f.attrs["units"] = ("dimensionless: lengths over R, W over mu R (W_over_muR) or sigma "
                        "(W_over_sigma), energies over mu R^3, loads over mu R^2, angles in "
                        "rad unless named _deg; wall_time in seconds")
    for k, v in provenance.software().items():
        f.attrs[k] = v
    f.attrs["created"] = provenance.now()
    f.attrs["updated"] = f.attrs["created"]
    grid = f.create_group("grid")
    grid.create_dataset("s", data=np.asarray(spec.s_values, float))
    for role in ROLES:
        f.create_group(role)
    f["grid"].create_dataset("holdout_s", data=np.asarray(spec.holdout_s, float))
    for a in AXES:
        if a in spec.parameters:
            grid.create_dataset(a, data=np.asarray(getattr(spec, f"{a}_values"), float))
            grid.create_dataset(f"holdout_{a}", data=np.asarray(getattr(spec, f"holdout_{a}"),
                                                                float))
    _rebuild_triads(f)


def _parameters(f: h5py.File) -> tuple[str, ...]:
    """The file's grid dimensions (files written before there were others: s)."""
    return tuple(str(p) for p in f.attrs.get("parameters", PARAMETERS))


def _rebuild_triads(f: h5py.File) -> None:
    names = _parameters(f)
    a_rows, d_rows, params, phis = [], [], [], []
    for _, g in sorted(f["marches"].items(), key=lambda kv: label_index(kv[0])):
        if "G" not in g:
            continue
        W_mu, W_sig = g["W_over_muR"][()], g["W_over_sigma"][()]
        ok = np.isfinite(W_mu)
        n = int(ok.sum())
        a_rows.append(np.column_stack([g["a_over_R"][()][ok], W_mu[ok], W_sig[ok]]))
        d_rows.append(np.column_stack([g["d_over_R"][()][ok], W_mu[ok], W_sig[ok]]))
        params.append(np.tile([float(g.attrs[k]) for k in names], (n, 1)))
        phis.append(np.degrees(g["phi"][()][ok]))

    def stack(rows, width):
        return np.vstack(rows) if rows else np.empty((0, width))

    if "triads" in f:
        del f["triads"]
    t = f.create_group("triads")
    for name, rows, first in (("contact_radius", a_rows, "a_over_R"), ("depth", d_rows, "d_over_R")):
        ds = t.create_dataset(name, data=stack(rows, 3))
        ds.attrs["columns"] = [first, "W_over_muR", "W_over_sigma"]
    ds = t.create_dataset("parameters", data=stack(params, len(names)))
    ds.attrs["columns"] = list(names)
    t.create_dataset("phi_deg", data=np.concatenate(phis) if phis else np.empty(0))


def _inspect(path: Path) -> tuple[dict, set[str]]:
    """The stored spec (normalised) and done labels of a sweep file;
    StoreError if it is not one or cannot be read."""
    try:
        f = h5py.File(path, "r")
    except OSError as err:
        raise StoreError(f"{path} exists and is not a readable HDF5 file ({err}); "
                         "refusing to touch it") from None
    with f:
        if f.attrs.get("format") != FORMAT or "sweep_spec" not in f.attrs:
            raise StoreError(f"{path} is an HDF5 file but not a contactst sweep file; "
                             "refusing to touch it")
        if "triads_only_of" in f.attrs:
            raise StoreError(f"{path} is a triads-only copy of a sweep file (contactst export "
                             "--hdf5): it has no profiles or load curves, so it is not resumed; "
                             "run the sweep on a new file, or on the full one it was made from")
        try:
            version = int(f.attrs.get("format_version", -1))
            # Read back through SweepSpec, so an option added to the solver
            # since the file was written counts as its default (which keeps
            # the old behaviour), not as a difference.
            spec = SweepSpec.from_json(str(f.attrs["sweep_spec"])).as_dict()
        except (KeyError, TypeError, ValueError) as err:
            raise StoreError(f"{path}: its format_version or sweep_spec attribute cannot be "
                             f"read ({type(err).__name__}: {err}); refusing to touch it") from None
        if version != FORMAT_VERSION:
            raise StoreError(f"{path} has sweep format version {version}; this contactst "
                             f"writes version {FORMAT_VERSION}")
        done = {f"{role}/{name}" for role in ROLES
                for name, g in f.get(role, {}).items() if g.attrs.get("status") != "failed"}
    return spec, done


def _spec_difference(old: dict, new: dict) -> str:
    diffs = []
    for key in sorted(set(old) | set(new)):
        a, b = old.get(key), new.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            for sub in sorted(set(a) | set(b)):
                if a.get(sub) != b.get(sub):
                    diffs.append(f"{key}.{sub}: file {a.get(sub)!r}, now {b.get(sub)!r}")
        elif a != b:
            diffs.append(f"{key}: file {a!r}, now {b!r}")
    return "; ".join(diffs) or "the specs differ"


def _temporary(path: Path) -> Path:
    return path.with_name(f".{path.name}.{os.getpid()}.tmp")


def _remove_stale_temporaries(path: Path) -> None:
    for p in path.parent.glob(f".{path.name}.*.tmp"):
        try:
            pid = int(p.name.rsplit(".", 2)[-2])
        except ValueError:
            continue
        if not _alive(pid):
            p.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _replace(path: Path, update, start_empty: bool = False) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _temporary(path)
    if not start_empty and not path.exists():
        raise StoreError(f"{path} disappeared during the sweep; nothing was written")
    try:
        if not start_empty:
            shutil.copyfile(path, tmp)
        else:
            tmp.unlink(missing_ok=True)
        with h5py.File(tmp, "a" if not start_empty else "w") as f:
            update(f)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as err:  # disk full, read-only directory, ...
        raise StoreError(f"cannot write {path}: {err}") from None
    finally:
        tmp.unlink(missing_ok=True)
    try:
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError:
        pass
