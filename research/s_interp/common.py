"""Shared pieces of the s-interpolation study: the shipped table's rows and
held-out rows, the query's corrections, and interpolants of them built
directly at the rows asked (no cached grid).

An interpolant here is a function fit(train) -> predict(W/(mu R), s) ->
(d/R, phi in rad), built from the rows of one branch of the growth seam;
a/R = sin phi as in the query.  `scores` answers held-out rows (the rows the
query itself answers: its INSIDE mask) and leave-one-march-out rows.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import RBFInterpolator

from contactst._query.interpolant import (ABOVE, BELOW, KAPPA, contact_line_angle, corrections,
                                          jkr_radius, phi_flat, v_limits)
from contactst._query.table import read_marches, shipped_table
from contactst.theory import style_depth


def load():
    """(table rows, held-out rows, the query's INSIDE mask and errors at the
    held-out rows, seam s)."""
    from contactst._query.holdout import held_out

    p = shipped_table()
    table, hold = read_marches(p), read_marches(p, "holdout")
    h = held_out(p)
    seam_s = float(np.min(table.s[table.branch == ABOVE]))
    return table, hold, h, seam_s


def branch_rows(table, b):
    return table.select(np.asarray(table.branch) == b)


# --- coordinates -------------------------------------------------------------

def uv_product(W, s):
    """The query's coordinates: u = ln W/(mu R), v = ln(s + KAPPA a0)."""
    W = np.asarray(W, float)
    return np.column_stack([np.log(W), np.log(np.asarray(s, float) + KAPPA * jkr_radius(W))])


def uv_sheared(alpha=1.0, beta=1.0, kappa=KAPPA, c=None):
    """Sheared/scaled coordinates (u - alpha ln(s + c a0), beta v): alpha = 1
    makes the first coordinate ln(W/sigma) at large s (c defaults to kappa:
    then the map from (u, v) is linear, u' = u - alpha v)."""
    c = kappa if c is None else c

    def f(W, s):
        W, s = np.asarray(W, float), np.asarray(s, float)
        u = np.log(W)
        v = np.log(s + kappa * jkr_radius(W))
        w = np.log(s + c * jkr_radius(W))
        return np.column_stack([u - alpha * w, beta * v])
    return f


# --- interpolants ------------------------------------------------------------

def rbf_fit(coords, kernel="thin_plate_spline", degree=1, epsilon=None, smoothing=0.0,
            targets="c"):
    """An RBF of the corrections (c_d, c_phi) in `coords`(W, s).

    targets 'c': the query's corrections; 'ld': ln d/R and c_phi
    (no closed form for d)."""
    def fit(tr):
        X = coords(tr.W_over_muR, tr.s)
        c_d, c_phi = corrections(tr.W_over_muR, tr.s, tr.d_over_R, tr.phi_deg)
        kw = {} if epsilon is None else {"epsilon": epsilon}
        rbf = RBFInterpolator(X, np.column_stack([c_d, c_phi]), kernel=kernel, degree=degree,
                              smoothing=smoothing, **kw)

        def predict(W, s):
            W, s = np.broadcast_arrays(np.asarray(W, float), np.asarray(s, float))
            c = rbf(coords(W, s))
            d = style_depth(W, s) * np.exp(c[:, 0])
            return d, contact_line_angle(d, c[:, 1])
        return predict
    return fit


# --- judging -----------------------------------------------------------------

def rel_errors(predict, rows):
    d, phi = predict(rows.W_over_muR, rows.s)
    return np.abs(d / rows.d_over_R - 1), np.abs(np.sin(phi) / rows.a_over_R - 1), np.degrees(phi)


def reach_mask(train, rows):
    """Rows of `rows` (one s) inside the reach of the train marches around
    its s: ln W between the per-march limits interpolated linearly in
    v_limits, and phi below the interpolated largest angle (the query's
    rules, with the row's own phi for the angle)."""
    ms = np.unique(train.s)
    lo = np.array([np.log(train.W_over_muR[train.s == s]).min() for s in ms])
    hi = np.array([np.log(train.W_over_muR[train.s == s]).max() for s in ms])
    ph = np.array([train.phi_deg[train.s == s].max() for s in ms])
    vq, vm = v_limits(rows.s), v_limits(ms)
    u = np.log(rows.W_over_muR)
    return ((u >= np.interp(vq, vm, lo) - 1e-9) & (u <= np.interp(vq, vm, hi) + 1e-9)
            & (rows.phi_deg <= np.interp(vq, vm, ph) * (1 + 1e-3)))


