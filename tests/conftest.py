import os

# Offscreen rendering anywhere in the suite goes through EGL unless the user chose.
os.environ.setdefault("MUJOCO_GL", "egl")

# Importing mjship.render before any test module imports mujoco lets mjship check the backend
# (mjship.render.backend) while MuJoCo has not yet fixed it for the session.
import mjship.render  # noqa: E402,F401
