"""Running a Monte Carlo experiment: chunks on an executor, then its outputs.

Output folder::

    run.json        the experiment (scenario, samples, seed, variants): --resume checks it
    chunks/*.npz    one file per finished chunk, written atomically as it finishes
    samples.csv     every sample: roots, gains, plant scale, disturbance seed, cost,
                    max/final error, diverged flag, reason and time
    summary.json    per controller: best sample, diverged count, empirical maximum cost
                    with its (eps, delta) guarantee
    fig3.png        paper B Fig. 3: overlaid trajectories and cost per trial
    table1.md       paper B Table 1 with the paper's figures beside ours

Using a cluster: pass any :class:`concurrent.futures.Executor`, e.g. with Dask
``distributed.Client(...).get_executor()``; for Ray, a small Executor subclass
whose ``submit(fn, *args)`` returns ``ray.remote(fn).remote(*args).future()``.
The workers only need mjship installed; chunks are plain picklable dataclasses.
(Neither Dask nor Ray is a dependency; the tests use local thread and process pools.)
"""

from __future__ import annotations

import csv
import json
import sys
from concurrent.futures import Executor, as_completed
from pathlib import Path

import numpy as np
from tqdm import tqdm

from mjship.core.output import write_json
from mjship.core.schema import ScenarioError
from mjship.experiments.paper_b.montecarlo import (
    Experiment,
    achieved_eps,
    default_executor,
    load_chunk,
    run_chunk,
    save_chunk,
    stop_workers,
)

#: Paper B Table 1 (minimum cost [m^2] and gains of the 1000-sample experiment).
PAPER_TABLE1 = {"C2": (9.419, (0.883, 0.027)), "C3": (8.161, (0.8827, 0.0269, 0.0011))}


class Interrupted(KeyboardInterrupt):
    """The run was stopped; ``done`` chunks are saved."""

    def __init__(self, done: int, total: int):
        super().__init__(f"{done} of {total} chunks done")
        self.done, self.total = done, total


def prepare_folder(out: Path, experiment: Experiment, *, resume: bool) -> None:
    """Create ``out`` with ``run.json``, or check it matches when resuming."""
    from mjship.core.jsonout import dumps
    from mjship.core.outdir import check_out_folder

    config = json.loads(dumps(experiment.config()))
    run_file = out / "run.json"
    if resume:
        if not run_file.exists():
            raise ScenarioError(f"--resume: {out} holds no run (no run.json)")
        try:
            saved = json.loads(run_file.read_text())
        except (OSError, ValueError) as err:
            raise ScenarioError(f"--resume: {out}/run.json cannot be read ({err})") from None
        if saved != config:
            raise ScenarioError(
                f"--resume: {out}/run.json is a different experiment: {first_difference(saved, config)}"
            )
        return
    if out.is_dir() and any(out.iterdir()) and str(out).strip() not in (".", ".."):
        raise ScenarioError(f"--out: {out} exists and is not empty (use --resume to continue it)")
    check_out_folder(out)
    out.mkdir(parents=True, exist_ok=True)
    write_json(config, run_file)


def _setting_name(path: tuple) -> str:
    """A run.json key path as the user sets it: ``--samples``, ``--chunk ([montecarlo].chunk)``, ``[vessel].scale``."""
    flags = {
        ("samples",): "--samples",
        ("seed",): "--seed",
        ("scenario", "montecarlo", "chunk"): "--chunk ([montecarlo].chunk)",
        ("scenario", "montecarlo", "samples"): "[montecarlo].samples",
    }
    if path in flags:
        return flags[path]
    if len(path) >= 3 and path[0] == "scenario":
        return f"[{path[1]}]." + ".".join(map(str, path[2:]))
    if len(path) == 2 and path[0] == "scenario":
        return f"[{path[1]}]"
    return ".".join(map(str, path)) or "the experiment"


