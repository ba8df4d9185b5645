"""Only what pyproject.toml cannot say: the package list (found, plus models_xml/ as mjship.models_xml).

The top-level source folder ``controllers/`` is installed as ``mjship.controllers`` (through the link
``mjship/controllers -> ../controllers``), never as a top-level ``controllers`` package: that name is
taken on the package index, and installing mjship must neither clobber it nor be clobbered by it.
"""

from pathlib import Path

from setuptools import find_packages, setup

HERE = Path(__file__).resolve().parent


def packages() -> list[str]:
    """Every package under mjship/ (controllers/ as mjship.controllers), and models_xml/ as mjship.models_xml.

    Each vessel folder under models_xml/ (data only: MJCF, meshes, README) is declared as its own package
    ``mjship.models_xml.<vessel>``: setuptools installs a folder's data either way, but warns that an
    undeclared one "would be ignored" by a later release.
    """
    vessels = sorted(
        d.name for d in (HERE / "models_xml").iterdir() if d.is_dir() and not d.name.startswith((".", "_"))
    )
    return [
        *find_packages(where=str(HERE), include=["mjship", "mjship.*"]),
        "mjship.models_xml",
        *(f"mjship.models_xml.{name}" for name in vessels),
    ]


if __name__ == "__main__":
    setup(packages=packages())
