# Importing mjship first chooses MuJoCo's OpenGL backend (MUJOCO_GL=egl unless set)
# before any test module imports mujoco itself, which would fix it for the session.
import mjship  # noqa: F401
