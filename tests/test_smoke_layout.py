"""The controllers package stays pure numpy: no mujoco, no mjship."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_controllers_import_neither_mujoco_nor_mjship():
    for path in (ROOT / "controllers").glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            for name in names:
                top = name.split(".")[0]
                assert top not in ("mujoco", "mjship", "dm_control"), f"{path.name} imports {name}"


def test_every_python_package_is_installed_by_pyproject():
    """A package missing from pyproject's list works from the checkout but not once installed."""
    import runpy
    import tomllib

    setuptools_config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(
        setuptools_config.get("packages") or runpy.run_path(str(ROOT / "setup.py"), run_name="setup")["packages"]()
    )
    # controllers/ is installed as mjship.controllers (setup.py), through the link mjship/controllers.
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "mjship").rglob("__init__.py")}
    found |= {
        ".".join(("mjship", *p.parent.relative_to(ROOT).parts)) for p in (ROOT / "controllers").rglob("__init__.py")
    }
    assert found <= listed, f"not installed: {sorted(found - listed)}"
