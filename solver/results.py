"""A march's results as plain rows (one dict per contact size), the names the
query uses."""

from __future__ import annotations

import math

from .march import MarchResult


def rows(result: MarchResult) -> list[dict]:
    """One dict per contact size; W/sigma is None (JSON null) when s = 0,
    where it is infinite, and Gamma_work None where the energy check skipped
    that size (SolverOptions.energy_check_every): NaN is not JSON."""
    out = []
    W_sigma = result.W_over_sigma
    for i in range(result.phi.size):
        ws = W_sigma[i]
        out.append({
            "phi_deg": math.degrees(float(result.phi[i])),
            "a_over_R": float(result.a_over_R[i]),
            "d_over_R": float(result.d_over_R[i]),
            "W_over_muR": float(result.G[i]),
            "W_over_sigma": _finite_or_none(ws),
            "Gamma": float(result.gamma_energy[i]),
            "Gamma_work": _finite_or_none(result.gamma_work[i]),
            "G": float(result.G[i]),
            "newton_iterations": int(result.newton_iterations[i]),
        })
    return out


def _finite_or_none(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None
