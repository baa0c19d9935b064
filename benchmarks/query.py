"""Benchmark: the query's speed.

    python benchmarks/query.py [--table FILE] [--n 100000] [--out FILE.json]

Measures: building the interpolant from the table (a copy of it without
its grid file, empty cache) and loading it from the cache; loading it from
the grid file beside the table (what the first query after an install
does); n random queries through `answer()` and through the Python API's
`query()` (inputs spread over the table's range, SI units); n queries
through `contactst query --batch` (CSV in, CSV out); and one `contactst
query` from the shell, wall time including Python start-up: the first with
an empty cache, from the grid file and (for comparison) from a copy of the
table without one, and the median of 10 after it.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from contactst._query import Table
from contactst._query.answer import answer
from contactst._query.cache import grid_file, load_interpolant
from contactst._query.table import shipped_table


def shell_call(table: Path, env: dict) -> float:
    """Wall time of one `contactst query` from the shell, s."""
    single = ["contactst", "query", "--table", str(table), "-W", "0.05", "--sigma", "0.04",
              "-E", "85e3", "-R", "1e-5", "--json"]
    t0 = time.perf_counter()
    subprocess.run(single, env=env, capture_output=True, check=False)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", type=Path, default=None)
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    table = args.table or shipped_table()
    res = {"table": str(table), "n": args.n, "date": time.strftime("%Y-%m-%d")}

    res["grid_file"] = grid_file(table).is_file()
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as bare:
        env = os.environ | {"CONTACTST_CACHE_DIR": cache}
        # the first shell call after an install: empty cache
        res["first_shell_call_s"] = shell_call(table, env)
        copy = Path(bare) / "table.h5"  # the same table without a grid file beside it
        shutil.copyfile(table, copy)
        with tempfile.TemporaryDirectory() as other:
            res["first_shell_call_without_grid_file_s"] = shell_call(
                copy, os.environ | {"CONTACTST_CACHE_DIR": other})
        os.environ["CONTACTST_CACHE_DIR"] = cache
        t0 = time.perf_counter()
        load_interpolant(table)
        res["load_grid_file_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        load_interpolant(copy)
        res["build_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        interp = load_interpolant(copy)
        res["load_cached_s"] = time.perf_counter() - t0

        rng = np.random.default_rng(1)
        n = args.n
        R = 10 ** rng.uniform(-6, -4, n)
        mu = 10 ** rng.uniform(2, 5, n)
        sigma = rng.uniform(0, 0.05, n)
        # W such that most queries fall inside the table
        W = 10 ** rng.uniform(-4, -1.5, n)
        t0 = time.perf_counter()
        out = answer(W, sigma, mu, R, interp)
        res["answer_s"] = time.perf_counter() - t0
        res["answer_inside_fraction"] = float(np.mean([e is None for e in out["error"]]))
        tab = Table(table)
        tab.interpolant  # noqa: B018 - loaded before the clock starts
        t0 = time.perf_counter()
        tab.query(W, sigma, R, mu=mu, outside="mask")
        res["query_api_s"] = time.perf_counter() - t0

        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as fh:
            fh.write("W,sigma,mu,R\n")
            for row in zip(W, sigma, mu, R):
                fh.write(",".join(f"{v:.6g}" for v in row) + "\n")
            csv_in = fh.name
        cmd = [sys.executable, "-m", "contactst.cli.main", "query", "--table", str(table)]
        t0 = time.perf_counter()
        subprocess.run(cmd + ["--batch", csv_in, "-o", os.devnull], env=env, capture_output=True)
        res["batch_cli_s"] = time.perf_counter() - t0
        Path(csv_in).unlink()

        times = [shell_call(table, env) for _ in range(10)]
        res["shell_call_median_s"] = statistics.median(times)
        res["shell_call_min_s"] = min(times)

    res = {k: round(v, 4) if isinstance(v, float) else v for k, v in res.items()}
    print(json.dumps(res, indent=1))
    if args.out:
        Path(args.out).write_text(json.dumps(res, indent=1) + "\n")


if __name__ == "__main__":
    main()
