"""``mjship mc SCENARIO --samples N --out DIR``: paper B's Monte Carlo tuning ([montecarlo]) or a
Monte Carlo over any scenario parameters ([sweep], any vessel)."""

from __future__ import annotations

import sys
from pathlib import Path

from mjship.cli.common import add_overrides, note_seed, scenario_from_args


def cmd_mc(args) -> int:
    from mjship.cli.main import UsageError
    from mjship.experiments.paper_b.mc_run import Interrupted, run_experiment
    from mjship.experiments.paper_b.montecarlo import Experiment

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be at least 1, got {args.workers}")
    scenario = scenario_from_args(args)
    note_seed(args.seed, "--seed")
    if "sweep" in scenario.data:
        return _cmd_sweep(args, scenario)
    if args.chunk is not None:
        scenario = scenario.with_changes("montecarlo", chunk=args.chunk)
    if args.engine is not None:
        scenario = scenario.with_changes("montecarlo", engine=args.engine)
    experiment = Experiment.from_scenario(scenario, samples=args.samples, seed=args.seed)
    if experiment.options["engine"] == "mjx" and (args.workers is not None or args.scheduler is not None or args.dask):
        flag = "--workers" if args.workers is not None else ("--scheduler" if args.scheduler is not None else "--dask")
        raise UsageError(f"{flag}: the mjx engine runs its chunks in this process (JAX parallelises on its device)")
    if args.scheduler is not None or args.dask:
        return _on_dask(args, experiment)
    executor = None
    if args.workers is not None:
        from concurrent.futures import ProcessPoolExecutor

        from mjship.core.outdir import default_sigterm

        executor = ProcessPoolExecutor(max_workers=args.workers, initializer=default_sigterm)
    try:
        summary = run_experiment(
            experiment, Path(args.out), executor=executor, resume=args.resume, progress=not args.quiet
        )
    except Interrupted as stop:
        return _interrupted(args, stop)
    except BaseException:
        if executor is not None:  # a chunk failed or could not be saved: the other workers' chunks are lost anyway
            from mjship.experiments.paper_b.montecarlo import stop_workers

            stop_workers(executor)
        raise
    finally:
        if executor is not None:
            executor.shutdown(cancel_futures=True)
    return _report(args, summary)


def _interrupted(args, stop) -> int:
    """The line and exit status of a run stopped by Ctrl-C (130) or SIGTERM (143), its chunks saved."""
    print(
        f"mjship: interrupted: {stop.done} of {stop.total} chunks saved in {args.out}/ "
        f"(samples.partial.csv has their rows); continue with --resume",
        file=sys.stderr,
    )
    return 143 if stop.signal == "SIGTERM" else 130


def _on_dask(args, experiment) -> int:
    """``--scheduler ADDRESS`` / ``--dask``: the same run on a Dask cluster (mjship.experiments.mc_dask)."""
    from mjship.cli.main import UsageError
    from mjship.experiments.mc_dask import DaskUnavailable, dask_executor
    from mjship.experiments.paper_b.mc_run import Interrupted, run_experiment

    if args.scheduler is not None and args.dask:
        raise UsageError("give --scheduler ADDRESS or --dask, not both")
    try:
        with dask_executor(scheduler=args.scheduler, workers=args.workers) as executor:
            summary = run_experiment(
                experiment, Path(args.out), executor=executor, resume=args.resume, progress=not args.quiet
            )
    except DaskUnavailable as err:
        raise UsageError(str(err)) from None
    except Interrupted as stop:
        return _interrupted(args, stop)
    return _report(args, summary)


def _report(args, summary) -> int:
    for label, c in summary["controllers"].items():
        best = c.get("best")
        gains = (
            ""
            if best is None
            else ", ".join(
                [f"k = {best['k']:.4f}"] + [f"K{j + 1} = {g:.4g}" for j, g in enumerate(best["integral_gains"])]
            )
        )
        cost = "all diverged" if best is None else f"min cost {best['cost']:.4g} m^2 ({gains})"
        print(f"{label}: {cost}; {c['diverged']} of {c['samples']} diverged")
    print(f"-> {args.out}/ (samples.csv, summary.json, table1.md, fig3.png)")
    return 0


