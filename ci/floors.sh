#!/usr/bin/env bash
# The declared floors, tested: build the wheel, install it with every core dependency at its
# lowest declared version (and the test extras at theirs) in a fresh venv, and run the fast
# tests from a copy of tests/ outside the source tree, so they import the installed package.
#
#   bash ci/floors.sh            # from the repository root; ~4-6 min on 2 cores with a warm pip cache
#
# Keep FLOORS in step with pyproject.toml's lower bounds.
set -euo pipefail
cd "$(dirname "$0")/.."
FLOORS=(
    "mujoco==3.3.6" "dm-control==1.0.34" "numpy==2.0.2" "scipy==1.13.1" "matplotlib==3.9.0"
    "tqdm==4.66.0" "pillow==10.1.0"
    "pytest==8.0.0" "imageio-ffmpeg==0.5.1" "gymnasium==1.1.0" "dask[distributed]==2024.1.0"
)
start=$(date +%s)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python -m venv "$work/venv"
"$work/venv/bin/python" -m pip install --quiet --upgrade pip
"$work/venv/bin/python" -m pip wheel --quiet --no-deps --wheel-dir "$work/dist" .
"$work/venv/bin/python" -m pip install --quiet "${FLOORS[@]}"
"$work/venv/bin/python" -m pip install --quiet --no-deps "$work"/dist/mjship-*.whl
"$work/venv/bin/python" -m pip check
cp -r tests "$work/tests"
cp -r examples "$work/examples"
cp README.md "$work/README.md"  # tests/test_readme_snippets.py reads it
cat > "$work/pytest.ini" <<'INI'
[pytest]
pythonpath = .
testpaths = tests
markers = slow: long-running physics checks
INI
cd "$work"
"$work/venv/bin/python" - <<'PY'
import importlib.metadata as md
import mjship
assert "site-packages" in mjship.__file__, mjship.__file__  # the wheel, not the checkout
print("floors:", {p: md.version(p) for p in ("mujoco", "dm-control", "numpy", "scipy", "gymnasium")})
PY
# test_smoke_layout and test_architecture check the source tree's layout itself (they read
# mjship/ next to tests/): not tests of the installed wheel.
"$work/venv/bin/python" -m pytest -q -p no:cacheprovider -m "not slow" --ignore=tests/test_smoke_layout.py \
    --ignore=tests/test_architecture.py
echo "floors: passed in $(( $(date +%s) - start )) s"
