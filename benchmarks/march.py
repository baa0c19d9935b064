"""Benchmark: one full march (default s = 1, contact line to the equator) on one
core, with where the time goes.

    python benchmarks/march.py [--s 1] [--q 1.03] [--phi-max 90] [--linear-solver auto]
                               [--record-every 1] [--energy-check-every 4]
                               [--growth loading] [--r-fine 1.6 | --published-mesh]
                               [--tip-rings 0] [--repeat 0] [--out FILE.json]

(--growth rolling --r-fine 3.5 --phi-max 150 is a march of the published
table from s = 2 up, on the default mesh with its fine zone to 3.5 R;
--published-mesh is the table's own mesh, which also has fewer unknowns
where the field is smooth; --growth auto --tip-rings 2 grows as the table
does.)

Prints unknowns, contact sizes, Newton iterations, LU factorisations, wall
time, seconds per factorisation / back-substitution / tangent assembly /
residual, the seconds of each phase of the march (loading to the next
touch, bonding, unloading, the energy check's samples, rolling), and the
top of a cProfile of the run; --out also stores a/R, d/R,
G, Gamma per contact size.  --repeat N runs the march N times more without
the profiler and reports their wall times and median (the profiler adds
about a tenth, and a shared machine's speed moves by more between runs).
Run it with OMP_NUM_THREADS=1 so the figures are one-core figures.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import pstats
import resource
import time
from dataclasses import replace

import numpy as np

from contactst._sweep.grid import PUBLISHED_MESH
from contactst.solver import (MeshOptions, SolverOptions, equilibrium, linalg, loading, rolling,
                              run_march)
from contactst.solver.bulk import Bulk
from contactst.solver.equilibrium import _MarchPattern
from contactst.solver.gel import Gel
from contactst.solver.surface import Surface


def _key(fn):
    """A function's key in pstats.Stats.stats."""
    code = fn.__code__
    return (code.co_filename, code.co_firstlineno, code.co_name)


def stat_of(stats: pstats.Stats, *funcs):
    """Calls and cumulative seconds of the given functions, summed."""
    n_tot, t_tot = 0, 0.0
    for fn in funcs:
        key = _key(fn)
        if key in stats.stats:
            cc, nc, tt, ct, callers = stats.stats[key]
            n_tot, t_tot = n_tot + nc, t_tot + ct
    return n_tot, t_tot


def called_from(stats: pstats.Stats, fn, caller) -> float:
    """Cumulative seconds of fn in its calls from caller."""
    entry = stats.stats.get(_key(fn))
    if entry is None:
        return 0.0
    return float(entry[4].get(_key(caller), (0, 0, 0.0, 0.0))[3])