def first_difference(saved, now, path: tuple = ()) -> str:
    """The first setting that differs between two run.json contents, named as the user sets it."""
    if isinstance(saved, dict) and isinstance(now, dict):
        for key in sorted(set(saved) | set(now)):
            if saved.get(key) != now.get(key):
                return first_difference(saved.get(key), now.get(key), path + (key,))
    return f"{_setting_name(path)} was {json.dumps(saved)}, now {json.dumps(now)}"


def run_experiment(
    experiment: Experiment,
    out: str | Path,
    *,
    executor: Executor | None = None,
    resume: bool = False,
    progress: bool = True,
) -> dict:
    """Run (or finish) the experiment into ``out``; return the summary.

    Each chunk is saved as soon as it finishes.  On KeyboardInterrupt the
    pending chunks are cancelled, ``samples.csv`` gets what is done, and
    :class:`Interrupted` is raised; ``resume=True`` later runs only the rest.
    """
    out = Path(out)
    prepare_folder(out, experiment, resume=resume)
    folder = out / "chunks"
    chunks = experiment.chunks()
    todo = [c for c in chunks if not (folder / f"{c.name}.npz").exists()]
    own = executor is None and len(todo) > 0
    if own:
        executor = default_executor(len(todo))
    bar = tqdm(
        total=experiment.samples * len(experiment.variants),
        unit="sample",
        desc="monte carlo",
        disable=not progress,
        file=sys.stderr,
        initial=sum(c.stop - c.start for c in chunks if c not in todo),
    )
    futures = {}
    try:
        futures = {executor.submit(run_chunk, c): c for c in todo}
        for future in as_completed(futures):
            chunk = futures[future]
            save_chunk(folder, future.result())
            bar.update(chunk.stop - chunk.start)
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        if own:
            stop_workers(executor)
        bar.close()
        done = len(list(folder.glob("*.npz"))) if folder.exists() else 0
        write_samples(out, [load_chunk(p) for p in sorted(folder.glob("*.npz"))] if done else [])
        raise Interrupted(done, len(chunks)) from None
    finally:
        bar.close()
    if own:
        executor.shutdown()
    results = [load_chunk(folder / f"{c.name}.npz") for c in chunks]
    write_samples(out, results)
    summary = summarize(experiment, results)
    from mjship.core import runfolder
    from mjship.scenario.resolved import resolved

    summary["resolved_scenario"] = resolved(experiment.scenario)
    summary["provenance"] = runfolder.provenance()
    write_json(summary, out / "summary.json")
    write_table1(out / "table1.md", summary)
    from mjship.experiments.paper_b.mc_plots import figure3

    figure3(out / "fig3.png", results, title=experiment.scenario.name)
    return summary


# ----------------------------------------------------------------- outputs
def sample_rows(results: list[dict]):
    """Header and rows of ``samples.csv`` (roots r1.., gains k, K1.., padded to the largest p)."""
    width = max(r["roots"].shape[1] for r in results) if results else 1
    header = (
        ["controller", "p", "anti_windup", "sample"]
        + [f"r{j + 1}" for j in range(width)]
        + ["k"]
        + [f"K{j}" for j in range(1, width)]
        + [
            "plant_scale",
            "disturbance_seed",
            "cost",
            "max_error",
            "final_error",
            "diverged",
            "diverged_reason",
            "diverged_at",
        ]
    )
    rows = []
    for r in results:
        pad = width - r["roots"].shape[1]
        for i in range(len(r["sample"])):
            roots = [repr(float(v)) for v in r["roots"][i]] + [""] * pad
            gains = [repr(float(v)) for v in r["gains"][i]] + [""] * pad
            rows.append(
                [r["label"], int(r["p"]), bool(r["anti_windup"]), int(r["sample"][i])]
                + roots
                + [gains[0]]
                + gains[1:]
                + [
                    repr(float(r["scale"][i])),
                    int(r["disturbance_seed"][i]),
                    repr(float(r["cost"][i])),
                    repr(float(r["max_error"][i])),
                    repr(float(r["final_error"][i])),
                    int(bool(r["diverged"][i])),
                    str(r["reason"][i]),
                    repr(float(r["diverged_at"][i])),
                ]
            )
    return header, rows


