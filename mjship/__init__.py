"""mjship: marine-vessel simulation on MuJoCo and ship trajectory-tracking control."""

# MuJoCo picks its OpenGL backend when it is first imported; choose it (EGL for
# headless rendering) before any mjship module imports mujoco.
import mjship.render  # noqa: F401,E402
