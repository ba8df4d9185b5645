"""mjship's version, from the installed distribution (standard library only: any layer may ask)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("mjship")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"
