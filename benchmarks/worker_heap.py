"""One march in a process started as a Dask nanny starts its workers, with and
without contactst's heap setting.

    python benchmarks/worker_heap.py [--s 10] [--phi-max 40]

A Dask nanny sets MALLOC_TRIM_THRESHOLD_=65536 in its workers' environment
(distributed.nanny.pre-spawn-environ), which freezes glibc's mmap threshold.
The same rolling march (converged mesh, one thread) is timed in fresh
processes: with the environment as it is, with that variable set, and with
it set plus sweep.memory.serve_arrays_from_the_heap(), which run_point calls
before every march, and the environment as it is plus that setting (what it
would do for a march outside a sweep); medians of --repeat runs,
interleaved.  Writes
benchmarks/worker-heap-result.json.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

OUT = Path(__file__).with_name("worker-heap-result.json")
ONE_THREAD = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
CHILD = """
import sys, time
from contactst._sweep import memory
from contactst.solver import SolverOptions, run_march
if sys.argv[3] == "heap":
    assert memory.serve_arrays_from_the_heap()
t = time.perf_counter()
run_march(float(sys.argv[1]), float(sys.argv[2]), SolverOptions(growth="rolling"))
print(time.perf_counter() - t)
"""


def timed(s: float, phi: float, env: dict, heap: bool) -> float:
    out = subprocess.run([sys.executable, "-c", CHILD, str(s), str(phi),
                          "heap" if heap else "as-is"],
                         env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--s", type=float, default=10.0)
    ap.add_argument("--phi-max", type=float, default=40.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    plain = os.environ | ONE_THREAD
    plain.pop("MALLOC_TRIM_THRESHOLD_", None)
    nanny = plain | {"MALLOC_TRIM_THRESHOLD_": "65536"}
    cases = {"plain_s": (plain, False), "nanny_env_s": (nanny, False),
             "nanny_env_with_heap_setting_s": (nanny, True),
             "plain_with_heap_setting_s": (plain, True)}
    runs = {k: [] for k in cases}
    for _ in range(args.repeat):  # interleaved, so a slow spell hits every case
        for k, (env, heap) in cases.items():
            runs[k].append(timed(args.s, args.phi_max, env, heap))
    out = {"s": args.s, "phi_max_deg": args.phi_max, "repeat": args.repeat,
           **{k: round(statistics.median(v), 2) for k, v in runs.items()},
           "runs_s": {k: [round(t, 2) for t in v] for k, v in runs.items()}}
    out["slowdown_nanny_env"] = round(out["nanny_env_s"] / out["plain_s"], 2)
    out["slowdown_with_heap_setting"] = round(out["nanny_env_with_heap_setting_s"]
                                              / out["plain_s"], 2)
    # what the setting does for a march outside a Dask worker (run_march, solve)
    out["plain_with_heap_setting_over_plain"] = round(out["plain_with_heap_setting_s"]
                                                      / out["plain_s"], 2)
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
