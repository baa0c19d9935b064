"""Benchmark: what one Newton iteration's pieces cost on the published table's mesh.

    OMP_NUM_THREADS=1 python benchmarks/kernels.py [--s 1] [--repeat 40]
        [--out benchmarks/kernels-result.json]

At one strained state of the gel (random displacements of 0.1% of R, on the
published mesh, sweep/grid.py PUBLISHED_MESH) with a march's first contact
bonded (SolverOptions.a_seed), each piece is called --repeat times, the
pieces in turn, and the median time per call is reported (milliseconds):

- the bulk's element tangents in pattern order, by the structured kernel
  the solver uses (Bulk.element_block, which writes each block where it
  belongs) and by the dense product B^T A B it replaced
  (Bulk.dense_tangents, then packed);
- the rest of a tangent: the surface term's, and the assembly of both
  into the march's bordered matrix;
- one residual;
- a whole refresh of the factorisation (the tangent, its assembly and
  PARDISO's numeric factorisation) and one solve with it (with the
  residual check), when MKL is installed.

The per-call costs do not depend on the state's values.  One core: run it
with OMP_NUM_THREADS=1.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from contactst._sweep.grid import PUBLISHED_MESH
from contactst.solver.equilibrium import LinearContext, _MarchPattern
from contactst.solver.gel import Gel
from contactst.solver.options import SolverOptions
from contactst.solver.steps import seeded_contact


def packed(Kuu: np.ndarray, Kup: np.ndarray) -> np.ndarray:
    """Element matrices side by side in pattern order, as Bulk.element_block
    lays them out."""
    E = Kuu.shape[0]
    return np.hstack([Kuu.reshape(E, -1), Kup.reshape(E, -1),
                      Kup.transpose(0, 2, 1).reshape(E, -1)]).ravel()


def median_ms(pieces: dict, repeat: int) -> dict:
    """Median milliseconds per call of each callable, called in turn."""
    times = {name: [] for name in pieces}
    for f in pieces.values():
        f()  # first calls build caches
    for _ in range(repeat):
        for name, f in pieces.items():
            t0 = time.perf_counter()
            f()
            times[name].append(time.perf_counter() - t0)
    return {name: 1e3 * float(np.median(t)) for name, t in times.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--s", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=40)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")

    gel = Gel(args.s, PUBLISHED_MESH)
    x = 1e-3 * np.random.default_rng(0).standard_normal(gel.n_dofs)
    x[gel.fixed_dofs] = 0.0
    bulk = gel.bulk
    bonds, _ = seeded_contact(gel, SolverOptions().a_seed)
    pattern = _MarchPattern(gel)
    slots = pattern.for_bonds(bonds)
    bulk_values, surface_values = bulk.tangent_values(x), gel.surface_hessian_values(x)
    pieces = {
        "element tangents, structured (the solver's)": lambda: bulk.element_block(x),
        "element tangents, dense B^T A B, packed": lambda: packed(*bulk.dense_tangents(x)),
        "surface term's tangent": lambda: gel.surface_hessian_values(x),
        "assembly into the march's matrix": lambda: pattern.matrix(bulk_values, surface_values,
                                                                   slots),
        "residual": lambda: gel.residual(x),
    }
    linear = LinearContext(gel)
    if linear.solver.fast:
        lu = linear.factorize(bonds, x)
        b = np.random.default_rng(1).standard_normal(bonds.n_unknowns)
        pieces["tangent and factorisation (a refresh)"] = lambda: linear.factorize(bonds, x)
        pieces["one solve, with its residual check"] = lambda: lu.solve(b, 1e-2)
    ms = median_ms(pieces, args.repeat)
    structured = ms["element tangents, structured (the solver's)"]
    dense = ms["element tangents, dense B^T A B, packed"]
    rest = sum(ms[k] for k in ("surface term's tangent", "assembly into the march's matrix"))
    report = {"s": args.s, "unknowns": int(bonds.n_unknowns), "cells": int(bulk.dV.shape[0]),
              "quadrature_points_per_cell": int(bulk.dV.shape[1]), "repeat": args.repeat,
              "linear_solver": linear.solver.backend, "median_ms": ms,
              "dense_over_structured": dense / structured,
              # a whole tangent: element matrices in pattern order, surface term, assembly
              "tangent_ms": {"structured": structured + rest, "dense": dense + rest}}
    print(json.dumps(report, indent=2))
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(report, fh, indent=2)
            fh.write("\n")


if __name__ == "__main__":
    main()
