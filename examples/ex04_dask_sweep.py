"""A sweep on a Dask cluster, read back through contactst.Table.

Here the cluster is a LocalCluster of two single-threaded workers on this
machine; on a real cluster pass its scheduler's address instead
(``contactst sweep --backend dask --scheduler tcp://host:8786`` from the
shell).  The sweep file is written by this process only, after each march.

    python examples/ex04_dask_sweep.py [out.h5]
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

import contactst
from contactst.theory import jkr_work


def main(out: str | None = None) -> float:
    from distributed import LocalCluster

    out = Path(out or Path(tempfile.mkdtemp()) / "dask-sweep.h5")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        summary = contactst.sweep(out, s=[0.0, 10.0], a_max=0.2, mesh_ratio=1.2,
                                  backend="dask", scheduler=cluster.scheduler_address)
    print(f"{len(summary.finished)} marches in {out}, {summary.wall_time:.0f} s wall")
    import h5py

    with h5py.File(out, "r") as f:   # any HDF5 reader sees the same datasets
        g = f["marches/000_s=0"]
        a, w = g["a_over_R"][()], g["W_over_muR"][()]
    i = np.nanargmin(np.abs(a - 0.1))
    error = w[i] / jkr_work(a[i]) - 1
    print(f"s = 0 from the file, a/R = {a[i]:.3f}: W/(mu R) {100 * error:+.1f}% from JKR "
          "[dimensionless]")
    return float(error)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