def summarise(err_d, err_a, phi_deg, s):
    out = {}
    for sv in np.unique(s):
        k = s == sv
        i = np.argmax(np.where(k & np.isfinite(err_d), err_d, -1))
        j = np.argmax(np.where(k & np.isfinite(err_a), err_a, -1))
        out[f"{sv:g}"] = {"rows": int(k.sum()), "unanswered": int(np.isnan(err_d[k]).sum()),
                          "max_err_d": float(err_d[i]),
                          "phi_deg_d": float(phi_deg[i]), "max_err_a": float(err_a[j]),
                          "phi_deg_a": float(phi_deg[j]),
                          "median_err_d": float(np.nanmedian(err_d[k]))}
    return out


def held_out_scores(fit, table, hold, h, seam_s, branches=(BELOW, ABOVE)):
    """Errors at the held-out rows the query answers, each read from the
    branch of its s (fit built per branch); returns per-s and grouped maxima."""
    fits = fit if isinstance(fit, dict) else {b: fit for b in branches}
    preds = {b: fits[b](branch_rows(table, b)) for b in branches}
    ed = np.full(hold.s.size, np.nan)
    ea = np.full(hold.s.size, np.nan)
    for b, pr in preds.items():
        k = h.inside & ((hold.s >= seam_s) == (b == ABOVE))
        e = rel_errors(pr, hold.select(k))
        ed[k], ea[k] = e[0], e[1]
    k = h.inside
    out = {"per_s": summarise(ed[k], ea[k], hold.phi_deg[k], hold.s[k])}
    for name, part in (("off_seam", ~h.across_seam), ("seam", h.across_seam),
                       ("rolling", hold.s >= seam_s), ("loading_off_seam",
                                                       (hold.s < seam_s) & ~h.across_seam)):
        kk = k & part
        out[name] = {"max_err_d": float(np.nanmax(ed[kk])), "max_err_a": float(np.nanmax(ea[kk])),
                     "median_err_d": float(np.nanmedian(ed[kk])),
                     "unanswered": int(np.isnan(ed[kk]).sum())}
    return out, ed, ea


def loo_scores(fit, rows, interior_only=True):
    """Leave one march out on a branch: each interior march answered from
    the others (rows inside the neighbours' reach; a row the interpolant
    leaves unanswered is counted in 'unanswered')."""
    ms = np.unique(rows.s)
    out = {}
    for sk in (ms[1:-1] if interior_only else ms):
        tr, te = rows.select(rows.s != sk), rows.select(rows.s == sk)
        te = te.select(reach_mask(tr, te))
        ed, ea, _ = rel_errors(fit(tr), te)
        i, j = int(np.nanargmax(ed)), int(np.nanargmax(ea))
        out[f"{sk:g}"] = {"rows": int(te.s.size), "unanswered": int(np.isnan(ed).sum()),
                          "max_err_d": float(ed[i]), "phi_deg_d": float(te.phi_deg[i]),
                          "max_err_a": float(ea[j]), "phi_deg_a": float(te.phi_deg[j])}
    return out


# --- along each march by the contact-line angle ------------------------------

def _xs(s, how):
    s = np.asarray(s, float)
    return {"ln": np.log(s), "inv": 1.0 / s, "lnk": np.log(s + KAPPA)}[how]


