"""Intervals and identifiability of a two-parameter fit in (ln W, ln sigma):
the Jacobian by central differences, the profile-likelihood set of one
parameter, and the words for what the data constrain (module docstring of
fit/core.py)."""

from __future__ import annotations

import numpy as np

POOR_SPAN = 2.0              # a 95% interval wider than this factor: "poorly constrained"
MAX_SPAN = 10.0              # ... wider than this, or reaching a prior bound: "unconstrained"
DIFF_STEP = 1e-4             # relative finite-difference step in (ln W, ln sigma)


def jacobian(fun, x, lb, ub, h=1e-3):
    """Central differences in (ln W, ln sigma), step 1e-3: small against the
    bilinear grid's cells (0.042 in ln W/(mu R)), so the slope is a cell's
    (or the mean of two at a kink), large against rounding; one-sided at a
    bound."""
    r0 = fun(x)
    J = np.empty((r0.size, x.size))
    for i in range(x.size):
        hi, lo = min(x[i] + h, ub[i]), max(x[i] - h, lb[i])
        xp, xm = x.copy(), x.copy()
        xp[i], xm[i] = hi, lo
        J[:, i] = (fun(xp) - fun(xm)) / (hi - lo)
    return J


def profile_set(i, best, fun, ssr, threshold, lb, ub, se):
    """The set {theta_i : min over the other parameter of SSR <= threshold},
    by walking out from the optimum in growing steps, then bisecting the
    crossing (brentq).  Returns (lo, hi, reaches lb, reaches ub) in ln."""
    from scipy.optimize import brentq, least_squares

    j = 1 - i
    cache = {}

    def excess(t):
        if t in cache:
            return cache[t][0]
        # warm start from the nearest value already profiled
        near = min(cache, key=lambda k: abs(k - t)) if cache else None
        xj0 = cache[near][1] if near is not None else best[j]

        def f1(xj):
            x = np.empty(2)
            x[i], x[j] = t, xj[0]
            return fun(x)
        x0 = float(np.clip(xj0, lb[j] + 1e-12, ub[j] - 1e-12))
        if not np.all(np.isfinite(f1([x0]))):
            # no finite answer at the warm start: the best finite value
            # of a coarse scan over the prior range
            scan = [(float(np.sum(f1([g]) ** 2)), g) for g in np.linspace(lb[j], ub[j], 25)[1:-1]]
            scan = [sg for sg in scan if np.isfinite(sg[0])]
            if not scan:
                cache[t] = (np.inf, xj0)
                return np.inf
            x0 = min(scan)[1]
        res = least_squares(f1, [x0], bounds=([lb[j]], [ub[j]]), diff_step=DIFF_STEP, xtol=1e-6,
                            ftol=1e-10)
        val = 2 * res.cost - threshold if np.all(np.isfinite(res.fun)) else np.inf
        cache[t] = (val, res.x[0])
        return val

    cache[best[i]] = (ssr - threshold, best[j])  # the optimum
    out = []
    for direction, bound in ((-1, lb[i]), (+1, ub[i])):
        step = max(min(se, 1.0) if np.isfinite(se) else 1.0, 0.02)
        t_in = best[i]
        reached = False
        while True:
            t = best[i] + direction * step
            if direction * (t - bound) >= 0:
                t = bound
            if excess(t) > 0:
                out.append(brentq(excess, t_in, t, xtol=1e-3) if t != t_in else t)
                break
            if t == bound:
                out.append(bound)
                reached = True
                break
            t_in, step = t, step * 2
        out.append(reached)
    lo, reach_lo, hi, reach_hi = out
    return lo, hi, reach_lo, reach_hi


def identifiability(name, value, ci_ln, prof, lb, ub, level, wald=True):
    """'constrained' or a one-sided / no bound, and the sentence saying so
    (`wald`: ci_ln is the Jacobian's interval, not a bootstrap's)."""
    sym = "sigma" if name == "sigma" else "W"
    lo_p, hi_p, at_lo, at_hi = prof
    span_ci = np.exp(ci_ln[1] - ci_ln[0])
    span_p = np.exp(hi_p - lo_p)
    ci_at_lo, ci_at_hi = ci_ln[0] <= lb + 1e-9, ci_ln[1] >= ub - 1e-9
    if wald and ci_at_lo and ci_at_hi and at_lo != at_hi:
        # The Jacobian's interval reaches both bounds while the profile
        # reaches one: at a prior bound the quadratic approximation fails
        # (sigma -> 0: the residuals barely move with ln sigma), and the
        # profile, which re-optimises, says which side the data bound.  (A
        # bootstrap reaching both bounds is evidence of its own.)
        ci_at_lo, ci_at_hi = at_lo, at_hi
    pct = f"{100 * level:g}%"
    mN = lambda v: f"{v * 1e3:.3g} mN/m"  # noqa: E731
    span = max(span_ci, span_p)
    if not (at_lo or at_hi or ci_at_lo or ci_at_hi) and span <= MAX_SPAN:
        if span <= POOR_SPAN:
            return "constrained", f"{sym} = {mN(value)}"
        return ("poorly constrained",
                f"{sym} = {mN(value)}, poorly constrained: its {pct} interval spans a factor "
                f"{span:.3g} (more than {POOR_SPAN:g})")
    edge = " (the JKR limit, sigma -> 0)" if name == "sigma" else ""
    if (at_lo or ci_at_lo) and not (at_hi or ci_at_hi):
        return ("upper bound",
                f"{sym} < {mN(np.exp(hi_p))} ({pct} upper bound, profile likelihood); "
                f"unconstrained from below: the data are consistent with {sym} down to the "
                f"prior's lower bound {mN(np.exp(lb))}{edge}")
    if (at_hi or ci_at_hi) and not (at_lo or ci_at_lo):
        return ("lower bound",
                f"{sym} > {mN(np.exp(lo_p))} ({pct} lower bound, profile likelihood); "
                f"unconstrained from above: the data are consistent with {sym} up to the "
                f"prior's upper bound {mN(np.exp(ub))}")
    if (at_lo or ci_at_lo) and (at_hi or ci_at_hi):
        return ("unconstrained",
                f"{sym} unconstrained: the data allow any {sym} in the prior range "
                f"{mN(np.exp(lb))} to {mN(np.exp(ub))}")
    return ("unconstrained",
            f"{sym} unconstrained: the {pct} interval spans a factor {span:.3g} "
            f"({mN(np.exp(lo_p))} to {mN(np.exp(hi_p))}, profile likelihood), more than "
            f"{MAX_SPAN:g}; no value is reported")
