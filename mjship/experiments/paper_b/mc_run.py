"""Running a Monte Carlo experiment: chunks on an executor, then its outputs.

Output folder (locked while a run writes it, as ``mjship run``'s ``--out``: a second run into it,
``resume`` or not, is refused at once; :func:`folder_lock`)::

    run.json        the experiment (scenario, samples, seed, variants): --resume checks it
    chunks/*.npz    one file per finished chunk, written atomically as it finishes: every
                    sample's draws and scores, and the few trajectories fig3 draws (small),
                    and which chunk of which experiment it is: --resume checks every one
                    before it runs anything and refuses (exit 2, naming the file; nothing is
                    changed) one that is unreadable or not its chunk; delete that file and
                    --resume recomputes it (:func:`~mjship.experiments.paper_b.montecarlo.check_chunk`)
    samples.partial.csv  the rows of the chunks done so far, written as they finish (a run
                    stopped by Ctrl-C or SIGTERM leaves this, never a samples.csv)
    samples.csv     every sample: roots, gains, plant scale, disturbance seed, cost,
                    max/final error, diverged flag, reason and time
    summary.json    per controller: best sample, diverged count, empirical maximum cost
                    with its (eps, delta) guarantee
    fig3.png        paper B Fig. 3: the best, the worst and evenly spaced trials' trajectories
                    (the title says how many of how many), and the cost of every trial
    table1.md       paper B Table 1 with the paper's figures beside ours

Using a cluster: pass any :class:`concurrent.futures.Executor`, e.g. with Dask
``distributed.Client(...).get_executor()``; for Ray, a small Executor subclass
whose ``submit(fn, *args)`` returns ``ray.remote(fn).remote(*args).future()``.
The workers only need mjship installed; chunks are plain picklable dataclasses.
(Neither Dask nor Ray is a dependency; the tests use local thread and process pools.)
"""

from __future__ import annotations

import contextlib
import csv
import errno
import json
import os
from concurrent.futures import Executor, as_completed
from pathlib import Path

import numpy as np
from tqdm import tqdm

from mjship.core.outdir import Terminated
from mjship.core.output import write_json
from mjship.core.progress import stream as progress_stream
from mjship.core.schema import ScenarioError
from mjship.experiments.paper_b.montecarlo import (
    Chunk,
    ChunkError,
    Experiment,
    achieved_eps,
    check_chunk,
    default_executor,
    executor_workers,
    remove_half_saved,
    run_chunk,
    run_id,
    save_chunk,
    stop_workers,
)

#: Paper B Table 1 (minimum cost [m^2] and gains of the 1000-sample experiment).
PAPER_TABLE1 = {"C2": (9.419, (0.883, 0.027)), "C3": (8.161, (0.8827, 0.0269, 0.0011))}


class Interrupted(KeyboardInterrupt):
    """The run was stopped; ``done`` chunks are saved.  ``signal`` is ``"SIGTERM"`` or ``"SIGINT"``."""

    def __init__(self, done: int, total: int, signal: str = "SIGINT"):
        super().__init__(f"{done} of {total} chunks done")
        self.done, self.total, self.signal = done, total, signal

    @classmethod
    def by(cls, stop: KeyboardInterrupt, done: int, total: int) -> Interrupted:
        """The run stopped by ``stop`` (a :class:`~mjship.core.outdir.Terminated` is SIGTERM)."""
        return cls(done, total, "SIGTERM" if isinstance(stop, Terminated) else "SIGINT")


def prepare_folder(out: Path, experiment: Experiment, *, resume: bool, executor: Executor | None = None) -> int:
    """Create ``out`` with ``run.json``, or check it matches when resuming; return the chunk size.

    ``run.json`` records the chunk size used (the default one depends on the
    executor's workers: :func:`~mjship.experiments.paper_b.montecarlo.default_chunk`),
    so that a resumed run cuts the same chunks whatever runs it.
    """
    from mjship.core.outdir import check_out_folder

    config = run_config(experiment)
    run_file = out / "run.json"
    if resume:
        if not run_file.exists():
            raise ScenarioError(f"--resume: {out} holds no run (no run.json)")
        try:
            saved = json.loads(run_file.read_text())
        except (OSError, ValueError) as err:
            raise ScenarioError(f"--resume: {out}/run.json cannot be read ({err})") from None
        chunk = saved.pop("chunk", 500) if isinstance(saved, dict) else 500  # 500: before run.json said
        if saved != config:
            raise ScenarioError(
                f"--resume: {out}/run.json is a different experiment: {first_difference(saved, config)}"
            )
        return experiment.options["chunk"] or chunk
    if out.is_dir() and any(out.iterdir()) and str(out).strip() not in (".", ".."):
        raise ScenarioError(
            f"--out: {out} exists and is not empty: continue it with --resume (Python: "
            f"run_experiment(..., resume=True)), or name a new folder"
        )
    check_out_folder(out)
    out.mkdir(parents=True, exist_ok=True)
    workers = None if executor is None else executor_workers(executor)
    chunk = experiment.chunk_size(workers)
    write_json({**config, "chunk": chunk}, run_file)
    return chunk


