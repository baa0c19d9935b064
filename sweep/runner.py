"""Run a sweep: one march per grid point in worker processes (joblib, or a
Dask cluster through joblib's Dask backend), each finished point written to
the store by this (the parent) process as soon as it arrives."""

from __future__ import annotations

import math
import os
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from . import memory, provenance, store
from .grid import Job, SweepSpec


def run_point(point: dict, spec_json: str, role: str = "marches") -> dict:
    """One grid point's march, in a worker.  Never raises: an exception
    becomes a 'failed' record carrying its message, so one bad point cannot
    stop the sweep."""
    from contactst.solver import run_march

    spec = SweepSpec.from_json(spec_json)
    memory.serve_arrays_from_the_heap()
    memory.reset_peak()
    started, t0 = provenance.now(), time.perf_counter()
    result, failure = None, None
    try:
        h = point.get("thickness", math.inf)
        result = run_march(point["s"], spec.phi_max_deg, spec.solver_for(role, point["s"]),
                           thickness=None if math.isinf(h) else h,
                           poisson=point.get("poisson", 0.5))
        failure = result.failure
        status = "complete" if failure is None else "partial"
    except Exception as err:  # noqa: BLE001 - recorded, reported, and the sweep goes on
        status = "failed"
        failure = f"{type(err).__name__}: {err}"
        tb = traceback.format_exc(limit=3)
        failure += "\n" + tb[-2000:]
    return {"point": point, "role": role, "status": status, "failure": failure, "result": result,
            "wall_time": time.perf_counter() - t0, "peak_memory": memory.peak_bytes(),
            "started": started,
            "finished": provenance.now(), "host": provenance.host(), "pid": os.getpid()}


@dataclass
class SweepSummary:
    path: Path
    total: int
    skipped: int = 0                       # already in the file
    finished: list[dict] = field(default_factory=list)   # records written now
    interrupted: bool = False
    worker_error: str | None = None      # a worker died: the sweep stopped early
    wall_time: float = 0.0

    @property
    def not_complete(self) -> list[dict]:
        return [r for r in self.finished if r["status"] != "complete"]


def pending_jobs(spec: SweepSpec, done_labels: set[str]) -> list[Job]:
    """Marches still to compute, the most expensive first: larger s means a
    larger domain and slower Newton convergence, and starting the long jobs
    first keeps the last worker from finishing alone."""
    todo = [job for job in spec.jobs() if job.label not in done_labels]
    return sorted(todo, key=lambda job: -job.point["s"])


def run_sweep(spec: SweepSpec, path: Path, *, jobs: int = -1, backend: str = "loky",
              scheduler: str | None = None, overwrite: bool = False,
              on_start: Callable[[int, int], None] | None = None,
              on_record: Callable[[dict], None] | None = None) -> SweepSummary:
    """Compute every grid point not yet in `path` and store each as it finishes.

    backend "loky" (joblib's process pool, `jobs` workers; -1 = all cores) or
    "dask" (the Dask cluster at `scheduler`).  on_start(n_pending, n_total)
    and on_record(record) are the caller's progress hooks.  Ctrl-C stops the
    sweep with every finished point stored; the summary says so."""
    path = Path(path)
    with store.SweepLock(path):
        return _run_locked(spec, path, jobs, backend, scheduler, overwrite, on_start, on_record)


def _run_locked(spec, path, jobs, backend, scheduler, overwrite, on_start, on_record):
    import joblib

    provenance.software()  # the commit and versions as the run starts, not as it ends
    done = store.open_for_sweep(path, spec, overwrite=overwrite)
    todo = pending_jobs(spec, done)
    total = len(spec.jobs())
    summary = SweepSummary(path=path, total=total, skipped=total - len(todo))
    if on_start is not None:
        on_start(len(todo), summary.total)
    t0 = time.perf_counter()
    if not todo:
        return summary
    spec_json = spec.to_json()
    tasks = (joblib.delayed(run_point)(job.point, spec_json, job.role) for job in todo)
    # Set-up errors (no scheduler there, a wrong backend) are the caller's to
    # report; only what fails once marches run counts as a dead worker below.
    if backend == "dask":
        client = _dask_client(scheduler)
        config = joblib.parallel_config(backend="dask")
        n_jobs = -1
    elif backend == "loky":
        client = None
        config = joblib.parallel_config(backend="loky")
        n_jobs = jobs
    else:
        raise ValueError(f"unknown backend {backend!r}; choose 'loky' or 'dask'")
    try:
        with config:
            results = joblib.Parallel(n_jobs=n_jobs, return_as="generator_unordered")(tasks)
            for record in results:
                store.write_march(path, _job_of(record, todo), record)
                summary.finished.append(record)
                if on_record is not None:
                    on_record(record)
    except KeyboardInterrupt:
        summary.interrupted = True
    except store.StoreError:
        raise
    except Exception as err:  # noqa: BLE001 - a worker process died (out of memory, a crash)
        # run_point turns every error inside a march into a record, so what
        # arrives here is the death of a worker or of the cluster connection.
        # Which march it was running is not known; the finished ones are
        # stored, and a rerun computes the rest.
        summary.worker_error = f"{type(err).__name__}: {err}".splitlines()[0][:500]
    finally:
        if client is not None:
            client.close()
        summary.wall_time = time.perf_counter() - t0
    return summary


def _job_of(record: dict, todo: list[Job]) -> Job:
    for job in todo:
        if job.point == record["point"] and job.role == record["role"]:
            return job
    raise KeyError(record["point"])  # pragma: no cover - a worker returns the point it was given


def _dask_client(scheduler: str | None):
    try:
        from distributed import Client
    except ImportError:
        raise RuntimeError("the dask backend needs dask.distributed: "
                           "pip install 'contactst[dask]'") from None
    if not scheduler:
        raise ValueError("--backend dask needs --scheduler ADDRESS (e.g. tcp://host:8786)")
    try:
        return Client(scheduler, timeout=30)
    except (OSError, TimeoutError) as err:
        raise RuntimeError(f"cannot reach the Dask scheduler at {scheduler}: {err}") from None