def phi_tensor_fit(across="cubic", s_coord="ln", y="lnWsig", z="c_d", n_p=1500, extend=0.0):
    """Tensor interpolant: along each march by p = ln phi (monotone in the
    march), across s at equal p.

    Along a march: Y(p) = ln(W/sigma) ('lnWsig'; 'lnW': ln W/(mu R)) and
    Z(p) = c_d ('c_d') or ln(d / (R (1 - cos phi))) ('c_geo', the
    correction to the liquid's geometry) by PCHIP.  Across s at fixed p:
    natural cubic spline ('cubic'), PCHIP ('pchip') or linear ('linear')
    in s_coord ('ln': ln s, 'inv': 1/s) through the marches that reach p.
    A query (W, s) is the p where Y(p; s) = its Y, then d from Z and
    a = R sin phi.  For one branch with s > 0 (the rolling one).  `extend`:
    each march's curves continued linearly in p (from its last two rows)
    that far past its last row, so that a query between a march that
    stops early and one that goes on is answered (as the query's reach,
    linear between the marches' largest angles, allows)."""
    from scipy.interpolate import CubicSpline, PchipInterpolator

    def fit(tr):
        ms = np.unique(tr.s)
        curves = []
        for s in ms:
            m = tr.select(tr.s == s)
            o = np.argsort(m.phi_deg)
            phi = np.radians(m.phi_deg[o])
            keep = np.concatenate([[True], np.diff(phi) > 0])
            W, d, phi = m.W_over_muR[o][keep], m.d_over_R[o][keep], phi[keep]
            Y = np.log(W / s) if y == "lnWsig" else np.log(W)
            Z = (np.log(d / style_depth(W, s)) if z == "c_d"
                 else np.log(d / (1 - np.cos(phi))))
            p = np.log(phi)
            curves.append((s, p, PchipInterpolator(p, Y), PchipInterpolator(p, Z)))
        p_lo = max(c[1][0] for c in curves)
        p_hi = max(c[1][-1] for c in curves)
        P = np.linspace(p_lo, p_hi, n_p)
        Yg = np.full((ms.size, n_p), np.nan)
        Zg = np.full((ms.size, n_p), np.nan)
        for k, (s, p, fy, fz) in enumerate(curves):
            ok = (P >= p[0]) & (P <= p[-1])
            Yg[k, ok], Zg[k, ok] = fy(P[ok]), fz(P[ok])
            ext = (P > p[-1]) & (P <= p[-1] + extend)
            if ext.any():
                for G, f in ((Yg, fy), (Zg, fz)):
                    slope = (f(p[-1]) - f(p[-2])) / (p[-1] - p[-2])
                    G[k, ext] = f(p[-1]) + slope * (P[ext] - p[-1])
        xm = _xs(ms, s_coord)

        def across_s(G, xq):
            out = np.full(G.shape[1], np.nan)
            for j in range(G.shape[1]):
                ok = np.isfinite(G[:, j])
                if ok.sum() < 2 or xq < xm[ok].min() or xq > xm[ok].max():
                    continue
                xx, gg = xm[ok], G[ok, j]
                o = np.argsort(xx)
                xx, gg = xx[o], gg[o]
                if across == "linear" or ok.sum() == 2:
                    out[j] = np.interp(xq, xx, gg)
                elif across == "pchip":
                    out[j] = PchipInterpolator(xx, gg)(xq)
                else:
                    out[j] = CubicSpline(xx, gg, bc_type="natural")(xq)
            return out

        cache = {}

        def predict(W, s):
            W, s = np.broadcast_arrays(np.asarray(W, float), np.asarray(s, float))
            d = np.full(W.shape, np.nan)
            phi = np.full(W.shape, np.nan)
            for sq in np.unique(s):
                if sq not in cache:
                    xq = _xs(sq, s_coord)
                    cache[sq] = across_s(Yg, xq), across_s(Zg, xq)
                Yq, Zq = cache[sq]
                ok = np.isfinite(Yq) & np.isfinite(Zq)
                k = s == sq
                Yw = np.log(W[k] / sq) if y == "lnWsig" else np.log(W[k])
                # Y increases along the march: invert by interpolation
                pq = np.interp(Yw, Yq[ok], P[ok], left=np.nan, right=np.nan)
                zq = np.interp(pq, P[ok], Zq[ok])
                ph = np.exp(pq)
                phi[k] = ph
                d[k] = (style_depth(W[k], sq) * np.exp(zq) if z == "c_d"
                        else (1 - np.cos(ph)) * np.exp(zq))
            return d, phi
        return predict
    return fit


