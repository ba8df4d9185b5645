import os

# Offscreen rendering anywhere in the suite goes through EGL unless the user chose.
os.environ.setdefault("MUJOCO_GL", "egl")
