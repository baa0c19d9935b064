"""Where a result came from: package and library versions, git commit, host."""

from __future__ import annotations

import functools
import platform
import subprocess
from datetime import datetime, timezone
from pathlib import Path


def now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


@functools.cache
def git_commit() -> str:
    """The commit of the source tree contactst runs from ('+dirty' when it has
    uncommitted changes), or 'unknown' for an installed copy without git."""
    here = Path(__file__).resolve().parent
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                             text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=here, capture_output=True, text=True, timeout=10,
                               check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return sha + ("+dirty" if dirty else "")


@functools.cache
def software() -> dict:
    import h5py
    import numpy
    import scipy
    import skfem

    import contactst
    from contactst.solver.linalg import LinearSolver

    # The factorisation's library and the processor decide the last bits of a
    # result (the same code and inputs agree to ~1e-11 across machines).
    return {"contactst_version": contactst.__version__, "git_commit": git_commit(),
            "python": platform.python_version(), "numpy": numpy.__version__,
            "scipy": scipy.__version__, "scikit_fem": skfem.__version__,
            "h5py": h5py.__version__, "hdf5": h5py.version.hdf5_version,
            "linear_solver": LinearSolver("auto").backend,
            "mkl": _version("mkl"), "pypardiso": _version("pypardiso"),
            "machine": platform.machine()}


def _version(distribution: str) -> str:
    """An installed distribution's version, or 'not installed'."""
    from importlib import metadata

    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return "not installed"


def host() -> str:
    return platform.node()
