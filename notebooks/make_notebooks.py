"""Write the two notebooks' sources (python notebooks/make_notebooks.py from the repository root); tests/test_notebooks.py executes them."""

import nbformat as nbf


def nb(cells):
    book = nbf.v4.new_notebook()
    book.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    book.cells = [nbf.v4.new_markdown_cell(c[1]) if c[0] == "md" else nbf.v4.new_code_cell(c[1]) for c in cells]
    return book


first = nb(
    [
        (
            "md",
            "# A first run with mjship\n\nLoad a shipped scenario, run it, and plot what happened: paper B's CyberShip on the figure-eight under controller C2 (one integral action), started on the reference. Every column of the log has its unit in `mjship.core.runfolder`; the plots say them.",
        ),
        (
            "code",
            'import matplotlib.pyplot as plt\nimport numpy as np\n\nimport mjship\n\nprint(sorted(mjship.shipped_scenarios())[:8], "...")',
        ),
        (
            "md",
            "`load_scenario` validates the TOML before any work; `with_changes` is what `--set` does on the command line. Here: the first 100 s of the 400 s lap.",
        ),
        (
            "code",
            'scenario = mjship.load_scenario("eight").with_changes("scenario", duration=100.0)\nlog, setup = scenario.run()\nx, y = log.column("x"), log.column("y")\nref = setup.reference.position(log.t)\nerror = np.hypot(x - ref[:, 0], y - ref[:, 1])\nprint(f"largest position error over {log.t[-1]:.0f} s: {error.max():.2e} m")\nassert error.max() < 1e-3  # C2 keeps the ship on the reference it starts on',
        ),
        (
            "code",
            'fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))\nax1.plot(ref[:, 0], ref[:, 1], "k--", label="reference")\nax1.plot(x, y, label="ship")\nax1.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", title="track")\nax1.legend()\nax2.plot(log.t, 1e3 * error)\nax2.set(xlabel="time [s]", ylabel="position error [mm]", title="tracking error")\nfig.tight_layout()',
        ),
        (
            "md",
            "The same run from the command line writes a run folder (log, units, summary with the resolved scenario and versions): `mjship run eight --set scenario.duration=100.0 --out runs/first`.",
        ),
    ]
)

train = nb(
    [
        (
            "md",
            '# Training on the fleet vector environment\n\n`gym.make_vec(..., vectorization_mode="vector_entry_point")` gives N CyberShip hulls stepped together. A tiny random search over a linear policy `tanh(W obs + b)` on `track_circle` (return: the sum of per-step rewards in [0, 1]) shows the loop; `examples/train_es.py` is the full evolution strategy.',
        ),
        (
            "code",
            'import gymnasium as gym\nimport numpy as np\n\nimport mjship.gym  # noqa: F401  (registers the ids)\n\nN_OBS, N_ACT = 10, 2\nSCALE = np.array([0.3, 0.3, 1.0, 1.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.05])  # typical observation sizes\n\ndef episode_returns(thetas, seed, steps=150):\n    """Return of each policy (row of thetas) over `steps` control steps, all in one fleet, same starts."""\n    n = len(thetas)\n    env = gym.make_vec("mjship/CyberShip-TrackCircle-v0", num_envs=n, vectorization_mode="vector_entry_point", max_episode_steps=steps)\n    obs, _ = env.reset(seed=[seed] * n)\n    w, b = thetas[:, : N_ACT * N_OBS].reshape(n, N_ACT, N_OBS), thetas[:, N_ACT * N_OBS :]\n    total = np.zeros(n)\n    for _ in range(steps):\n        obs, reward, terminated, truncated, _ = env.step(np.tanh(np.einsum("nij,nj->ni", w, obs / SCALE) + b))\n        total += reward\n    env.close()\n    return total',
        ),
        (
            "code",
            'rng = np.random.default_rng(0)\nbest = np.zeros(N_ACT * N_OBS + N_ACT)\nbest_return = episode_returns(best[None], seed=1)[0]\nhistory = [best_return]\nfor iteration in range(6):\n    candidates = best + 0.3 * rng.standard_normal((31, best.size))\n    scores = episode_returns(np.vstack([best, candidates]), seed=1)\n    if scores.max() > best_return:\n        best, best_return = np.vstack([best, candidates])[scores.argmax()], scores.max()\n    history.append(best_return)\n    print(f"iteration {iteration}: best return {best_return:.1f} of 150")\nassert history[-1] > history[0]  # the search found a better policy than doing nothing',
        ),
        (
            "code",
            'import matplotlib.pyplot as plt\n\nplt.plot(history, "o-")\nplt.xlabel("iteration")\nplt.ylabel("return over 15 s (150 steps, max 150)")\nplt.title("random search on the fleet");',
        ),
    ]
)
nbf.write(first, "notebooks/first_run.ipynb")
nbf.write(train, "notebooks/train_vector_env.ipynb")
