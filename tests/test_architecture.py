"""The package's architecture holds: no import cycles, the layers of :data:`ALLOWED` (no arrow from a lower
layer to a higher one), a light ``import mjship``, vessels only in their packages."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _modules() -> dict[str, Path]:
    out = {}
    for path in (ROOT / "mjship").rglob("*.py"):
        name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        out[name.removesuffix(".__init__")] = path
    # mjship/controllers is a link to controllers/, which rglob does not follow
    for path in (ROOT / "controllers").rglob("*.py"):
        name = ".".join(("mjship",) + path.relative_to(ROOT).with_suffix("").parts)
        out[name.removesuffix(".__init__")] = path
    return out


def _import_graph() -> dict[str, set[str]]:
    """Module -> the mjship modules it imports, at the top or inside a function."""
    modules = _modules()

    def resolve(target: str) -> str | None:
        while target and target not in modules:
            target = target.rpartition(".")[0]
        return target or None

    graph: dict[str, set[str]] = {m: set() for m in modules}
    for module, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            for target in targets:
                found = resolve(target) if target.startswith("mjship") else None
                # a module always imports the packages above it: not an edge of a cycle
                if found and found != module and not module.startswith(found + "."):
                    graph[module].add(found)
    return graph


# ---------------------------------------------------------------- layers
#: Which layer each module is in: a subpackage of mjship (or a top-level module) by its name, except
#: the modules below, which sit in another layer than their package.  A package's registry
#: (``mjship.vessels``, ``mjship.suite``) is above the modules it lists; ``mjship.native.vessel``
#: (the coupling the native hulls share, a core ``Vessel``) is above core while the compiled library
#: (``mjship.native``: build, mjcf) is below it; the OpenGL backend is below the task suite that renders.
LAYER_OF = {
    "mjship": "mjship",
    "mjship.vessels": "vessels registry",
    "mjship.suite": "suite registry",
    "mjship.native.vessel": "native.vessel",
    "mjship.render.backend": "render.backend",
}

#: Layer -> the layers it may import (the arrows of the house, from what the code does).  Bottom up:
#: controllers (pure numpy), the version and the compiled library import nothing of mjship; core is the
#: simulator on them; environment and metrics sit on core; the vessels on those, the native coupling
#: and the suite's task base; the registries list the vessels; scenario assembles them; render,
#: experiments, gym and the CLI are at the top.
ALLOWED: dict[str, set[str]] = {
    "controllers": set(),
    "_version": set(),
    "native": set(),
    "core": {"_version", "controllers", "native"},
    "environment": {"core"},
    "metrics": {"core"},
    "native.vessel": {"core"},
    "mjx": {"core", "native"},
    "render.backend": {"core"},
    "suite": {"core", "environment", "render.backend"},
    "vessels": {"controllers", "core", "environment", "native", "native.vessel", "suite"},
    "vessels registry": {"vessels"},
    "suite registry": {"vessels registry"},
    "scenario": {"controllers", "core", "environment", "metrics", "vessels", "vessels registry"},
    "render": {"core", "environment", "metrics", "render.backend", "scenario"},
    "experiments": {"controllers", "core", "environment", "metrics", "mjx", "scenario", "vessels", "vessels registry"},
    "gym": {"core", "environment", "mjx", "render.backend", "suite registry", "vessels", "vessels registry"},
    "cli": {
        "_version",
        "controllers",
        "core",
        "environment",
        "experiments",
        "metrics",
        "render",
        "render.backend",
        "scenario",
    },
    "__main__": {"cli"},
    "mjship": {"_version", "core", "scenario", "suite registry", "vessels registry"},
}


def _layer(module: str) -> str:
    if module in LAYER_OF:
        return LAYER_OF[module]
    for prefix in ("mjship.native.vessel", "mjship.render.backend"):
        if module.startswith(prefix + "."):
            return LAYER_OF[prefix]
    return module.split(".")[1]


def _imports() -> list[tuple[str, str, ast.AST]]:
    """(module, the mjship module it imports, the import node), at the top or inside a function.

    ``from package import submodule`` imports the submodule (its package's ``__init__`` runs, as for
    every import below a package: not an arrow); relative imports are resolved."""
    modules = _modules()

    def resolve(target: str) -> str | None:
        while target and target not in modules:
            target = target.rpartition(".")[0]
        return target or None

    out = []
    for module, path in modules.items():
        package = module if path.name == "__init__.py" else module.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                    base = ".".join(parts + ([node.module] if node.module else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
            for target in targets:
                found = resolve(target) if target.startswith("mjship") else None
                if found and found != module and not module.startswith(found + "."):
                    out.append((module, found, node))
    return out


def test_the_layer_table_is_a_layering():
    """Every layer named, and no arrow that goes round: lower layers never import higher ones."""
    assert {_layer(m) for m in _modules()} == set(ALLOWED)
    assert all(targets <= set(ALLOWED) and layer not in targets for layer, targets in ALLOWED.items())
    assert _cycles({layer: set(targets) for layer, targets in ALLOWED.items()}) == []


def test_every_import_follows_an_allowed_arrow():
    offending = sorted(
        {
            f"{module} -> {target}"
            for module, target, _ in _imports()
            if _layer(module) != _layer(target) and _layer(target) not in ALLOWED[_layer(module)]
        }
    )
    assert offending == []


def test_the_layer_check_sees_an_offending_import(monkeypatch):
    monkeypatch.setitem(ALLOWED, "core", ALLOWED["core"] - {"native"})
    with pytest.raises(AssertionError, match=r"mjship\.core\.engine -> mjship\.native"):
        test_every_import_follows_an_allowed_arrow()


# ---------------------------------------------------------------- named vessels
#: Imports of a named vessel's modules outside mjship/vessels/ that stay for now, each with its reason
#: (module, imported module).  Everything else asks the registry (mjship.vessels) or the VesselType.
EXCEPTIONS = {
    # the linear_algebra controller's `nominal` may name one of paper B's CyberShip parameter sets (its
    # default, "vessel", asks the VesselType: design_model)
    ("mjship.scenario.builders", "mjship.vessels.cybership.params"),
    # paper A's scenario types (its heading and route controllers, k = "auto", wheel-over) are built
    # on the paper's two plants: the five-state linear models and the container ship
    ("mjship.scenario.paper_a", "mjship.vessels.container.control_design"),
    ("mjship.scenario.paper_a", "mjship.vessels.container.dynamics"),
    ("mjship.scenario.paper_a", "mjship.vessels.container.params"),
    ("mjship.scenario.paper_a", "mjship.vessels.linear.models"),
    # paper A's report and runs: experiment code about those two plants
    ("mjship.experiments.paper_a.report", "mjship.vessels.linear.models"),
    ("mjship.experiments.paper_a.report_runs", "mjship.vessels.linear.models"),
    ("mjship.experiments.paper_a.runs", "mjship.vessels.container.params"),
    ("mjship.experiments.paper_a.runs", "mjship.vessels.linear.models"),
    # issue 14's sea-keeping report studies the CyberShip's station keeping (its bow thruster and keeper)
    ("mjship.experiments.sea_keeping.report", "mjship.vessels.cybership.dynamics"),
    ("mjship.experiments.sea_keeping.report", "mjship.vessels.cybership.station_keeping"),
}
#: isinstance checks against a class of a named vessel outside mjship/vessels/ that stay: (module, class).
ISINSTANCE_EXCEPTIONS: set[tuple[str, str]] = set()


def _named_vessel(module: str) -> bool:
    return module.startswith("mjship.vessels.") and module != "mjship.vessels.base"


def _outside_vessels(module: str) -> bool:
    return not (module == "mjship.vessels" or module.startswith("mjship.vessels."))


def test_no_named_vessel_imported_outside_the_vessel_packages():
    found = {(m, t) for m, t, _ in _imports() if _outside_vessels(m) and _named_vessel(t)}
    assert sorted(f"{m} -> {t}" for m, t in found - EXCEPTIONS) == []
    assert sorted(EXCEPTIONS - found) == []  # an exception no longer needed is removed


def _vessel_isinstances(tree: ast.AST) -> set[str]:
    """Classes ``C`` of ``isinstance(x, C)`` (or of a tuple of classes) in ``tree`` where ``C``, or the
    module ``m`` of ``m.C``, was imported from a named vessel's module."""
    vessel_names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and _named_vessel(node.module):
            vessel_names |= {alias.asname or alias.name for alias in node.names}
        elif isinstance(node, ast.Import):
            vessel_names |= {alias.asname or alias.name for alias in node.names if _named_vessel(alias.name)}
    found = set()
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "isinstance"):
            continue
        if len(node.args) != 2:
            continue
        classes = node.args[1].elts if isinstance(node.args[1], ast.Tuple) else [node.args[1]]
        for c in classes:
            if isinstance(c, ast.Name) and c.id in vessel_names:
                found.add(c.id)
            elif isinstance(c, ast.Attribute):
                root = c.value
                while isinstance(root, ast.Attribute):
                    root = root.value
                if (
                    isinstance(root, ast.Name)
                    and root.id in vessel_names | {"mjship"}
                    and (root.id != "mjship" or _named_vessel(ast.unparse(c.value)))
                ):
                    found.add(c.attr)
    return found


