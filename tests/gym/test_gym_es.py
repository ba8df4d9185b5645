"""examples/train_es.py: the zero policy's return is the single environment's, and ES improves it."""

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import mjship.gym  # noqa: E402,F401

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow  # the fleet on the engine: 94 s on the shared 2-core VM (load 13)
@pytest.mark.skipif(not (ROOT / "examples" / "train_es.py").exists(), reason="examples/ is not installed")
def test_a_few_es_iterations_improve_the_return(tmp_path):
    out = subprocess.run(
        [
            sys.executable,
            str(ROOT / "examples" / "train_es.py"),
            "--iterations",
            "2",
            "--eval-episodes",
            "4",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    with open(tmp_path / "learning_curve.csv") as f:
        rows = list(csv.DictReader(f))
    returns = [float(r["mean_return"]) for r in rows]
    assert len(returns) == 3
    # iteration 0 scores the zero policy: the single Gymnasium env's return from the same starts
    env = gym.make("mjship/CyberShip-TrackCircle-v0")
    zero = []
    for seed in 10_000 + np.arange(4):
        env.reset(seed=int(seed))
        total, done = 0.0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(np.zeros(2))
            total += reward
            done = terminated or truncated
        zero.append(total)
    assert returns[0] == pytest.approx(np.mean(zero), abs=1e-9)
    assert 50 < returns[0] < 150  # the "~100" for doing nothing
    assert returns[2] > returns[0] + 50  # two ES steps already help
    assert (tmp_path / "learning_curve.png").stat().st_size > 10_000
