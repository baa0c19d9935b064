"""Benchmark: the query's speed.

    python benchmarks/query.py [--table FILE] [--n 100000] [--out FILE.json]

Measures: building the interpolant from the table (no cache) and loading it
from the cache; n random queries through `answer()` (inputs spread over the
table's range, SI units); n queries through `contactst query --batch` (CSV
in, CSV out); and one `contactst query` from the shell, wall time including
Python start-up (median of 10).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from contactst._query.answer import answer
from contactst._query.cache import load_interpolant
from contactst._query.table import shipped_table


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", type=Path, default=None)
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    table = args.table or shipped_table()
    res = {"table": str(table), "n": args.n, "date": time.strftime("%Y-%m-%d")}

    with tempfile.TemporaryDirectory() as cache:
        os.environ["CONTACTST_CACHE_DIR"] = cache
        t0 = time.perf_counter()
        load_interpolant(table)
        res["build_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        interp = load_interpolant(table)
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

        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as fh:
            fh.write("W,sigma,mu,R\n")
            for row in zip(W, sigma, mu, R):
                fh.write(",".join(f"{v:.6g}" for v in row) + "\n")
            csv_in = fh.name
        env = os.environ | {"CONTACTST_CACHE_DIR": cache}
        cmd = [sys.executable, "-m", "contactst.cli.main", "query", "--table", str(table)]
        t0 = time.perf_counter()
        subprocess.run(cmd + ["--batch", csv_in, "-o", os.devnull], env=env, capture_output=True)
        res["batch_cli_s"] = time.perf_counter() - t0
        Path(csv_in).unlink()

        single = ["contactst", "query", "--table", str(table), "-W", "0.05", "--sigma", "0.04",
                  "-E", "85e3", "-R", "1e-5", "--json"]
        times = []
        for _ in range(10):
            t0 = time.perf_counter()
            subprocess.run(single, env=env, capture_output=True, check=False)
            times.append(time.perf_counter() - t0)
        res["shell_call_median_s"] = statistics.median(times)
        res["shell_call_min_s"] = min(times)

    res = {k: round(v, 4) if isinstance(v, float) else v for k, v in res.items()}
    print(json.dumps(res, indent=1))
    if args.out:
        Path(args.out).write_text(json.dumps(res, indent=1) + "\n")


if __name__ == "__main__":
    main()
