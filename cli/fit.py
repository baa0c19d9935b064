"""`contactst fit`: W and sigma from measured beads (R, d and/or a) on gels of
known modulus, by least squares on the FE table."""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer

from .app import app

E_MIN_PLAUSIBLE = 10.0  # Pa: softer than any gel; a modulus given in kPa, most likely


@app.command()
def fit(
    data: Path = typer.Argument(..., help="CSV of beads: header R, d and/or a; optional d_err, "
                                          "a_err, gel, E or mu (docs: contactst._fit.data)."),
    E: float = typer.Option(None, "--youngs-modulus", "-E",
                            help="Young's modulus E of the gel, Pa (incompressible: mu = E/3). "
                                 "Or an E column in the file."),
    mu: float = typer.Option(None, "--shear-modulus", "--mu", help="Shear modulus mu, Pa."),
    units: str = typer.Option("m", "--units",
                              help="Length unit of R, d, a and their uncertainties in the file: "
                                   "m (default), mm, um (micrometres) or nm."),
    shared: bool = typer.Option(False, "--shared",
                                help="One W and one sigma for all gels (default: each gel "
                                     "its own)."),
    table: Path = typer.Option(None, "--table", help="Sweep file (default: the shipped table)."),
    as_json: bool = typer.Option(False, "--json", help="One JSON object on stdout."),
    plot: Path = typer.Option(None, "--plot", help="Write d and a against R (log axes: data, fit, "
                                                   "JKR) to this PNG (needs the plot extra)."),
    bootstrap: int = typer.Option(0, "--bootstrap",
                                  help="Intervals from N residual-bootstrap refits instead of the "
                                       "Jacobian (N >= 100 is sensible)."),
    seed: int = typer.Option(0, "--seed", help="Random seed of the bootstrap."),
    level: float = typer.Option(0.95, "--level", help="Confidence level of the intervals."),
    w_range: tuple[float, float] = typer.Option((1e-4, 1.0), "--w-range",
                                                help="Prior range of W, N/m (two numbers)."),
    sigma_range: tuple[float, float] = typer.Option(
        (1e-4, 1.0), "--sigma-range",
        help="Prior range of sigma, N/m (two numbers; a tiny lower end is the JKR limit)."),
) -> None:
    """Work of adhesion W and surface tension sigma from beads on a gel.

    Least squares in ln d and ln a on the FE surface (the query's table),
    over ln W and ln sigma, with 95% intervals (Jacobian or bootstrap), the
    profile likelihood to judge identifiability, and the beads outside the
    table's reach named and left out.  W and sigma are printed in mN/m.
    Exit status: 0 fitted; 1 too few beads inside the table's reach (for
    some gel: the others are still fitted and printed); 2 bad input."""
    from contactst._fit.core import BadData, FitError, Surface, fit_gels, fitted_curves
    from contactst._fit.data import read_beads
    from contactst._query.cache import load_interpolant
    from contactst._query.table import shipped_table

    table_path = table if table is not None else shipped_table()
    try:
        if bootstrap < 0:
            raise ValueError(f"--bootstrap must be >= 0, got {bootstrap}")
        if not 0 < level < 1:
            raise ValueError(f"--level must be between 0 and 1, got {level}")
        beads = read_beads(data, units)
        _set_modulus(beads, E, mu)
        surface = Surface(load_interpolant(table_path))
    except ValueError as err:
        _fail(err, 2)
    try:
        results, failed = fit_gels(beads, surface, shared=shared, prior_W=w_range,
                                   prior_sigma=sigma_range, level=level, bootstrap=bootstrap,
                                   seed=seed)
    except BadData as err:
        _fail(err, 2)
    except FitError as err:
        _fail(err, 1)
    failures = [f"gel {g!r}: {err}" if g else str(err) for g, err in failed]
    if not results:
        _fail("\n".join(failures), 1)
    curves = [fitted_curves(r, surface) for r in results]
    if plot is not None:
        try:
            from contactst.figures.fit import plot_fit
        except ImportError as err:
            _fail(f"{err}; --plot needs the plot extra: pip install 'contactst[plot]'", 2)
        try:
            plot_fit(results, curves, plot)
        except (OSError, ValueError) as err:  # a missing directory, an unknown extension
            _fail(f"cannot write the plot {plot}: {err}", 2)
    if as_json:
        out = _to_json(results, curves, table_path, data, units, shared, plot)
        out["failed"] = [{"gel": g, "error": str(err)} for g, err in failed]
        typer.echo(json.dumps(out))
    else:
        typer.echo(_human(results, table_path, data, units))
        if plot is not None:
            typer.echo(f"wrote {plot}")
    if failures:
        for msg in failures:
            typer.echo(f"error: {msg}", err=True)
        raise typer.Exit(1)


