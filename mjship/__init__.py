"""mjship: marine-vessel simulation on MuJoCo and ship trajectory-tracking control."""

from importlib.metadata import PackageNotFoundError, version

# A MUJOCO_GL the user set is checked before any mjship module imports mujoco (a bad value
# would make `import mujoco` fail); none is chosen here: see mjship.render.backend.
from mjship.render import backend as _backend

_backend.check_user_choice()

try:
    __version__ = version("mjship")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"
