"""The package layering, read from the imports: the pure core stays pure, routers stay at the top, and
tests share helpers through tests/helpers/ only."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STDLIB = set(sys.stdlib_module_names)


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), str(path))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names)
    return out


def _modules(folder: str) -> list[Path]:
    return sorted((ROOT / folder).rglob("*.py"))


def test_the_numerical_core_imports_only_numpy_scipy_and_itself() -> None:
    """app/dynamics and its sibling app/aerodynamics (the DATCOM methods)."""
    bad = {str(p.relative_to(ROOT)): sorted(m for m in _imports(p) if m.split(".")[0] not in STDLIB | {"numpy", "scipy"}
                                            and not m.startswith(("app.dynamics", "app.aerodynamics", "app.units")))
           for p in [*_modules("app/dynamics"), *_modules("app/aerodynamics")]}
    assert not {k: v for k, v in bad.items() if v}, bad


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


CORE = ("app.units", "app.timeutil", "app.configurations.deck")  # the deck reader: stdlib only (tested below)
FOUNDATION = ("app.config", "app.errors", "app.registry", "app.db", "app.schemas_common", "app.store_version",
              "app.read_cache", "app.known_names", "app.replicas")
WEB = ("app.limits", "app.uploads", "app.responses", "app.ingest.responses", "app.read_routing", "app.compute")


def _layer(module: str) -> int:
    """0 the pure core and unit constants, 1 settings, errors, names, the engine and the caches, 2 tables,
    schemas and option records, 3 services (everything of a domain but its web edge), 4 the web edge (routers, request
    dependencies), 5 the entry points (the app factory and the CLI)."""
    last = module.split(".")[-1]
    if module in ("app.main", "app.cli_entry") or module.startswith("app.cli"):
        return 5
    if last in ("router", "deps") or module in WEB:
        return 4
    if module.startswith(("app.dynamics", "app.aerodynamics")) or module in CORE:
        return 0
    if module in FOUNDATION:
        return 1
    return 2 if last in ("models", "schemas", "options") else 3


def test_no_module_imports_from_a_layer_above_its_own() -> None:
    known = {_module_name(p) for p in _modules("app")}
    bad = []
    for path in _modules("app"):
        name = _module_name(path)
        for m in _imports(path):
            if m in known and m != "app" and _layer(m) > _layer(name):
                bad.append(f"{name} (layer {_layer(name)}) imports {m} (layer {_layer(m)})")
    assert not bad, bad


def _package(module: str) -> str:
    """``app.query.curves`` -> ``app.query``; a top-level module (``app.errors``) is its own package."""
    return ".".join(module.split(".")[:2])


def _package_graph() -> dict[str, dict[str, list[str]]]:
    """package -> package it imports -> the module imports that make the edge (function-level imports too)."""
    known = {_module_name(p) for p in _modules("app")}
    graph: dict[str, dict[str, list[str]]] = {}
    for path in _modules("app"):
        name = _module_name(path)
        for m in sorted(_imports(path)):
            if m in known and m != "app" and _package(m) != _package(name):
                graph.setdefault(_package(name), {}).setdefault(_package(m), []).append(f"{name} -> {m}")
    return graph


def _cycles(graph: dict[str, dict[str, list[str]]]) -> list[list[str]]:
    """Every cycle a depth-first search meets (each closing edge once), as the packages around it."""
    state: dict[str, int] = {}
    path: list[str] = []
    found: list[list[str]] = []

    def visit(u: str) -> None:
        state[u] = 1
        path.append(u)
        for v in sorted(graph.get(u, {})):
            if state.get(v) == 1:
                found.append([*path[path.index(v):], v])
            elif v not in state:
                visit(v)
        state[u] = 2
        path.pop()

    for node in sorted(graph):
        if node not in state:
            visit(node)
    return found


def test_the_cycle_finder_finds_a_mutual_and_a_longer_cycle() -> None:
    mutual = {"a": {"b": ["a.x -> b.y"]}, "b": {"a": ["b.y -> a.z"]}}
    ring = {"a": {"b": []}, "b": {"c": []}, "c": {"a": []}, "d": {"a": []}}
    assert _cycles(mutual) == [["a", "b", "a"]]
    assert _cycles(ring) == [["a", "b", "c", "a"]]
    assert _cycles({"a": {"b": []}, "b": {}}) == []


def test_every_import_runs_downhill_between_packages() -> None:
    """No two packages of app/ import each other, directly or round a longer ring: the packages form a
    hierarchy, so each can be read (and tested) knowing only those below it."""
    graph = _package_graph()
    bad = [" -> ".join(c) + ": " + "; ".join(graph[c[-2]][c[-1]][:3]) for c in _cycles(graph)]
    assert not bad, bad


PURE_READERS = ("avl", "datcom", "datcom_echo", "daveml", "daveml_eval", "daveml_export", "daveml_model", "daveml_names",
                "jsbsim", "mathml", "names")


def test_the_file_readers_touch_no_database_and_no_web_framework() -> None:
    for path in [*(ROOT / "app" / "formats" / f"{name}.py" for name in PURE_READERS),
                 ROOT / "app" / "configurations" / "deck.py"]:
        name = path.stem
        heavy = {m for m in _imports(path) if m.split(".")[0] in ("sqlalchemy", "fastapi", "starlette", "pydantic")}
        upward = {m for m in _imports(path) if m.startswith("app.") and not m.startswith(
            ("app.formats", "app.dynamics", "app.registry", "app.units"))}
        assert not heavy and not upward, (name, heavy, upward)


def test_no_module_imports_a_router_but_the_app_factory() -> None:
    users = {str(p.relative_to(ROOT)) for p in _modules("app") for m in _imports(p)
             if m.endswith(".router") or ".router." in m} - {"app/main.py"}
    assert not users, users


def test_test_modules_share_helpers_only_through_tests_helpers() -> None:
    bad = sorted(f"{p.relative_to(ROOT)}: {m}" for folder in ("tests", "bench") for p in _modules(folder)
                 for m in _imports(p) if m.startswith("tests.") and not m.startswith("tests.helpers"))
    assert not bad, bad


ROW_OWNERS = {"Configuration": "app/configurations/service.py", "MassCase": "app/configurations/service.py",
              "Source": "app/sources/service.py"}


def test_configurations_and_sources_are_made_only_by_their_services() -> None:
    """No module but the owning service builds a Configuration, MassCase or Source row or inserts into its table
    (the seed, the importers and the API all go through ``add_configuration`` / ``add_source``)."""
    bad = []
    for path in _modules("app"):
        rel = str(path.relative_to(ROOT))
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Call):
                continue
            target = node.func
            if isinstance(target, ast.Name) and target.id == "insert" and node.args \
                    and isinstance(node.args[0], ast.Name):
                target = node.args[0]
            if isinstance(target, ast.Name) and target.id in ROW_OWNERS and ROW_OWNERS[target.id] != rel:
                bad.append(f"{rel}:{node.lineno} makes a {target.id}")
    assert not bad, bad


def test_the_client_needs_nothing_of_the_server() -> None:
    """app.client talks HTTP: it imports no web framework, ORM or server module, only what a notebook has."""
    allowed = STDLIB | {"httpx", "numpy", "pandas", "pyarrow", "xarray"}
    bad = {str(p.relative_to(ROOT)): sorted(m for m in _imports(p) if m.split(".")[0] not in allowed
                                            and not m.startswith("app.client") and m != "app")
           for p in _modules("app/client")}
    assert not {k: v for k, v in bad.items() if v}, bad


def test_the_readme_layout_names_every_package_and_module() -> None:
    readme = (ROOT / "README.md").read_text()
    layout = readme[readme.index("## Layout"):]
    layout = layout[:layout.find("\n## ", 5)] if "\n## " in layout[5:] else layout
    names = [f"`{p.name}/`" for p in sorted((ROOT / "app").iterdir()) if p.is_dir() and (p / "__init__.py").exists()]
    names += [f"`{p.name}`" for p in sorted((ROOT / "app").glob("*.py")) if p.name != "__init__.py"]
    missing = [n for n in names if n not in layout]
    assert not missing, missing


def test_routes_take_sessions_and_writers_through_the_dependency_aliases() -> None:
    """One style for dependencies (the full-stack template's): ``db: SessionDep`` (or ``ReadSessionDep``) and
    ``who: WriterDep``, never a route's own ``Depends(get_session)`` or ``Principal = Depends(writer)``."""
    bad = {str(p.relative_to(ROOT)): n for p in ROOT.glob("app/**/router.py")
           if (n := sum(p.read_text().count(s) for s in ("Depends(get_session)", "Depends(get_read_session)",
                                                         "Principal = Depends(")))}
    assert not bad, bad