def _fail(err, code: int):
    typer.echo(f"error: {err}", err=True)
    raise typer.Exit(code)


def _set_modulus(beads, E, mu) -> None:
    """mu of every bead from the option or the file's column; one per gel."""
    import numpy as np

    in_file = bool(np.any(np.isfinite(beads.mu)))
    if E is not None and mu is not None:
        raise ValueError("give --youngs-modulus or --shear-modulus, not both")
    given = E / 3.0 if E is not None else mu
    name = "--youngs-modulus" if E is not None else "--shear-modulus"
    if given is not None:
        if in_file:
            raise ValueError(f"the file has a modulus column and {name} is given too: keep one")
        if not (math.isfinite(given) and given > 0):
            raise ValueError(f"{name} must be a finite number > 0 Pa, got "
                             f"{E if E is not None else mu}")
        beads.mu[:] = given
    elif not in_file:
        raise ValueError("missing the gel's modulus: --youngs-modulus E or --shear-modulus mu "
                         "(Pa), or an E or mu column in the file")
    if np.any(3 * beads.mu < E_MIN_PLAUSIBLE):
        raise ValueError(f"E = {3 * float(np.min(beads.mu)):g} Pa is softer than any gel: the "
                         "modulus is in Pa (3 kPa is 3e3)")
    for g in dict.fromkeys(beads.gel.tolist()):
        m = beads.mu[beads.gel == g]
        if np.ptp(m) > 1e-12 * m[0]:
            raise ValueError(("beads of gel " + repr(g) if g else "beads without a gel column")
                             + " have different moduli: one modulus per gel (label them with a "
                             "gel column)")


def _mN(v):
    return "n/a" if v is None or not math.isfinite(v) else f"{v * 1e3:.3g}"


def _human(results, table_path, data, units) -> str:
    from contactst._fit.data import LENGTH_UNITS

    scale = LENGTH_UNITS[units]
    lu = "um" if units == "um" else units
    out = [f"contactst fit {data} on the FE table {table_path}",
           "W and sigma in mN/m; lengths in " + lu + "; residuals are ln(measured/fitted) in %"]
    for r in results:
        gels = ", ".join(repr(g) for g in r.gels) if any(r.gels) else "(one gel)"
        mods = "; ".join(f"E = {3 * r.mu[g] / 1e3:.4g} kPa (mu = {r.mu[g] / 1e3:.4g} kPa)"
                         for g in r.gels)
        out.append("")
        out.append(f"gel {gels}: {mods}")
        out.append(f"  {r.n_beads} beads, {r.n_used} inside the table's reach and fitted "
                   f"({r.n_obs} values, {r.dof} degrees of freedom)")
        pct = f"{100 * r.level:g}%"
        for k, label in (("W", "W    "), ("sigma", "sigma")):
            st = r.status[k]
            lo, hi = r.ci[k]
            plo, phi = r.profile[k][:2]
            if st in ("constrained", "poorly constrained"):
                out.append(f"  {label} = {_mN(getattr(r, k)):>7} mN/m   {pct} CI {_mN(lo)} to "
                           f"{_mN(hi)} mN/m; profile likelihood {_mN(plo)} to {_mN(phi)}")
                if st == "poorly constrained":
                    out.append(f"          {r.statement[k]}")
            else:
                out.append(f"  {label}: {r.statement[k]}")
        rlo, rhi = r.W_over_sigma_ci
        out.append(f"  W/sigma = {r.W_over_sigma:.3g}   {pct} CI {rlo:.3g} to {rhi:.3g} "
                   "(dimensionless)")
        out.append(f"  intervals: {r.ci_detail}")
        lo_s, hi_s = r.surface_share
        out.append(f"  surface tension takes {100 * lo_s:.0f}% to {100 * hi_s:.0f}% of the "
                   "adhesion energy (sigma d/(W R), dimensionless) in the fitted beads")
        if r.weighted:
            out.append(f"  chi^2/dof = {r.chi2 / r.dof:.3g} (p = {r.chi2_p:.3g}) with the given "
                       "uncertainties")
        else:
            out.append(f"  scatter {100 * r.scale:.2g}% (relative, sqrt(SSR/dof) of the residuals: "
                       "no uncertainties given)")
        out.append(f"  correlation of ln W and ln sigma {r.correlation:.3f}; {r.starts_note}")
        for note in r.notes:
            out.append(f"  note: {note}")
        if r.excluded:
            out.append(f"  not fitted ({len(r.excluded)}: outside the table's reach at the fit):")
            for line, g, R, why in r.excluded:
                out.append(f"    line {line}{f' gel {g!r}' if g and len(r.gels) > 1 else ''}, "
                           f"R = {R / scale:.4g} {lu}: {why}")
        b = r.beads
        many = len(r.gels) > 1
        out.append(f"  {'line':>5} {'gel ' if many else ''}{'R':>9} {'d':>9} {'d fit':>9} "
                   f"{'res%':>6} {'a':>9} {'a fit':>9} {'res%':>6}")
        for i in range(len(b["R"])):
            if not b["used"][i]:
                continue
            cells = [f"{b['line'][i]:>5}"] + ([f"{b['gel'][i]:<3}"] if many else []) + [
                f"{b['R'][i] / scale:>9.4g}"]
            for q in ("d", "a"):
                v, f, res = b[q][i], b[f"{q}_fit"][i], b[f"{q}_residual"][i]
                cells += [f"{v / scale:>9.4g}" if math.isfinite(v) else f"{'-':>9}",
                          f"{f / scale:>9.4g}" if math.isfinite(f) else f"{'-':>9}",
                          f"{100 * res:>+6.1f}" if math.isfinite(res) else f"{'-':>6}"]
            out.append("  " + " ".join(cells))
    return "\n".join(out)


