"""The package's structure, read from its source: imports form no cycle,
nothing installed imports research/, and every option field is one the
product reads."""

from __future__ import annotations

import ast
import dataclasses
import graphlib
import re
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def package_modules() -> dict[str, Path]:
    """Installed module name -> source file, from pyproject's package-dir."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    out = {}
    for package, folder in config["package-dir"].items():
        for path in sorted((ROOT / folder).glob("*.py")):
            name = package if path.stem == "__init__" else f"{package}.{path.stem}"
            out[name] = path
    return out


MODULES = package_modules()


def imported(name: str, path: Path) -> set[str]:
    """Every module of the package that `name` imports, at any depth of its code
    (function-local imports included: they hide cycles, they do not break them)."""
    is_package = path.stem == "__init__"
    base = name.split(".") if is_package else name.split(".")[:-1]
    targets = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            candidates = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                stem = base[:len(base) - node.level + 1]
                module = ".".join(stem + ([node.module] if node.module else []))
            else:
                module = node.module
            candidates = [f"{module}.{alias.name}" for alias in node.names] + [module]
        else:
            continue
        for c in candidates:
            if c in MODULES:
                targets.add(c)
                break
            parts = c.split(".")
            while parts and ".".join(parts) not in MODULES:
                parts.pop()
            if parts:
                targets.add(".".join(parts))
                break
    targets.discard(name)
    return targets


def test_the_package_is_found():
    assert {"contactst", "contactst.solver.march", "contactst._query", "contactst.cli.main"} \
        <= set(MODULES)


def test_no_import_cycle():
    graph = {name: imported(name, path) for name, path in MODULES.items()}
    try:
        graphlib.TopologicalSorter(graph).prepare()
    except graphlib.CycleError as err:
        pytest.fail(f"import cycle: {' -> '.join(err.args[1])}")


def test_nothing_installed_imports_research():
    for name, path in MODULES.items():
        text = path.read_text()
        assert not re.search(r"^\s*(from|import)\s+research\b", text, re.M), name
        assert "sys.path.insert" not in text, name


@pytest.mark.parametrize("cls_path", ["contactst.solver.options:SolverOptions",
                                      "contactst.solver.mesh:MeshOptions",
                                      "contactst._sweep.grid:SweepSpec"])
def test_every_option_field_is_read_by_the_product(cls_path):
    import importlib

    module, cls_name = cls_path.split(":")
    cls = getattr(importlib.import_module(module), cls_name)
    source = "\n".join(p.read_text() for p in MODULES.values())
    for field in dataclasses.fields(cls):
        # the class body declares a field without a dot: every `.name` is a read
        assert re.search(rf"\.{field.name}\b", source), \
            f"{cls_name}.{field.name} is read nowhere in the package"
