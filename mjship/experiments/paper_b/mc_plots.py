"""Paper B Fig. 3: trials' trajectories overlaid (a bounded, stated subset), and the cost of each trial."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def figure3(path: Path, results: list[dict], *, title: str = "") -> None:
    """One column per controller: trajectories of the trials shown (top), cost of every trial (bottom).

    A result whose dict has ``kept`` (the sample numbers of its ``trajectory`` rows, as
    :meth:`mjship.experiments.paper_b.mc_run.SampleStream.figure_data` gives) shows those
    trials only -- the best and worst converged ones in colour, the evenly spaced rest in
    blue -- and the panel's title says how many of how many; without ``kept`` every row of
    ``trajectory`` is a trial and all are shown.
    """
    labels = list(dict.fromkeys(r["label"] for r in results))
    fig, axes = plt.subplots(2, len(labels), figsize=(4.2 * len(labels), 7.5), squeeze=False, constrained_layout=True)
    for col, label in enumerate(labels):
        rs = [r for r in results if r["label"] == label]
        traj = np.concatenate([r["trajectory"] for r in rs])
        cost = np.concatenate([r["cost"] for r in rs])
        sample = np.concatenate([r["sample"] for r in rs])
        diverged = np.concatenate([r["diverged"] for r in rs])
        role = [x for r in rs for x in r.get("role", ["even"] * len(r["trajectory"]))]
        ax = axes[0, col]
        even = [t for t, x in zip(traj, role) if x == "even"]
        ax.add_collection(
            LineCollection(
                even,
                colors="tab:blue",
                linewidths=0.4,
                alpha=0.15 if len(traj) > 50 else 0.4,
                rasterized=True,
                label="trials" if even else None,
            )
        )
        for name, colour in (("best", "tab:green"), ("worst", "tab:red")):
            for t, x in zip(traj, role):
                if x == name:
                    ax.plot(t[:, 0], t[:, 1], color=colour, lw=1.0, label=f"{name} converged trial")
        ref = rs[0]["reference"]
        ax.plot(ref[:, 0], ref[:, 1], "k--", lw=1.2, label="reference")
        finite = traj[np.isfinite(traj).all(axis=-1)]
        if len(finite):
            lo, hi = finite.min(axis=0), finite.max(axis=0)
            pad = 0.05 * (hi - lo).max() or 0.5  # a trial that barely moved: still a visible window
            ax.set_xlim(lo[0] - pad, hi[0] + pad)
            ax.set_ylim(lo[1] - pad, hi[1] + pad)
        if all("kept" in r for r in rs):
            stride = rs[0].get("stride", 1)
            shown = f"{len(traj)} of {len(cost)} trials shown\n(best, worst" + (
                f", samples 0, {stride}, {2 * stride}, ...)" if stride > 1 else ", all)"
            )
        else:
            shown = f"{len(traj)} of {len(cost)} trials shown"
        ax.set(xlabel="x [m]", ylabel="y [m]")
        ax.set_title(f"({'abcdefgh'[2 * col % 8]}) trajectories of {label}: {shown}", fontsize=10)
        ax.set_aspect("equal", adjustable="box")
        ax.legend(loc="upper right", fontsize=8)
        ax = axes[1, col]
        ok = ~diverged
        ax.plot(sample[ok], cost[ok], ".", ms=2.5, color="tab:blue", label="cost")
        if ok.any():
            best = np.flatnonzero(ok)[np.argmin(cost[ok])]
            ax.plot(sample[best], cost[best], "r*", ms=10, label=f"min {cost[best]:.4g}")
        if diverged.any():
            # A diverged trial has no cost: mark it in a strip above the axes (at its trial number),
            # never at a made-up cost value on the cost axis.
            ax.plot(
                sample[diverged],
                np.full(diverged.sum(), 1.03),
                "|",
                transform=ax.get_xaxis_transform(),
                clip_on=False,
                color="tab:red",
                ms=8,
                label=f"diverged, no cost ({diverged.sum()}; strip above)",
            )
        ax.set(
            title=f"({'abcdefgh'[(2 * col + 1) % 8]}) trajectory cost of {label}",
            xlabel="trial",
            ylabel="cost eq. 29 [m^2]",
            yscale="log",
        )
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    if title:
        fig.suptitle(f"{title}: Monte Carlo experiment (paper B Fig. 3)")
    fig.savefig(path, dpi=90)
    plt.close(fig)