def test_the_isinstance_check_sees_a_vessel_class():
    source = (
        "from mjship.vessels.container.plant import RudderPlant\n"
        "from mjship.vessels.cybership import params as cp\n"
        "import mjship.vessels.otter.dynamics\n"
        "from mjship.core.simulate import Plant\n"
        "def f(x):\n"
        "    return isinstance(x, (Plant, RudderPlant)) or isinstance(x, cp.PlanarShipParams) "
        "or isinstance(x, mjship.vessels.otter.dynamics.OtterDynamics) or isinstance(x, Plant)\n"
    )
    assert _vessel_isinstances(ast.parse(source)) == {"RudderPlant", "PlanarShipParams", "OtterDynamics"}


def test_no_isinstance_against_a_vessel_class_outside_the_vessel_packages():
    found = {
        (module, name)
        for module, path in _modules().items()
        if _outside_vessels(module)
        for name in _vessel_isinstances(ast.parse(path.read_text()))
    }
    assert sorted(found - ISINSTANCE_EXCEPTIONS) == []
    assert sorted(ISINSTANCE_EXCEPTIONS - found) == []  # an exception no longer needed is removed


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycles():
    assert _cycles(_import_graph()) == []


def test_import_mjship_is_light():
    code = (
        "import sys, mjship, mjship.vessels; "
        "print(sorted(m for m in sys.modules if m.startswith(('mjship.render', 'matplotlib', 'mjship.vessels.'))))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "[]"


def test_the_vessel_registry_lists_every_vessel_package():
    import mjship

    packages = [p.parent.name for p in (ROOT / "mjship" / "vessels").glob("*/vessel.py")]
    # a vessel as data (mjship.vessels.hull_vessel) is one parameters module mjship/vessels/<name>.py with its VESSEL
    data = [p.stem for p in (ROOT / "mjship" / "vessels").glob("*.py") if "\nVESSEL = " in p.read_text()]
    packages = sorted(packages + data)
    # a second parameter set of a vessel package may be registered too, from another module of the
    # package that defines its VESSEL (the full-scale KVLCC2, mjship.vessels.kvlcc2.full)
    variants = {
        f"mjship.vessels.{p.parent.name}.{p.stem}": p.parent.name
        for p in (ROOT / "mjship" / "vessels").glob("*/*.py")
        if p.name != "vessel.py" and "\nVESSEL = " in p.read_text()
    }
    registry = mjship.vessels._REGISTRY
    assert sorted(n for n in mjship.vessels.names() if registry[n] not in variants) == packages
    assert sorted(variants) == sorted(registry[n] for n in mjship.vessels.names() if registry[n] in variants)
    assert all(package in packages for package in variants.values())
    for name in mjship.vessels.names():
        assert mjship.vessels.get(name).name == name


def test_no_vessel_name_outside_the_vessel_packages():
    """No comparison with a vessel's name outside mjship/vessels/; the only literals are paper A's
    report naming the two plants it studies (experiment data, like a scenario file)."""
    import mjship

    names = set(mjship.vessels.names())
    literals, comparisons = set(), []
    for module, path in _modules().items():
        if module.startswith("mjship.vessels.") or module == "mjship.vessels":
            continue
        tree = ast.parse(path.read_text())
        docstrings = {
            id(n.body[0].value)
            for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef))
            and n.body
            and isinstance(n.body[0], ast.Expr)
            and isinstance(n.body[0].value, ast.Constant)
        }
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and node.value in names and id(node) not in docstrings:
                literals.add((module, node.value))
            if isinstance(node, ast.Compare):
                for operand in [node.left, *node.comparators]:
                    if isinstance(operand, ast.Constant) and operand.value in names:
                        comparisons.append((module, node.lineno))
    assert comparisons == []
    assert literals <= {
        ("mjship.experiments.paper_a.mujoco_runs", "linear"),
        ("mjship.experiments.paper_a.mujoco_runs", "container"),
    }