def march_phases(stats: pstats.Stats, wall: float) -> dict:
    """Seconds of each phase of a march, from the profile.  A loading march
    bonds node after node: it loads until the next node touches, takes the
    fixed-contact tangent of the new contact set, unloads to P = 0 (the
    recorded state) and, at every energy_check_every-th size, solves the
    unloading curve's interior samples; a rolling march rolls the contact
    line between bonded sets."""
    unloading = called_from(stats, loading._unloading_curve, loading.run_loading_march)
    unload = called_from(stats, loading._unload, loading._unloading_curve)
    phases = {
        "loading to the next touch": called_from(stats, loading._next_touch,
                                                 loading.run_loading_march),
        "fixed-contact tangent after each bond": called_from(
            stats, equilibrium.fixed_contact_tangent, loading.run_loading_march),
        "unloading to P = 0": unload,
        "the energy check's unloading samples": unloading - unload,
        "tension curves": called_from(stats, loading._tension_curve, loading.run_loading_march),
        "rolling": called_from(stats, rolling._roll, rolling.run_rolling_march),
    }
    phases = {k: round(v, 2) for k, v in phases.items() if round(v, 2) > 0}
    phases["the rest"] = round(wall - sum(phases.values()), 2)
    return phases


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, default=1.0)
    ap.add_argument("--q", type=float, default=MeshOptions().q)
    ap.add_argument("--phi-max", type=float, default=90.0)
    ap.add_argument("--linear-solver", default=SolverOptions().linear_solver,
                    choices=linalg.BACKENDS)
    ap.add_argument("--record-every", type=int, default=SolverOptions().record_every)
    ap.add_argument("--energy-check-every", type=int,
                    default=SolverOptions().energy_check_every,
                    help="unloading samples (the energy check) at every n-th size (1: all)")
    ap.add_argument("--growth", default=SolverOptions().growth,
                    choices=("loading", "rolling", "auto"))
    ap.add_argument("--r-fine", type=float, default=None,
                    help=f"the fine zone's radius over R (default {MeshOptions().r_fine}; "
                         "the published table's: 3.5)")
    ap.add_argument("--published-mesh", action="store_true",
                    help="the published table's mesh (sweep/grid.py PUBLISHED_MESH), at --q")
    ap.add_argument("--tip-rings", type=int, default=SolverOptions().tip_rings,
                    help="cell layers around the contact line exempt from the fold guard "
                         "(the published table's loading marches: 2)")
    ap.add_argument("--repeat", type=int, default=0,
                    help="runs without the profiler after the profiled one (their median)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    if args.repeat < 0:
        ap.error("--repeat must be >= 0")

    if args.published_mesh:
        if args.r_fine is not None:
            ap.error("--published-mesh sets the fine zone's radius; drop --r-fine")
        mesh = replace(PUBLISHED_MESH, q=args.q)
    else:
        mesh = MeshOptions(q=args.q, r_fine=args.r_fine or MeshOptions().r_fine)
    opts = SolverOptions(mesh=mesh, linear_solver=args.linear_solver, growth=args.growth,
                         record_every=args.record_every, tip_rings=args.tip_rings,
                         energy_check_every=args.energy_check_every)
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    result = run_march(args.s, args.phi_max, opts)
    prof.disable()
    wall = time.perf_counter() - t0
    st = pstats.Stats(prof)
    parts = {
        "factorisation": (linalg.Factorization.__init__, linalg.PardisoFactorization.__init__),
        "symbolic analysis (PARDISO)": (linalg.PardisoAnalysis.__init__,),
        "back-substitution": (linalg.Factorization.solve, linalg.PardisoFactorization.solve),
        "tangent assembly": (Gel.tangent, Bulk.tangent_values,
                             Surface.local_hessians, _MarchPattern.matrix),
        "residual assembly": (Gel.residual,),
    }
    report = {
        "s": args.s, "q": args.q, "phi_max_deg": args.phi_max, "growth": args.growth,
        "r_fine": mesh.r_fine, "mesh": mesh.as_dict(), "tip_rings": args.tip_rings,
        "linear_solver": linalg.LinearSolver(args.linear_solver).backend,
        "unknowns": int(result.n_dofs), "contact_sizes": int(result.phi.size),
        "newton_iterations": int(result.newton_iterations.sum()),
        "factorisations": int(result.factorizations.sum()),
        "wall_s": round(wall, 1), "failure": result.failure,
        # peak resident memory of this process (Linux reports KiB)
        "peak_memory_GB": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20, 3),
    }
    if args.repeat:
        runs = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            run_march(args.s, args.phi_max, opts)
            runs.append(round(time.perf_counter() - t0, 1))
        report["wall_s_unprofiled"] = runs
        report["wall_s_unprofiled_median"] = float(np.median(runs))
    for label, funcs in parts.items():
        n, t = stat_of(st, *funcs)
        report[label] = {"calls": n, "total_s": round(t, 2),
                         "per_call_ms": round(1e3 * t / n, 2) if n else None}
    report["march_phases_s"] = march_phases(st, wall)
    print(json.dumps(report, indent=2))
    # The results themselves, so that a later run (another back end, another
    # optimisation) can be checked against this one.
    report["results"] = {
        "a_over_R": result.a_over_R.tolist(), "d_over_R": result.d_over_R.tolist(),
        "G": result.G.tolist(), "Gamma": result.Gamma.tolist(),
        # null where the energy check skipped the size (NaN is not JSON)
        "Gamma_work": [float(g) if np.isfinite(g) else None for g in result.Gamma_work],
    }
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(12)
    print(buf.getvalue())
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(report, fh, indent=2)


if __name__ == "__main__":
    main()