def run_config(experiment: Experiment) -> dict:
    """``run.json``'s contents but the chunk size: the experiment as plain JSON."""
    from mjship.core.jsonout import dumps

    return json.loads(dumps(experiment.config()))


def check_saved_chunks(folder: Path, chunks: list[Chunk]) -> None:
    """Every chunk file already in ``folder`` is readable and is its chunk of this run (:func:`check_chunk`),
    else :class:`ChunkError`: the first bad file, and how many more there are.  Reads only."""
    bad: list[tuple[Path, str]] = []
    for chunk in chunks:
        path = folder / f"{chunk.name}.npz"
        if path.exists():
            try:
                check_chunk(path, chunk)
            except ChunkError as err:
                bad.append((path, str(err)))
    if bad:
        others = [path.name for path, _ in bad[1:]]
        more = ""
        if others:
            names = ", ".join(others[:3]) + (", ..." if len(others) > 3 else "")
            more = f" ({len(others)} more chunk file{'s are' if len(others) > 1 else ' is'} not usable either: {names})"
        raise ChunkError(f"--resume: {bad[0][1]}{more}")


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

    Each chunk is saved as soon as it finishes, and its rows go into
    ``samples.partial.csv`` as soon as every chunk before it (in the file's
    order) is there.  Only the chunks' scores (and the few trajectories ``fig3``
    draws) stay in memory.  The finished outputs (``samples.csv``,
    ``summary.json``, ``table1.md``, ``fig3.png``) appear only at the end, each
    written under a temporary name and renamed.  On KeyboardInterrupt (or the
    CLI's SIGTERM) the pending chunks are cancelled, ``samples.partial.csv`` gets
    every chunk done, and :class:`Interrupted` is raised; ``resume=True`` later
    runs only the rest.
    """
    out = Path(out)
    with folder_lock(out, resume=resume):
        return _run_locked(experiment, out, executor=executor, resume=resume, progress=progress)


@contextlib.contextmanager
def folder_lock(out: Path, *, resume: bool):
    """Hold ``out``'s lock (:func:`mjship.core.outdir.locked`, as ``mjship run`` does) for the whole run.

    A second run into the same folder, new or ``--resume``, is refused at once (:class:`OutputError`,
    "another mjship (pid N) is writing it now") instead of writing the same chunks beside the first.
    A new folder's missing parents are made for the lock file (and removed again if refused).
    """
    from mjship.core.outdir import _make_parents, _remove_empty, check_out_folder, locked, refuse_if_locked

    target = out.resolve() if out.is_symlink() else out
    if resume and not target.is_dir():
        # A run that has taken the lock but not yet made the folder is named; else prepare_folder says
        # that it holds no run.
        refuse_if_locked(target.absolute(), text=str(out))
        yield
        return
    made: list[Path] = []
    if not target.exists():
        check_out_folder(out)  # a usable name in a writable place, before anything is made
        try:
            made = _make_parents(target)
        except OSError as err:
            raise ScenarioError(f"--out: {out}: cannot create it: {err.strerror}") from None
    try:
        with locked(target.absolute(), text=str(out)):
            yield
    except BaseException:
        _remove_empty(made)
        raise


def _run_locked(experiment: Experiment, out: Path, *, executor, resume: bool, progress: bool) -> dict:
    """:func:`run_experiment` once ``out`` is locked."""
    saved_chunk = prepare_folder(out, experiment, resume=resume, executor=executor)
    folder = out / "chunks"
    # Each chunk file records the experiment (run.json's hash), its place and its samples: a resumed run
    # refuses any that is not its own, or unreadable, before it changes anything.
    chunks = experiment.chunks(saved_chunk, run=run_id({**run_config(experiment), "chunk": saved_chunk}))
    if resume:
        check_saved_chunks(folder, chunks)
    remove_half_saved(folder)  # an earlier run killed while saving a chunk
    todo = [c for c in chunks if not (folder / f"{c.name}.npz").exists()]
    own = executor is None and len(todo) > 0
    if own:
        executor = default_executor(len(todo), experiment.options["engine"])
    bar = tqdm(
        total=experiment.samples * len(experiment.variants),
        unit="sample",
        desc="monte carlo",
        disable=not progress,
        file=progress_stream(),  # one line per state outside a terminal
        initial=sum(c.stop - c.start for c in chunks if c not in todo),
    )
    stream = SampleStream(out, experiment, chunks)
    futures: dict = {}
    try:
        stream.mark_done([c.name for c in chunks if c not in todo])
        # In the file's order, so that its rows can be written while the later chunks run.
        futures = {executor.submit(run_chunk, c): c for c in sorted(todo, key=lambda c: c.name)}
        for future in as_completed(futures):
            chunk = futures.pop(future)  # drop the future (and its result) once handled
            result = future.result()
            try:
                save_chunk(folder, result, chunk.identity())
                stream.mark_done([chunk.name], result)
            except OSError as err:  # a full disk, a folder gone: stop now, not after every other chunk
                raise _cannot_save(err, out, folder / f"{chunk.name}.npz", chunks) from None
            del result
            bar.update(chunk.stop - chunk.start)
    except Exception:
        # A chunk that failed, or one that cannot be saved: the pending chunks are cancelled and the
        # workers stopped at once (their results would be thrown away), no temporary stays.
        for future in futures:
            future.cancel()
        if own:
            stop_workers(executor)
        remove_half_saved(folder)
        raise
    except KeyboardInterrupt as stop:
        for future in futures:
            future.cancel()
        if own:
            stop_workers(executor)
        bar.close()
        remove_half_saved(folder)  # stopped inside save_chunk: its temporary is no chunk
        done = stream.interrupted()
        raise Interrupted.by(stop, done, len(chunks)) from None
    finally:
        bar.close()
        stream.close()
    if own:
        executor.shutdown()
    results = [stream.scores[c.name] for c in chunks]
    summary = summarize(experiment, results)
    from mjship.core import runfolder
    from mjship.scenario.resolved import resolved

    summary["resolved_scenario"] = resolved(experiment.scenario)
    summary["provenance"] = runfolder.provenance()
    summary["chunks"] = {"size": chunks[0].stop - chunks[0].start, "count": len(chunks)}
    from mjship.experiments.paper_b.mc_plots import figure3

    # Everything under a temporary name first; summary.json, the sign of a finished run, last.
    temporary = [out / ".fig3.tmp.png", out / ".table1.md.tmp", out / ".summary.json.tmp"]
    try:
        figure3(temporary[0], stream.figure_data(results), title=experiment.scenario.name)
        write_table1(temporary[1], summary)
        write_json(summary, temporary[2])
        os.replace(stream.path, out / "samples.csv")
        os.replace(temporary[0], out / "fig3.png")
        os.replace(temporary[1], out / "table1.md")
        os.replace(temporary[2], out / "summary.json")
    except BaseException as stop:
        # Stopped (or failed) while finishing: no temporary file stays and nothing looks complete;
        # every chunk is saved, so --resume redoes only this stage.
        for path in temporary:
            path.unlink(missing_ok=True)
        if not (out / "summary.json").exists():
            for name in ("fig3.png", "table1.md"):
                (out / name).unlink(missing_ok=True)
            if (out / "samples.csv").exists():
                os.replace(out / "samples.csv", stream.path)
        if isinstance(stop, KeyboardInterrupt):
            raise Interrupted.by(stop, len(chunks), len(chunks)) from None
        raise
    return summary


def _cannot_save(err: OSError, out: Path, path: Path, chunks) -> OSError:
    """The error of a chunk that cannot be saved: the file, why, what is saved and ``--resume``."""
    folder = path.parent
    saved = sum(1 for c in chunks if (folder / f"{c.name}.npz").exists())
    why = err.strerror or str(err)
    hint = "free some space, then" if err.errno == errno.ENOSPC else "fix that, then"
    return OSError(
        err.errno,
        f"{why}; {saved} of {len(chunks)} chunks are saved in {out}/: {hint} continue with --resume",
        str(path),
    )


# ----------------------------------------------------------------- outputs
#: Where ``samples.csv``'s rows go while the run is going (renamed ``samples.csv`` when it is complete).
PARTIAL_SAMPLES = "samples.partial.csv"

#: A chunk's columns that stay in memory until the end (for the summary and fig3's cost panel).
SCORE_KEYS = ("name", "label", "p", "anti_windup", "sample", "roots", "gains", "cost", "max_error", "diverged", "scale")


class SampleStream:
    """``samples.partial.csv``, written chunk by chunk in the order of the chunks' names.

    A chunk that finishes before those ahead of it waits on disk (its chunk
    file), not in memory.  The rows are the same bytes, in the same order,
    whatever the chunking or the executor (``samples.csv`` is sorted by
    controller, then sample).
    """

    def __init__(self, out: Path, experiment: Experiment, chunks):
        self.folder = out / "chunks"
        self.path = out / PARTIAL_SAMPLES
        self.order = sorted(c.name for c in chunks)
        self.chunks = {c.name: c for c in chunks}
        self.width = max(v.p for v in experiment.variants) + 1
        self.stride = chunks[0].stride
        self.done: set[str] = set()
        self.next = 0
        self.scores: dict[str, dict] = {}
        self.shown: dict[str, dict] = {}  # per controller: fig3's trajectories (every stride-th, best, worst)
        self.fh = open(self.path, "w", newline="")
        self.writer = csv.writer(self.fh)
        self.writer.writerow(csv_header(self.width))

    def mark_done(self, names, result: dict | None = None) -> None:
        """Chunks ``names`` are saved; write every chunk now at the head of the queue."""
        self.done.update(names)
        while self.next < len(self.order) and self.order[self.next] in self.done:
            name = self.order[self.next]
            r = result if result is not None and result["name"] == name else self._load(name)
            self.writer.writerows(chunk_rows(r, self.width))
            self.scores[name] = {k: r[k] for k in SCORE_KEYS}
            self._keep_trajectories(r)
            self.next += 1
        self.fh.flush()

    def _load(self, name: str) -> dict:
        return check_chunk(self.folder / f"{name}.npz", self.chunks[name])

    def _keep_trajectories(self, r: dict) -> None:
        """Fold one chunk (taken in sample order) into its controller's fig3 selection."""
        s = self.shown.setdefault(
            r["label"], {"even": [], "best": None, "worst": None, "reference": r["reference"], "stride": self.stride}
        )
        rows = {int(k): i for i, k in enumerate(r["kept"])}
        for k, i in rows.items():
            if k % self.stride == 0:
                s["even"].append((k, r["trajectory"][i]))
        ok = np.flatnonzero(~r["diverged"])
        if len(ok):
            best, worst = ok[np.argmin(r["cost"][ok])], ok[np.argmax(r["cost"][ok])]
            if s["best"] is None or r["cost"][best] < s["best"][1]:
                s["best"] = (
                    int(r["sample"][best]),
                    float(r["cost"][best]),
                    r["trajectory"][rows[int(r["sample"][best])]],
                )
            if s["worst"] is None or r["cost"][worst] > s["worst"][1]:
                s["worst"] = (
                    int(r["sample"][worst]),
                    float(r["cost"][worst]),
                    r["trajectory"][rows[int(r["sample"][worst])]],
                )

    def figure_data(self, results: list[dict]) -> list[dict]:
        """Per controller: every sample's cost, and the shown trajectories with their sample numbers."""
        out = []
        for label in dict.fromkeys(r["label"] for r in results):
            rs = [r for r in results if r["label"] == label]
            s = self.shown[label]
            picked = dict(s["even"])
            roles = {k: "even" for k in picked}
            for role in ("worst", "best"):
                if s[role] is not None:
                    picked[s[role][0]] = s[role][2]
                    roles[s[role][0]] = role
            kept = sorted(picked)
            width = len(s["reference"])
            out.append(
                {
                    "label": label,
                    "sample": np.concatenate([r["sample"] for r in rs]),
                    "cost": np.concatenate([r["cost"] for r in rs]),
                    "diverged": np.concatenate([r["diverged"] for r in rs]),
                    "kept": np.array(kept, dtype=np.int64),
                    "role": [roles[k] for k in kept],
                    "trajectory": np.array([picked[k] for k in kept]).reshape(len(kept), -1, 2)
                    if kept
                    else np.zeros((0, width, 2)),
                    "stride": s["stride"],
                    "reference": s["reference"],
                }
            )
        return out

    def interrupted(self) -> int:
        """Rewrite ``samples.partial.csv`` with every chunk saved so far (in order); returns their count."""
        self.close()
        # The chunks of this run only (not a chunk's hidden temporary file, nor anything else there).
        names = [n for n in self.order if (self.folder / f"{n}.npz").exists()]
        tmp = self.path.with_name(f".{PARTIAL_SAMPLES}.tmp")
        with open(tmp, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(csv_header(self.width))
            for name in names:
                writer.writerows(chunk_rows(self._load(name), self.width))
        os.replace(tmp, self.path)
        return len(names)

    def close(self) -> None:
        if not self.fh.closed:
            self.fh.close()


def csv_header(width: int) -> list[str]:
    """``samples.csv``'s columns: roots r1.., gains k, K1.. padded to ``width`` (the largest p + 1)."""
    return (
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


def chunk_rows(r: dict, width: int) -> list[list]:
    """One chunk's rows of ``samples.csv``."""
    pad = width - r["roots"].shape[1]
    rows = []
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
    return rows


def sample_rows(results: list[dict]):
    """Header and rows of ``samples.csv`` for ``results`` (padded to the largest p among them)."""
    width = max(r["roots"].shape[1] for r in results) if results else 1
    return csv_header(width), [row for r in results for row in chunk_rows(r, width)]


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
