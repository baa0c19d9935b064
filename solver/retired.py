"""Options that files of contactst 0.1.0 record and this version does not run.

They were switches of past-equator experiments (research/past-equator-notes.md).
Each is accepted when reading an old file at the value with which the march
was the one the product runs, and refused at any other value.
"""

from __future__ import annotations

SOLVER = {"roll_path": "chord", "roll_edges": 1, "refine_max": 0, "max_edge": None,
          "admissible": False, "nodal_guard": True, "remesh": None}
MESH = {"diagonal": "uniform", "diagonal_rows": None, "fan_r": None, "fan_levels": 1}


def drop(d: dict, retired: dict, what: str) -> dict:
    """`d` without the retired options, checked to be at their neutral values."""
    d = dict(d)
    for name, neutral in retired.items():
        if name in d:
            value = d.pop(name)
            if value != neutral:
                raise ValueError(f"{what} option {name} = {value!r} was an experiment that "
                                 "this version does not run (see research/)")
    return d
