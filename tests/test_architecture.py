"""The package in rooms (docs/architecture.md): each room's ``__init__`` says which
rooms it may import ("May import: ..."); every import of every module keeps to it,
the rooms' arrows form no circle, and no two modules import each other round."""

import ast
import re
import warnings
from pathlib import Path

import pytest

import teleop_gym

PACKAGE = Path(teleop_gym.__file__).parent
ROOMS = (
    "core",
    "model",
    "controllers",
    "world",
    "operators",
    "channel",
    "simulation",
    "envs",
    "scoring",
    "learning",
    "papers",
    "benchmark",
    "app",
)


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in PACKAGE.rglob("*.py")}


def _imports(path: Path) -> set[str]:
    """Every teleop_gym module that ``path`` imports, at the top or inside a function."""
    modules = _modules()
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if not node.module.startswith("teleop_gym"):
                continue
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                found.add(full if full in modules else node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("teleop_gym"))
    return found


def _room(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in ROOMS else None


def _allowed() -> dict[str, set[str]]:
    allowed = {}
    for room in ROOMS:
        doc = ast.get_docstring(ast.parse((PACKAGE / room / "__init__.py").read_text())) or ""
        match = re.search(r"May import: ([^.]*)\.", doc.replace("\n", " "))
        assert match, f"teleop_gym/{room}/__init__.py: no 'May import: ...' line"
        text = match.group(1)
        if text.startswith("every room"):
            allowed[room] = set(ROOMS) - {room}
        elif text.startswith("nothing"):
            allowed[room] = set()
        else:
            allowed[room] = {w.strip() for w in text.split("(")[0].split(",")}
        assert allowed[room] <= set(ROOMS), (room, allowed[room])
    return allowed


def test_every_module_lives_in_a_room():
    loose = sorted(m for m in _modules() if m not in ("teleop_gym", "teleop_gym.__main__"))
    assert [m for m in loose if _room(m) is None] == []


def _wrong_arrows(items) -> list[str]:
    allowed = _allowed()
    wrong = []
    for module, path in items:
        room = _room(module)
        if room is None:
            continue
        for target in _imports(path):
            other = _room(target)
            if other is not None and other != room and other not in allowed[room]:
                wrong.append(f"{module} -> {target} ({room} may not import {other})")
    return wrong


def test_no_import_runs_up_or_across_to_a_room_not_allowed():
    assert _wrong_arrows(sorted(_modules().items())) == []


def test_the_rooms_arrows_form_no_circle():
    allowed = _allowed()
    state: dict[str, int] = {}

    def visit(room, trail):
        if state.get(room) == 1:
            pytest.fail("circle of rooms: " + " -> ".join([*trail, room]))
        if state.get(room) == 2:
            return
        state[room] = 1
        for below in sorted(allowed[room]):
            visit(below, [*trail, room])
        state[room] = 2

    for room in ROOMS:
        visit(room, [])
    assert allowed["core"] == set() and allowed["app"] == set(ROOMS) - {"app"}


def test_no_two_modules_import_each_other_round():
    modules = _modules()
    graph = {m: {t for t in _imports(p) if t in modules and t != m} for m, p in modules.items()}
    # the root registers the ids (imported by many for ENV_IDS) and imports envs lazily
    graph["teleop_gym"] = set()
    state: dict[str, int] = {}
    circles = []

    def visit(module, trail):
        if state.get(module) == 1:
            circles.append(" -> ".join([*trail[trail.index(module) :], module]))
            return
        if state.get(module) == 2:
            return
        state[module] = 1
        for target in sorted(graph[module]):
            # a package's __init__ re-exporting its own modules is no circle
            if target.startswith(module + "."):
                continue
            visit(target, [*trail, module])
        state[module] = 2

    for module in sorted(graph):
        visit(module, [])
    assert circles == []


def test_the_check_fails_on_an_upward_arrow(tmp_path):
    """A kernel module that imported the CLI (even inside a function) is caught."""
    path = tmp_path / "arms.py"
    path.write_text(
        "def f():\n    from teleop_gym.app.cli import main\n    import teleop_gym.core.jit\n"
    )
    assert _imports(path) == {"teleop_gym.app.cli", "teleop_gym.core.jit"}
    wrong = _wrong_arrows([("teleop_gym.model.arms", path)])
    assert wrong == ["teleop_gym.model.arms -> teleop_gym.app.cli (model may not import app)"]


def test_one_module_per_name():
    names = {}
    for module in _modules():
        last = module.rsplit(".", 1)[-1]
        if last in ("__init__", "base") or module.count(".") < 2:
            continue
        names.setdefault(last, []).append(module)
    assert {k: v for k, v in names.items() if len(v) > 1} == {}


@pytest.mark.parametrize("old, new", sorted(teleop_gym.MOVED_MODULES.items()))
def test_an_old_import_path_warns_and_gives_the_new_module(old, new):
    import importlib
    import sys

    sys.modules.pop(old, None)  # as in a fresh process
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        module = importlib.import_module(old)
    assert module is importlib.import_module(new)
    assert any(issubclass(w.category, DeprecationWarning) and new in str(w.message) for w in caught)


def test_the_wheel_lists_every_package_of_the_tree():
    """pyproject.toml names its packages one by one: a new room left out of that list
    installs from a checkout (editable) but is missing from the wheel."""
    import tomllib

    pyproject = tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())
    listed = set(pyproject["tool"]["setuptools"]["packages"]) - {"teleop_gym.configs"}
    found = {_module_name(p) for p in PACKAGE.rglob("__init__.py") if "__pycache__" not in p.parts}
    assert found == listed
