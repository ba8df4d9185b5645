"""``mjship manoeuvre``: run a manoeuvre scenario and report its metrics.

It also adds a ``manoeuvre`` section to ``summary.json`` of ``mjship run`` and
``mjship compare`` for scenarios whose controller is a manoeuvre
(:func:`mjship.scenario.container.manoeuvre_metrics`).
"""

from __future__ import annotations

import math

from mjship.cli import common
from mjship.core.outdir import add_force_argument
from mjship.core.output import atomic_directory, write_json, write_log_csv
from mjship.core.schema import ScenarioError
from mjship.scenario.container import manoeuvre_metrics


def manoeuvre_figure(log, metrics: dict, path, *, title: str = "") -> None:
    """Track, heading, rudder and roll of a manoeuvre."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    ax = axes[0, 0]
    ax.plot(log.column("x"), log.column("y"), lw=1.3)
    ax.set(xlabel="x [m]", ylabel="y [m]", title="track")
    ax.axis("equal")
    axes[0, 1].plot(log.t, [math.degrees(p) for p in log.column("psi")], lw=1.1, label="psi")
    axes[0, 1].set(xlabel="time [s]", ylabel="heading [deg]", title="heading")
    axes[1, 0].plot(log.t, [math.degrees(d) for d in log.column("delta")], lw=1.1, label="delta")
    axes[1, 0].plot(log.t, [math.degrees(d) for d in log.command[:, 0]], lw=0.8, ls=":", label="command")
    axes[1, 0].set(xlabel="time [s]", ylabel="rudder [deg]", title="rudder")
    axes[1, 0].legend(fontsize=8)
    axes[1, 1].plot(log.t, [math.degrees(p) for p in log.column("phi")], lw=1.1)
    axes[1, 1].set(xlabel="time [s]", ylabel="roll phi [deg] (> 0 starboard down)", title="roll")
    for a in axes.flat:
        a.grid(alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _headline(m: dict) -> str:
    if m["type"] == "turning_circle":
        return (
            f"advance {m['advance_m']:.0f} m, transfer {m['transfer_m']:.0f} m, tactical diameter "
            f"{m['tactical_diameter_m']:.0f} m, steady diameter {m['steady_turning_diameter_m']:.0f} m, "
            f"steady heel {m['steady_heel_outward_deg']:.2f} deg outward"
        )
    shots = ", ".join(f"{o:.2f}" for o in m["overshoot_deg"][:2])
    return f"overshoot angles {shots} deg, initial turning time {m['initial_turning_time_s']:.1f} s"


def _too_short(scenario, log, err) -> str:
    """The manoeuvre did not complete: say the run's length and the approach speed that set it."""
    u0 = float(log.column("u")[0]) if "u" in log.state_names else math.nan
    vessel = scenario.data.get("vessel", {})
    rpm = f" at [vessel].n_rpm = {vessel['n_rpm']:g} rpm" if "n_rpm" in vessel else ""
    return (
        f"{err} within [scenario].duration = {scenario.settings['duration']:g} s; the approach speed is "
        f"{u0:.3g} m/s{rpm}: lengthen the run or raise the speed"
    )


def cmd_manoeuvre(args) -> int:
    scenario = common.scenario_from_args(args)
    with atomic_directory(args.out, force=args.force) as tmp:
        log, setup = scenario.run(progress=common._progress(scenario.name))
        try:
            metrics = manoeuvre_metrics(setup, log)
        except ValueError as err:
            raise ScenarioError(_too_short(scenario, log, err)) from None
        if metrics is None:
            raise ScenarioError(
                "[controller].type: mjship manoeuvre needs a manoeuvre controller (rudder_step or zigzag)"
            )
        from mjship.core import runfolder
        from mjship.core.output import log_columns
        from mjship.scenario.resolved import resolved

        write_log_csv(log, tmp / "log.csv")
        runfolder.write_columns(log_columns(log)[0], tmp / "columns.json")
        write_json(
            {
                "scenario": scenario.name,
                "manoeuvre": metrics,
                "settings": scenario.settings,
                "wall_time_s": log.wall_time,
                "resolved_scenario": resolved(scenario),
                "provenance": runfolder.provenance(),
            },
            tmp / "summary.json",
        )
        manoeuvre_figure(log, metrics, tmp / "manoeuvre.png", title=scenario.name)
    print(f"{scenario.name}: {_headline(metrics)} -> {args.out}/")
    return 0


def register(sub) -> None:
    p = sub.add_parser("manoeuvre", help="run a manoeuvre scenario (turning circle, zig-zag) and report its metrics")
    p.add_argument("scenario", help="scenario file or shipped scenario name")
    p.add_argument("--out", required=True, help="output folder (new or empty; see --force)")
    add_force_argument(p)
    common.add_overrides(p)
    p.set_defaults(handler=cmd_manoeuvre)
