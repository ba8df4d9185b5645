"""mjship's version, from the installed distribution (standard library only: any layer may ask).

Read when first asked for (``importlib.metadata`` costs tens of milliseconds to import, which a
run that never asks should not pay)."""

from __future__ import annotations

from functools import cache


@cache
def version() -> str:
    """The installed distribution's version, or ``0+unknown`` in a source tree never installed."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as installed

    try:
        return installed("mjship")
    except PackageNotFoundError:
        return "0+unknown"


def __getattr__(name: str) -> str:
    if name == "__version__":
        return version()
    raise AttributeError(f"module 'mjship._version' has no attribute {name!r}")
