"""Reading measured beads: a CSV file into plain arrays (SI units).

Columns (header names are case-insensitive; aliases in brackets):

    R (radius)                    sphere radius
    d (depth)                     indentation depth, optional if a is given
    a (contact_radius)            contact radius, optional if d is given
    d_err (d_sd, d_unc)           standard uncertainty of d (same units), optional
    a_err (a_sd, a_unc)           standard uncertainty of a, optional
    gel                           label: beads with the same label share a gel
    E (youngs_modulus) or mu (shear_modulus)   the gel's modulus in Pa, optional
                                  (else given on the command line)

Lengths are metres unless `units` says otherwise.  Lines starting with '#'
are comments.  An empty cell in d or a means "not measured"."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from contactst._query.answer import check_column, check_value

LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "nm": 1e-9}
ALIASES = {
    "R": ("r", "radius"),
    "d": ("d", "depth"),
    "a": ("a", "contact_radius"),
    "d_err": ("d_err", "d_sd", "d_unc"),
    "a_err": ("a_err", "a_sd", "a_unc"),
    "gel": ("gel",),
    "E": ("e", "youngs_modulus", "young_modulus"),
    "mu": ("mu", "shear_modulus"),
}
E_MIN_PLAUSIBLE = 10.0  # Pa: softer than any gel; a modulus given in kPa, most likely
# Plausibility limits that catch a unit mistake: the model neglects gravity,
# which matters long before a bead reaches a centimetre, and no bead is
# smaller than a nanometre.
R_MAX_PLAUSIBLE = 1e-2  # m
R_MIN_PLAUSIBLE = 1e-9  # m


@dataclass
class Beads:
    """One entry per bead (SI units; NaN where a quantity was not measured)."""

    R: np.ndarray
    d: np.ndarray
    a: np.ndarray
    d_err: np.ndarray
    a_err: np.ndarray
    mu: np.ndarray      # shear modulus of the bead's gel, Pa (NaN: not given in the file)
    gel: np.ndarray     # labels (str)
    line: np.ndarray    # line number in the file, for messages
    h: np.ndarray = None   # thickness of the bead's gel layer, m (inf: a half-space; NaN: not given)
    nu: np.ndarray = None  # Poisson's ratio of the bead's gel (NaN: not given, incompressible)
    E: np.ndarray = None   # Young's modulus of the bead's gel, Pa, where given (NaN: mu was)

    def __post_init__(self):
        for name in ("h", "nu", "E"):
            if getattr(self, name) is None:
                setattr(self, name, np.full(self.R.shape, np.nan))

    @property
    def poisson(self) -> np.ndarray:
        """Poisson's ratio of each bead's gel, 0.5 where none was given."""
        return np.where(np.isnan(self.nu), 0.5, self.nu)

    def __len__(self) -> int:
        return self.R.size

    def select(self, mask) -> "Beads":
        return Beads(*(getattr(self, k)[mask] for k in self.__dataclass_fields__))

    @property
    def gels(self) -> list[str]:
        """The gel labels in the order they first appear ('' without a gel column)."""
        return list(dict.fromkeys(str(g) for g in self.gel.tolist()))


def beads_from_columns(columns, units: str = "m", where: str = "input") -> Beads:
    """Beads from a mapping of columns (or a numpy structured array): the
    names and aliases of a CSV header (module docstring), R and d and/or a
    required, lengths in `units`, moduli in Pa; NaN (or None) where a
    quantity was not measured.  Checked like a file (check_beads)."""
    if units not in LENGTH_UNITS:
        raise ValueError(f"the length unit must be one of {', '.join(LENGTH_UNITS)}, got {units!r}")
    names = list(columns.dtype.names) if isinstance(columns, np.ndarray) else list(columns)
    if not names:
        raise ValueError(f"{where}: no bead columns (R, d and/or a are needed)")
    cols = _map_header([str(k) for k in names], where)
    lookup = {str(k): k for k in names}
    n = None
    scale = LENGTH_UNITS[units]

    def column(field):
        if field not in cols:
            return None
        raw = columns[lookup[cols[field]]]
        if field == "gel":
            return np.array([str(g) for g in np.atleast_1d(np.asarray(raw, dtype=object))],
                            dtype=object)
        try:
            vals = np.atleast_1d(np.asarray([np.nan if v is None else v
                                             for v in np.atleast_1d(np.asarray(raw, object))],
                                            dtype=float))
        except (TypeError, ValueError):
            raise ValueError(f"{where}, column {cols[field]}: not all numbers") from None
        return vals

    got = {f: column(f) for f in ALIASES}
    sizes = {f: v.size for f, v in got.items() if v is not None}
    n = sizes["R"]
    if any(m != n for m in sizes.values()):
        raise ValueError(f"{where}: the columns differ in length ({sizes})")
    if got["E"] is not None and got["mu"] is not None:
        raise ValueError(f"{where}: both E and mu are given: keep one")
    nan = np.full(n, np.nan)
    length = lambda f: got[f] * scale if got[f] is not None else nan.copy()  # noqa: E731
    mu = got["mu"] if got["mu"] is not None else nan.copy()  # from E in set_modulus
    for f in ("R", "E", "mu"):
        v = got[f]
        if v is not None and not np.all(np.isfinite(v)):
            raise ValueError(f"{where}, column {cols[f]}: every bead needs a finite value")
    gel = got["gel"] if got["gel"] is not None else np.full(n, "", dtype=object)
    beads = Beads(R=length("R"), d=length("d"), a=length("a"), d_err=length("d_err"),
                  a_err=length("a_err"), mu=mu, gel=gel, line=np.arange(n) + 1,
                  E=got["E"] if got["E"] is not None else nan.copy())
    check_beads(beads, units, where)
    return beads


def set_gel(beads: Beads, thickness=None, poisson=None, units: str = "m") -> None:
    """The gel's layer thickness h (in `units`; inf: a half-space) and
    Poisson's ratio nu on every bead (one film under all of them), by the
    query's rule of what each may be; a ValueError for values out of range.
    Before set_modulus, which turns E into mu through nu."""
    if units not in LENGTH_UNITS:
        raise ValueError(f"the length unit must be one of {', '.join(LENGTH_UNITS)}, got {units!r}")
    if thickness is not None:
        if check_column("thickness", np.asarray(thickness, float)):
            raise ValueError(f"the layer thickness must be > 0 {units} (inf: a half-space), "
                             f"got {thickness}")
        beads.h[:] = thickness * LENGTH_UNITS[units]
    if poisson is not None:
        why = check_value("poisson", poisson)
        if why:
            raise ValueError(why)
        beads.nu[:] = poisson


def set_modulus(beads: Beads, E=None, mu=None) -> None:
    """mu of every bead from E or mu (Pa) or the beads' own column, with
    E = 2 mu (1 + nu) and the beads' nu (0.5 where none is given: E = 3 mu);
    one modulus per gel.  A ValueError naming what is missing or
    implausible.  mu from E is worked out afresh at every call, so a
    changed nu is taken up."""
    in_file = bool(np.any(np.isfinite(beads.mu) | np.isfinite(beads.E)))
    if E is not None and mu is not None:
        raise ValueError("give the Young's modulus E or the shear modulus mu, not both")
    name = "E" if E is not None else "mu"
    if E is not None or mu is not None:
        if in_file:
            raise ValueError(f"the beads have a modulus column and {name} is given too: keep one")
        value = E if E is not None else mu
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a finite number > 0 Pa, got {value}")
        if E is not None:
            beads.E[:] = E
        else:
            beads.mu[:] = mu
    elif not in_file:
        raise ValueError("missing the gel's modulus: E or mu in Pa (--youngs-modulus or "
                         "--shear-modulus), or an E or mu column with the beads")
    from_E = np.isfinite(beads.E)
    beads.mu[from_E] = beads.E[from_E] / (2.0 * (1.0 + beads.poisson[from_E]))
    E_all = 2 * beads.mu * (1 + beads.poisson)
    if np.any(E_all < E_MIN_PLAUSIBLE):
        raise ValueError(f"E = {float(np.min(E_all)):g} Pa is softer than any gel: the "
                         "modulus is in Pa (3 kPa is 3e3)")
    for g in dict.fromkeys(beads.gel.tolist()):
        m = beads.mu[beads.gel == g]
        if np.ptp(m) > 1e-12 * m[0]:
            raise ValueError(("beads of gel " + repr(g) if g else "beads without a gel column")
                             + " have different moduli: one modulus per gel (label them with a "
                             "gel column)")


def read_beads(path: str | Path, units: str = "m") -> Beads:
    """The beads of a CSV file, checked, in SI units.  ValueError with a
    message naming the line and column for anything unusable."""
    if units not in LENGTH_UNITS:
        raise ValueError(f"the length unit must be one of {', '.join(LENGTH_UNITS)}, got {units!r}")
    scale = LENGTH_UNITS[units]
    try:
        # utf-8-sig: a spreadsheet's byte-order mark is not part of the first name
        with open(path, newline="", encoding="utf-8-sig") as fh:
            lines = [(i, ln) for i, ln in enumerate(fh, start=1)
                     if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as err:
        raise ValueError(f"cannot read {path}: {err.strerror}") from None
    if not lines:
        raise ValueError(f"{path} is empty (a header R, d and/or a is needed)")
    rows = list(csv.reader([ln for _, ln in lines]))
    header, body, numbers = [h.strip() for h in rows[0]], rows[1:], [i for i, _ in lines[1:]]
    cols = _map_header(header, path)
    if not body:
        raise ValueError(f"{path} has a header but no beads")
    n = len(body)
    for raw, ln in zip(body, numbers):
        if len(raw) != len(header):
            raise ValueError(f"{path}, line {ln}: {len(raw)} cells, the header has {len(header)}")

    def column(field, required):
        if field not in cols:
            return np.full(n, np.nan)
        j = header.index(cols[field])
        out = np.empty(n)
        for i, (raw, ln) in enumerate(zip(body, numbers)):
            text = raw[j].strip()
            if text == "" and not required:
                out[i] = np.nan
                continue
            try:
                out[i] = float(text)
            except ValueError:
                raise ValueError(f"{path}, line {ln}, column {cols[field]}: {text!r} is not a "
                                 "number") from None
            if not math.isfinite(out[i]):
                raise ValueError(f"{path}, line {ln}, column {cols[field]}: {text!r} is not a "
                                 "finite number")
        return out

    R = column("R", True) * scale
    d = column("d", False) * scale
    a = column("a", False) * scale
    d_err = column("d_err", False) * scale
    a_err = column("a_err", False) * scale
    line = np.array(numbers)
    if "E" in cols and "mu" in cols:
        raise ValueError(f"{path}: the header names both E and mu: keep one")
    # mu from E in set_modulus, through the gel's Poisson's ratio
    E = column("E", True) if "E" in cols else np.full(n, np.nan)
    mu = column("mu", True) if "mu" in cols else np.full(n, np.nan)
    if "gel" in cols:
        j = header.index(cols["gel"])
        gel = np.array([raw[j].strip() for raw in body], dtype=object)
    else:
        gel = np.full(n, "", dtype=object)
    beads = Beads(R=R, d=d, a=a, d_err=d_err, a_err=a_err, mu=mu, gel=gel, line=line,
                  E=E)
    check_beads(beads, units, str(path))
    return beads


def _map_header(header: list[str], path) -> dict:
    lower = {h.lower(): h for h in header}
    found = {}
    for field, aliases in ALIASES.items():
        for alias in aliases:
            if alias in lower:
                found[field] = lower[alias]
                break
    missing = []
    if "R" not in found:
        missing.append("R (the sphere radius)")
    if "d" not in found and "a" not in found:
        missing.append("d and/or a (depth, contact radius)")
    if missing:
        raise ValueError(f"{path}: the header {header} lacks column(s) {'; '.join(missing)} "
                         "(names: R, d, a, optional d_err, a_err, gel, E or mu)")
    return found


def check_beads(b: Beads, units: str = "m", where: str = "input") -> None:
    """Physical and unit sanity of every bead; ValueError naming the line."""
    def bad(i, msg):
        raise ValueError(f"{where}, line {b.line[i]}: {msg}")

    u = units if units != "m" else "metres"
    for i in range(len(b)):
        R, d, a = b.R[i], b.d[i], b.a[i]
        if not R > 0:
            bad(i, f"radius R must be > 0, got {R / LENGTH_UNITS.get(units, 1):g}")
        if np.isnan(d) and np.isnan(a):
            bad(i, "neither d nor a is given")
        for name, v in (("d", d), ("a", a), ("d_err", b.d_err[i]), ("a_err", b.a_err[i])):
            if not np.isnan(v) and not v > 0:
                bad(i, f"{name} must be > 0, got {v / LENGTH_UNITS.get(units, 1):g}")
        for name, v in (("mu", b.mu[i]), ("E", b.E[i])):
            if not np.isnan(v) and not v > 0:
                bad(i, f"the modulus must be > 0 Pa, got {v:g} ({name})")
    Rmax, Rmin = float(np.max(b.R)), float(np.min(b.R))
    if Rmax > R_MAX_PLAUSIBLE:
        hint = ("are the lengths in micrometres? pass --units um" if units == "m" else
                "check --units")
        raise ValueError(f"{where}: radii up to {Rmax:g} m (read in {u}); beads this large sink "
                         f"under gravity, which the model neglects: {hint}")
    if Rmin < R_MIN_PLAUSIBLE:
        hint = ("are the lengths already in metres? drop --units" if units != "m" else
                "check the units")
        raise ValueError(f"{where}: radii down to {Rmin:g} m (read in {u}), below a nanometre: "
                         f"{hint}")
    with np.errstate(invalid="ignore"):
        # generous limits (a <= R and d <= 2R physically, plus measurement
        # noise): they are here to catch lengths in different units
        for name, v, lim, why in (("a", b.a, 1.5, "a contact radius cannot exceed R"),
                                  ("d", b.d, 3.0, "a depth beyond 2R means the bead is engulfed")):
            over = np.flatnonzero(v > lim * b.R * (1 + 1e-9))
            if over.size:
                i = over[0]
                bad(i, f"{name}/R = {v[i] / b.R[i]:.4g}: {why} (are R and {name} in the same "
                       "units?)")
