"""The service side's layout: no import cycles, the allowed arrows only, one router per resource.

A small AST walk (every ``import`` anywhere in a module, also inside functions) instead of a
dependency: the three packages are small and the rules are few.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = {
    "motionstore": ROOT / "libs" / "motionstore" / "src" / "motionstore",
    "motionapi": ROOT / "services" / "api" / "src" / "motionapi",
    "motionworker": ROOT / "services" / "worker" / "src" / "motionworker",
}
# What each package may import of ours (ARCHITECTURE.md, "Allowed arrows only").
ALLOWED = {
    "motionstore": {"motionstore"},
    "motionapi": {"motionapi", "motionstore", "motionmodel"},
    "motionworker": {"motionworker", "motionstore", "motionmodel"},
}
OURS = {"motionstore", "motionapi", "motionworker", "motionmodel"}


def modules(package: str) -> dict[str, Path]:
    root = PACKAGES[package]
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = [package, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def imports_of(name: str, path: Path) -> Iterator[str]:
    """The absolute module names ``name`` imports (``from a import b`` yields ``a.b`` when that is
    a module, else ``a``)."""
    is_package = path.name == "__init__.py"
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".")
                base = base[: len(base) - node.level + (1 if is_package else 0)]
                module = ".".join([*base, node.module] if node.module else base)
            else:
                module = node.module or ""
            yield module
            yield from (f"{module}.{alias.name}" for alias in node.names)


def graph() -> dict[str, set[str]]:
    known = {name: path for package in PACKAGES for name, path in modules(package).items()}
    return {
        name: {target for target in imports_of(name, path) if target in known and target != name}
        for name, path in known.items()
    }


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in edges.get(node, ()):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                component.append(top)
                if top == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(edges):
        if node not in index:
            visit(node)
    return found


def test_the_cycle_finder_finds_a_cycle() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles() -> None:
    assert cycles(graph()) == []


@pytest.mark.parametrize("package", sorted(PACKAGES))
def test_only_the_allowed_arrows(package: str) -> None:
    wrong = sorted(
        f"{name} -> {target}"
        for name, path in modules(package).items()
        for target in imports_of(name, path)
        if target.split(".")[0] in OURS and target.split(".")[0] not in ALLOWED[package]
    )
    assert wrong == []


def test_each_motionstore_module_imports_on_its_own() -> None:
    # In a fresh interpreter, each module imported with every motionstore module forgotten
    # first (third-party packages stay loaded, which keeps this fast): an import that only works
    # after another module was imported (a hidden cycle, a table a foreign key names but nobody
    # imported) fails here.
    script = (
        "import importlib, sys\n"
        "for n in sys.argv[1:]:\n"
        "    for m in [m for m in sys.modules if m.split('.')[0] == 'motionstore']:\n"
        "        del sys.modules[m]\n"
        "    try:\n"
        "        importlib.import_module(n)\n"
        "        from sqlalchemy.orm import configure_mappers\n"
        "        configure_mappers()\n"
        "    except Exception as exc:\n"
        "        print(f'{n}: {type(exc).__name__}: {exc}')\n"
    )
    run = subprocess.run(
        [sys.executable, "-c", script, *sorted(modules("motionstore"))], capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines() == []


def test_one_router_per_resource() -> None:
    from fastapi import APIRouter

    from motionapi.routes import ROUTERS

    routers = [name for name in modules("motionapi") if name.endswith(".router")]
    assert len(routers) == len(ROUTERS) == len({id(r) for r in ROUTERS})
    for name in routers:
        source = modules("motionapi")[name].read_text()
        assert source.count("APIRouter(") == 1, f"{name} defines more than one router"
    assert all(isinstance(r, APIRouter) for r in ROUTERS)
