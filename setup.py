"""Only what pyproject.toml cannot say: the package list (found, plus models_xml/ as mjship.models_xml)."""

from pathlib import Path

from setuptools import find_packages, setup

HERE = Path(__file__).resolve().parent


def packages() -> list[str]:
    """Every package under mjship/ and controllers/, and the MJCF folder models_xml/ as mjship.models_xml."""
    return [*find_packages(where=str(HERE), include=["mjship", "mjship.*", "controllers", "controllers.*"]),
            "mjship.models_xml"]


if __name__ == "__main__":
    setup(packages=packages())
