"""The package's architecture holds: no import cycles, a light ``import mjship``, vessels only in their packages."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _modules() -> dict[str, Path]:
    out = {}
    for path in (ROOT / "mjship").rglob("*.py"):
        name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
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

    packages = sorted(p.parent.name for p in (ROOT / "mjship" / "vessels").glob("*/vessel.py"))
    assert sorted(mjship.vessels.names()) == packages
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