def rbf_phi_fit(kernel="thin_plate_spline", beta=1.0, n_bisect=60):
    """RBF in (p, beta v) with p = ln phi, v = ln(s + KAPPA a0(W)) of
    Y = ln W/(mu R) - v (ln W/sigma at large s) and Z = c_d; a query (W, s)
    is the p where Y(p, v) = ln W - v (bisection, Y increasing with p), then
    d from Z and a = R sin phi."""
    def fit(tr):
        v = np.log(tr.s + KAPPA * jkr_radius(tr.W_over_muR))
        p = np.log(np.radians(tr.phi_deg))
        Y = np.log(tr.W_over_muR) - v
        Z = corrections(tr.W_over_muR, tr.s, tr.d_over_R, tr.phi_deg)[0]
        rbf = RBFInterpolator(np.column_stack([p, beta * v]), np.column_stack([Y, Z]),
                              kernel=kernel, degree=1)
        p_lo, p_hi = p.min() - 0.5, np.log(np.pi)

        def predict(W, s):
            W, s = np.broadcast_arrays(np.asarray(W, float), np.asarray(s, float))
            vq = np.log(s + KAPPA * jkr_radius(W))
            target = np.log(W) - vq
            a_, b_ = np.full(W.shape, p_lo), np.full(W.shape, p_hi)
            for _ in range(n_bisect):
                mid = 0.5 * (a_ + b_)
                up = rbf(np.column_stack([mid, beta * vq]))[:, 0] > target
                b_, a_ = np.where(up, mid, b_), np.where(up, a_, mid)
            pq = 0.5 * (a_ + b_)
            z = rbf(np.column_stack([pq, beta * vq]))[:, 1]
            return style_depth(W, s) * np.exp(z), np.exp(pq)
        return predict
    return fit


def json_marches(path, keys=None, group=None):
    """Marches stored as JSON {s: {W_over_muR, d_over_R, phi_deg[, a_over_R]}}
    (a/R = sin phi where absent: the contact line lies on the sphere), as
    rows of the ABOVE branch."""
    import json
    from pathlib import Path

    from contactst._query.table import Marches

    data = json.loads(Path(path).read_text())
    if group:
        data = data[group]
    cols = {k: [] for k in ("s", "W_over_muR", "d_over_R", "a_over_R", "phi_deg")}
    for key, m in data.items():
        if keys is not None and float(key) not in keys:
            continue
        m = m["marches"][0] if "marches" in m else m
        n = len(m["phi_deg"])
        cols["s"].append(np.full(n, float(m["s"])))
        cols["W_over_muR"].append(np.asarray(m["W_over_muR"]))
        cols["d_over_R"].append(np.asarray(m["d_over_R"]))
        cols["phi_deg"].append(np.asarray(m["phi_deg"]))
        cols["a_over_R"].append(np.asarray(m.get("a_over_R", np.sin(np.radians(m["phi_deg"])))))
    out = {k: np.concatenate(v) for k, v in cols.items()}
    return Marches(**out, branch=np.full(out["s"].size, ABOVE))


def bandset(results_dir):
    """The band-mesh rolling marches: s = 5, 10, 20, 50, 100 from
    results/first-band-table.json (q_outer 1.03: research/past_equator/band_table.py
    on the first band, before the table's band) and those of
    band_marches.py (30, 35, 70)."""
    from pathlib import Path

    from contactst._query.table import Marches

    root = Path(results_dir).resolve().parents[2]
    a = json_marches(root / "research/s_interp/results/first-band-table.json", group="s")
    b = json_marches(Path(results_dir) / "band-marches.json")
    return Marches(**{k: np.concatenate([getattr(a, k), getattr(b, k)])
                      for k in ("s", "W_over_muR", "d_over_R", "a_over_R", "phi_deg", "branch")})


def march_record(s, r) -> dict:
    """One march's rows (W/(mu R), d/R, a/R, phi in deg), its reach and why
    it stopped, as the march scripts write them."""
    return {"s": s, "reach_deg": float(np.degrees(r.phi[-1])), "failure": r.failure,
            "W_over_muR": r.W_over_muR.tolist(), "d_over_R": r.d_over_R.tolist(),
            "a_over_R": r.a_over_R.tolist(), "phi_deg": np.degrees(r.phi).tolist()}


def add_march(path, s, r) -> None:
    """Add a march's record under its s to the JSON file at `path` (the
    others there are kept), and say so."""
    import json
    from pathlib import Path

    path = Path(path)
    out = json.loads(path.read_text()) if path.exists() else {}
    out[f"{s:g}"] = march_record(s, r)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"s = {s:g}: {len(r.phi)} rows, reach {np.degrees(r.phi[-1]):.1f} deg", flush=True)