def _cmd_sweep(args, scenario) -> int:
    """The scenario's ``[sweep]``: any vessel, any controller, samples through the scenario API."""
    import contextlib
    import csv

    from mjship.cli.main import UsageError
    from mjship.core import runfolder
    from mjship.core.output import atomic_directory, write_json
    from mjship.experiments.sweep import Sweep
    from mjship.scenario.resolved import resolved

    if args.resume:
        raise UsageError("--resume: a [sweep] runs in one go (no chunk files to resume from)")
    if args.engine is not None:
        raise UsageError("--engine: a [sweep] runs its samples as single scenarios (the engine is [montecarlo]'s)")
    if args.chunk is not None:
        scenario = scenario.with_changes("sweep", chunk=args.chunk)
    sweep = Sweep.from_scenario(scenario, samples=args.samples, seed=args.seed)
    if args.scheduler is not None and args.dask:
        raise UsageError("give --scheduler ADDRESS or --dask, not both")
    with contextlib.ExitStack() as stack:
        executor = None
        if args.scheduler is not None or args.dask:  # the chunks on Dask (mjship.experiments.mc_dask)
            from mjship.experiments.mc_dask import DaskUnavailable, dask_executor

            try:
                executor = stack.enter_context(dask_executor(scheduler=args.scheduler, workers=args.workers))
            except DaskUnavailable as err:
                raise UsageError(str(err)) from None
        elif args.workers is not None and args.workers > 1:
            from concurrent.futures import ProcessPoolExecutor

            from mjship.core.outdir import default_sigterm

            executor = ProcessPoolExecutor(max_workers=args.workers, initializer=default_sigterm)
            stack.callback(executor.shutdown, cancel_futures=True)
        with atomic_directory(args.out) as tmp:
            rows = sweep.run(executor)
            columns = ["sample", *sorted(sweep.options["ranges"]), "score", "diverged", "reason"]
            with open(tmp / "samples.csv", "w", newline="") as fh:
                writer = csv.DictWriter(fh, fieldnames=columns)
                writer.writeheader()
                writer.writerows(rows)
            summary = sweep.summary(rows)
            summary["resolved_scenario"] = resolved(scenario)
            summary["provenance"] = runfolder.provenance()
            write_json(summary, tmp / "summary.json")
    best = summary["best"]
    found = (
        "all diverged"
        if best is None
        else (
            f"best {summary['score']} = {best['score']:.4g} at "
            + ", ".join(f"{k} = {best[k]:.4g}" for k in sorted(sweep.options["ranges"]))
        )
    )
    print(
        f"{scenario.name}: {found}; {summary['diverged']} of {sweep.samples} diverged -> {args.out}/ "
        "(samples.csv, summary.json)"
    )
    return 0


def register(sub) -> None:
    p = sub.add_parser("mc", help="Monte Carlo: paper B's C1/C2/C3 tuning ([montecarlo]) or a [sweep] of any scenario")
    p.add_argument(
        "scenario",
        help="scenario with a [montecarlo] table (e.g. paper-b-mc-eight) or a [sweep] table "
        "(e.g. container-mc-tytus-heading)",
    )
    p.add_argument("--out", required=True, help="output folder (new, or an interrupted run with --resume)")
    p.add_argument(
        "--samples",
        type=int,
        default=None,
        help="samples per controller (default: [montecarlo].samples, else Tempo & Ishii from eps, delta)",
    )
    p.add_argument("--seed", type=int, default=None, help="master seed (default: [scenario].seed)")
    p.add_argument("--resume", action="store_true", help="continue an interrupted run in --out")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per CPU)")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run the chunks on this Dask scheduler (tcp://host:8786; needs mjship[dask])",
    )
    p.add_argument(
        "--dask",
        action="store_true",
        help="run the chunks on a Dask LocalCluster of --workers processes (needs mjship[dask])",
    )
    p.add_argument("--chunk", type=int, default=None, help="samples per batch (default: [montecarlo].chunk)")
    p.add_argument(
        "--engine",
        choices=("mujoco", "mjx"),
        default=None,
        help="the samples' physics (default: [montecarlo].engine, mujoco; mjx: on a JAX device, needs mjship[mjx])",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_overrides(p)
    p.set_defaults(handler=cmd_mc)
