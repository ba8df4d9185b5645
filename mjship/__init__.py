"""mjship: marine-vessel simulation on MuJoCo and ship trajectory-tracking control."""

from importlib import metadata as _metadata

try:
    __version__ = _metadata.version("mjship")
except _metadata.PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

# MuJoCo picks its OpenGL backend when it is first imported; choose it (EGL for
# headless rendering) before any mjship module imports mujoco.
import mjship.render  # noqa: F401,E402


def load_run(folder):
    """The log and summary of a run folder (see :func:`mjship.runfolder.load_run`)."""
    from mjship.runfolder import load_run as _load_run
    return _load_run(folder)