def write_samples(out: Path, results: list[dict]) -> None:
    header, rows = sample_rows(sorted(results, key=lambda r: r["name"]))
    tmp = out / ".samples.csv.tmp"
    with open(tmp, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        writer.writerows(rows)
    tmp.replace(out / "samples.csv")


def summarize(experiment: Experiment, results: list[dict]) -> dict:
    """Best sample per controller and the empirical maximum with its Tempo & Ishii guarantee."""
    delta = experiment.options["delta"]
    controllers = {}
    for label in dict.fromkeys(r["label"] for r in results):
        rs = [r for r in results if r["label"] == label]
        cat = {
            k: np.concatenate([r[k] for r in rs])
            for k in ("sample", "roots", "gains", "cost", "max_error", "diverged", "scale")
        }
        ok = ~cat["diverged"]
        n = len(cat["cost"])
        entry = {
            "samples": n,
            "diverged": int((~ok).sum()),
            "p": int(rs[0]["p"]),
            "anti_windup": bool(rs[0]["anti_windup"]),
        }
        if ok.any():
            best = int(np.flatnonzero(ok)[np.argmin(cat["cost"][ok])])
            entry["best"] = {
                "sample": int(cat["sample"][best]),
                "cost": float(cat["cost"][best]),
                "roots": cat["roots"][best].tolist(),
                "k": float(cat["gains"][best][0]),
                "integral_gains": cat["gains"][best][1:].tolist(),
                "max_error": float(cat["max_error"][best]),
                "plant_scale": float(cat["scale"][best]),
            }
            entry["median_cost"] = float(np.median(cat["cost"][ok]))
        costs = np.where(ok, cat["cost"], np.inf)
        entry["empirical_max_cost"] = float(costs.max())  # inf if any sample diverged
        entry["empirical_max_cost_of_converged"] = float(cat["cost"][ok].max()) if ok.any() else None
        entry["guarantee"] = {
            "statement": "Prob{cost <= empirical_max_cost} >= 1 - eps with confidence 1 - delta",
            "eps": achieved_eps(n, delta),
            "delta": delta,
        }
        controllers[label] = entry
    return {
        "scenario": experiment.scenario.name,
        "samples": experiment.samples,
        "seed": experiment.seed,
        "eps": experiment.options["eps"],
        "delta": delta,
        "roots_range": experiment.options["roots_range"],
        "settings": experiment.scenario.settings,
        "controllers": controllers,
    }


def write_table1(path: Path, summary: dict) -> None:
    """Paper B Table 1 next to this run's minimum-cost samples."""
    lines = [
        f"# Table 1 - Monte Carlo experiment ({summary['scenario']}, {summary['samples']} samples each)",
        "",
        "| controller | minimum cost [m^2] | k | K1 | K2 | diverged | paper: cost | paper: gains |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, c in summary["controllers"].items():
        paper = PAPER_TABLE1.get(label.split("-")[0])
        paper_cost, paper_gains = (f"{paper[0]:g}", ", ".join(f"{g:g}" for g in paper[1])) if paper else ("-", "-")
        if "best" in c:
            ks = c["best"]["integral_gains"] + [None] * (2 - len(c["best"]["integral_gains"]))
            cells = [f"{c['best']['cost']:.4g}", f"{c['best']['k']:.4f}"] + [
                "-" if k is None else f"{k:.4g}" for k in ks[:2]
            ]
        else:
            cells = ["all diverged", "-", "-", "-"]
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {c['diverged']} | {paper_cost} | {paper_gains} |")
    lines += [
        "",
        "Gains from the roots by paper B eq. 30-31 (K1 in 1/s, K2 in 1/s^2 with Ts = the control period),",
        "as in its Table 1.  The paper's path, start and plant mismatch are not given, so only the ordering",
        "of the costs and the tuned k are comparable, not the absolute costs.",
    ]
    path.write_text("\n".join(lines) + "\n")