def _num(v):
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def _to_json(results, curves, table_path, data, units, shared, plot) -> dict:
    fits = []
    for r, c in zip(results, curves):
        params = {}
        for k in ("W", "sigma"):
            st = r.status[k]
            reported = st in ("constrained", "poorly constrained")
            params[k] = {
                "value": _num(getattr(r, k)) if reported else None,
                "best_fit": _num(getattr(r, k)),
                "ci": [_num(x) for x in r.ci[k]],
                "profile_ci": [_num(x) for x in r.profile[k][:2]],
                "profile_reaches_prior": [r.profile[k][2], r.profile[k][3]],
                "upper_bound": _num(r.profile[k][1]) if st == "upper bound" else None,
                "lower_bound": _num(r.profile[k][0]) if st == "lower bound" else None,
                "status": st, "statement": r.statement[k], "prior": list(r.prior[k]),
                "unit": "N/m"}
        beads = [{k: (_num(v[i]) if isinstance(v[i], float) else v[i]) for k, v in r.beads.items()}
                 for i in range(len(r.beads["R"]))]
        fits.append({
            "gels": r.gels, "mu": r.mu, "E": {g: 3 * m for g, m in r.mu.items()},
            **params,
            "W_over_sigma": {"value": r.W_over_sigma, "ci": [_num(x) for x in r.W_over_sigma_ci],
                             "unit": "dimensionless"},
            "ci_method": r.ci_method, "ci_detail": r.ci_detail, "level": r.level,
            "n_beads": r.n_beads, "n_used": r.n_used, "n_obs": r.n_obs, "dof": r.dof,
            "scatter": r.scale, "weighted": r.weighted, "chi2": _num(r.chi2),
            "chi2_p": _num(r.chi2_p), "correlation": _num(r.correlation),
            "condition": _num(r.condition), "surface_share": list(r.surface_share),
            "starts": [{"name": s.name, "W0": s.W0, "sigma0": s.sigma0, "W": _num(s.W),
                        "sigma": _num(s.sigma), "ssr": _num(s.ssr), "success": s.success}
                       for s in r.starts],
            "starts_agree": r.starts_agree, "starts_note": r.starts_note,
            "excluded": [{"line": ln, "gel": g, "R": R, "reason": why}
                         for ln, g, R, why in r.excluded],
            "notes": r.notes, "beads": beads,
            "curves": {g: {k: [_num(x) for x in v] for k, v in cg.items()} for g, cg in c.items()},
        })
    return {"data": str(data), "table": str(table_path), "units_in": units, "shared": shared,
            "plot": str(plot) if plot else None,
            "units": "SI: W, sigma N/m; lengths m; mu, E Pa; residuals ln(measured/fitted)",
            "reach_codes": {"0": "inside the table", "1": "below the smallest computed contact",
                            "2": "past the largest computed contact",
                            "3": "s beyond the table's largest", "4": "s below the table's smallest"},
            "fits": fits}
