"""``mjship report sea-keeping --out DIR``: issue 14's targets, measured, with a verdict each.

Every run is done on the spot, before and after each addition:

1. limit-aware Tytus gains (``k = "auto"``, :mod:`mjship.controllers.tytus_design`) against paper A's
   ``k = 100`` on paper A's route (``paper-a-los-route``, calm water);
2. integral LOS with wheel-over points (:mod:`mjship.controllers.ilos`, :mod:`mjship.controllers.wheel_over`)
   on the same route (``container-ilos-route``), per-leg metrics (:mod:`mjship.metrics.legs`), and
   a straight leg in a 0.3 m/s cross current with ILOS and with plain LOS;
3. the wave filter (:mod:`mjship.controllers.observer`) in the rough sea on the container route and in
   the moderate sea on paper B's CyberShip eight;
4. weathervaning station keeping (:mod:`mjship.controllers.station_keeping`,
   :mod:`mjship.vessels.cybership.station_keeping`) on the suite's ``station_keep`` task over 40 seeds, against paper B's C1,
   and dynamic positioning (:mod:`mjship.controllers.dynamic_positioning`) of the CyberShip with a bow
   tunnel thruster, the load from any side.

Writes ``DIR/report.md``, ``DIR/summary.json`` (strict JSON) and figures.  ``--quick``
shortens every run (for tests); its verdicts are not the targets' (the report says so).
The command (:mod:`mjship.cli.report`) writes ``DIR`` by the output-folder policy
(:mod:`mjship.core.outdir`: a new or empty folder, ``--force`` replaces mjship's own output).
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mjship.core.jsonout import write_json  # noqa: E402
from mjship.vessels.cybership.dynamics import BOW_THRUSTER  # noqa: E402
from mjship.vessels.cybership.station_keeping import DP_TASK, SETTLE_STATION, station_keep_runs  # noqa: E402


def _scenario(name: str, *, duration: float | None = None, drop=(), controller=None, observer=None):
    from mjship.scenario.scenario import Scenario, load_scenario, resolve_scenario

    data = copy.deepcopy(load_scenario(resolve_scenario(name)).data)
    for key in drop:
        data.pop(key, None)
    if duration is not None:
        data["scenario"]["duration"] = min(data["scenario"]["duration"], duration)
    if controller:
        data["controller"].update(controller)
    if observer is not None:
        data["observer"] = observer
    return Scenario(data, name)


#: The report's runs, announced as they start with the elapsed time and an ETA (set by :func:`build_report`).
_progress = None

#: How many runs :func:`build_report` announces (quick, full): the basis of the ETA.
RUNS = (12, 15)


def _step(label: str) -> None:
    if _progress is not None:
        _progress.step(label)


def _run(label, sc, runs):
    from mjship.metrics.track import track_metrics

    _step(label)
    log, setup = sc.run()
    m = track_metrics(setup, log)
    runs[label] = (log, setup, m)
    return log, setup, m


def _late_rate_limited(log, setup, window=300.0):
    rate = np.abs(np.diff(log.column("delta")) / np.diff(log.t))
    late = log.t[1:] > log.t[-1] - window
    return float(np.mean(rate[late] >= 0.99 * setup.plant.dynamics.steering.rate_max))


def _turns(m):
    return [leg for leg in m.get("legs", []) if leg["leg"] >= 1 and leg["complete"]]


def _max(values, default=None):
    values = [v for v in values if v is not None]
    return max(values) if values else default


def _verdict(value, limit, sense="<"):
    if value is None:
        return "not measured"
    ok = value < limit if sense == "<" else (value <= limit if sense == "<=" else value >= limit)
    return "met" if ok else "MISSED"


# ------------------------------------------------------------------ sections
def _gains(quick, runs, targets, lines, summary):
    from mjship.scenario.scenario import load_scenario, resolve_scenario

    dur = 600.0 if quick else None
    setup = load_scenario(resolve_scenario("paper-a-los-route")).with_changes("controller", k="auto").build()
    design = setup.controller.autopilot.design
    summary["tytus_design"] = design.as_dict()
    _, _, before = _run("paper k=100", _scenario("paper-a-los-route", duration=dur), runs)
    log, st, after = _run("k=auto", _scenario("paper-a-los-route", duration=dur, controller={"k": "auto"}), runs)
    late = _late_rate_limited(log, st)
    late_before = _late_rate_limited(*runs["paper k=100"][:2])
    lines += [
        "## 1. Limit-aware Tytus gains (paper A's route, calm water)",
        "",
        'The design check (`k = "auto"`), on the container ship linearised at its 70 rpm approach speed:',
        "",
        "```",
        *design.lines(),
        "```",
        "",
        "| run | rudder at rate limit | ... in the last 300 s | rudder rate RMS [deg/s] | route distance RMS [m] |",
        "|---|---|---|---|---|",
        f"| enclosure LOS d = 800 m, k = 100 (paper A) | {100 * before['rate_limited_rudder']:.1f} % | "
        f"{100 * late_before:.1f} % | {math.degrees(before['rms_rate_rudder']):.3g} | {before['rms_cross_track']:.3g} |",
        f"| enclosure LOS d = 800 m, k = auto ({design.k:.3g}), lambda = {design.lam:.3g} | "
        f"{100 * after['rate_limited_rudder']:.1f} % | {100 * late:.1f} % | "
        f"{math.degrees(after['rms_rate_rudder']):.3g} | {after['rms_cross_track']:.3g} |",
        "",
    ]
    targets.append(
        (
            "1",
            "rudder at its rate limit, container route, calm, k = auto",
            "< 5 %",
            after["rate_limited_rudder"],
            _verdict(after["rate_limited_rudder"], 0.05),
            "fraction",
        )
    )
    targets.append(
        (
            "1",
            "no limit cycle: rudder at rate limit in the last 300 s (straight last leg)",
            "= 0",
            late,
            "met" if late == 0.0 else "MISSED",
            "fraction",
        )
    )
    summary["gains"] = {
        "before": _strip(before),
        "after": _strip(after),
        "late_rate_limited_before": late_before,
        "late_rate_limited_after": late,
    }


def _strip(m):
    return {k: v for k, v in m.items() if k != "legs"} | ({"legs": m["legs"]} if "legs" in m else {})


def _legs_table(label, m):
    out = [
        f"**{label}**",
        "",
        "| leg | complete | entry [m] | overshoot [m] | settle time [s] | steady mean [m] | steady RMS [m] "
        "| late mean [m] | steady window [s] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for leg in m.get("legs", []):
        ts = "never" if leg["settle_time"] is None else f"{leg['settle_time']:.0f}"
        out.append(
            f"| {leg['leg']} | {'yes' if leg['complete'] else 'cut by the run end'} | {leg['entry_cross_track']:.0f} | {leg['overshoot']:.1f} | {ts} | "
            f"{leg['steady_mean']:.2f} | {leg['steady_rms']:.2f} | {leg['late_mean']:.2f} | "
            f"{leg['steady_duration']:.0f} |"
        )
    return out + [""]


def _ilos(quick, runs, targets, lines, summary):
    dur = 900.0 if quick else None
    _, _, calm = _run("ILOS + wheel-over + k=auto", _scenario("container-ilos-route", duration=dur), runs)
    _, _, ci = _run("cross current ILOS", _scenario("container-ilos-cross-current", duration=dur), runs)
    _, _, cp = _run(
        "cross current plain LOS",
        _scenario("container-ilos-cross-current", duration=dur, controller={"sigma": 0.0}),
        runs,
    )
    turns = _turns(calm)
    rms = _max(leg["steady_rms"] for leg in turns if leg["settled"])
    over = _max(leg["overshoot"] for leg in turns)
    unsettled = [leg["leg"] for leg in turns if not leg["settled"]]
    lines += [
        "## 2. Integral LOS and wheel-over points (container route)",
        "",
        "Per leg: the signed cross-track error to that leg from the switch to the next "
        f"(settled: within {turns[0]['band'] if turns else 10:g} m for the rest of the leg; "
        "`mjship.leg_metrics`).  Leg 0 is the approach from 300 m off, not a turn.",
        "",
    ]
    lines += _legs_table("before: enclosure LOS d = 800 m, k = 100 (paper A)", runs["paper k=100"][2])
    lines += _legs_table("before: enclosure LOS d = 800 m, k = auto", runs["k=auto"][2])
    lines += _legs_table(
        "after: ILOS Delta = 400 m, sigma = U/4, wheel-over from the 35 deg turning circle, k = auto", calm
    )
    ilos_leg, plain_leg = ci["legs"][0], cp["legs"][0]
    from mjship.controllers.ilos import plain_los_offset

    speed = float(np.mean(runs["cross current plain LOS"][0].column("u")))
    lines += [
        "**0.3 m/s cross current, one straight leg** (`container-ilos-cross-current`): steady offset "
        f"(late mean) ILOS {ilos_leg['late_mean']:.2f} m, plain LOS {plain_leg['late_mean']:.2f} m "
        f"(closed form Delta tan(asin(Vc / U)) = {plain_los_offset(0.3, speed, lookahead=400.0):.2f} m "
        f"at U = {speed:.2f} m/s).",
        "",
    ]
    targets.append(
        (
            "2",
            "straight-leg cross-track RMS after the turns settle, calm",
            "< 5 m",
            rms,
            _verdict(rms, 5.0) if not unsettled else f"MISSED (legs {unsettled} never settle)",
            "m",
        )
    )
    targets.append(("2", "overshoot after each turn, calm", "< 50 m", over, _verdict(over, 50.0), "m"))
    targets.append(
        (
            "2",
            "steady cross-track offset in a 0.3 m/s cross current, ILOS",
            "< 2 m",
            abs(ilos_leg["late_mean"]),
            _verdict(abs(ilos_leg["late_mean"]), 2.0),
            "m",
        )
    )
    targets.append(
        ("2", "(for comparison) the same with plain LOS", "reported", abs(plain_leg["late_mean"]), "reported", "m")
    )
    summary["ilos"] = {"calm": _strip(calm), "cross_current_ilos": _strip(ci), "cross_current_plain": _strip(cp)}


#: The model-based observer the report runs on paper B's eight (``[observer] type = "model"``): the
#: controller's own model driven by its command, the wave model at the encounter frequency, a slow bias.
#: Noise levels: the hull's wave-frequency motion (about 1 mm, 0.15 deg here), measurement noise well
#: above it so the model, not the measurement, carries the estimate between the slow corrections.
MODEL_OBSERVER = {
    "type": "model",
    "zeta": 0.3,
    "wave_motion": 0.001,
    "wave_heading_deg": 0.15,
    "position_noise": 0.002,
    "heading_noise_deg": 2.0,
    "accel_noise": 1e-5,
    "bias_noise": 1e-5,
}


def _wave_motion(log, observer_kw):
    """RMS of the measured position minus the wave filter's low-frequency estimate [m] (the wave motion)."""
    from mjship.controllers.observer import WaveObserver

    ob = WaveObserver(log.state_names, **observer_kw)
    est = np.array([ob(s) for s in log.state])
    d = np.hypot(
        log.column("x") - est[:, log.state_names.index("x")], log.column("y") - est[:, log.state_names.index("y")]
    )
    return float(np.sqrt(np.mean(d**2)))


def _hull_wave_motion(log, columns=("x", "y")):
    """RMS of the (position, velocity or unwrapped heading) vector minus its zero-phase low-pass (4th-order Butterworth at a
    quarter of the wave peak frequency, run forwards and backwards: no lag): the wave-frequency motion."""
    from scipy.signal import butter, filtfilt

    dt = float(np.median(np.diff(log.t)))
    cut = 0.25 * 2 * math.pi / 0.82
    b, a = butter(4, cut * dt / math.pi)
    signals = [np.unwrap(log.column(c)) if c == "psi" else log.column(c) for c in columns]
    d2 = sum((x - filtfilt(b, a, x)) ** 2 for x in signals)
    return float(np.sqrt(np.mean(d2)))


def _crab_floor(setup, log):
    """RMS heading error [rad] a hull without a sway actuator needs to follow the eight in the run's
    steady current: in steady motion its sway relative to the water is ~0, so its heading is the
    direction of the ground velocity minus the current (:func:`mjship.metrics.crab.water_course`),
    not the path tangent."""
    from mjship.core.frames import wrap_angle_upper as wrap
    from mjship.metrics.crab import water_course

    need = water_course(setup.reference, log.t, setup.load)
    err = wrap(np.asarray(setup.reference.path_heading(log.t), float) - need)
    return float(np.sqrt(np.mean(err**2)))


def _loads_key(sc) -> str:
    """What fixes a run's environmental loads: its disturbances, seed and duration."""
    import json

    data = sc.data
    return json.dumps([data.get("disturbance"), data["scenario"]["seed"], data["scenario"]["duration"]], sort_keys=True)


def _heading_floor(log, setup, runs, label, key, cache):
    """The heading a hull that follows the eight exactly must hold in this run's (low-frequency)
    loads (:func:`mjship.metrics.crab.path_following_heading`, from the run's first heading), the
    RMS [rad] of its angle to the path tangent (the floor of any heading error measured there) and of
    the run's heading to it (what the controller and the waves add).  Runs with the same ``key``
    (their disturbances, seed and duration) share one integration through ``cache``: the observer
    draws nothing, so their loads are the same."""
    from mjship.core.frames import wrap_angle_upper as wrap
    from mjship.metrics.crab import path_following_heading

    psi0 = float(log.column("psi")[0])
    if (key, psi0) not in cache:
        cache[key, psi0] = path_following_heading(
            setup.plant.dynamics.params, setup.reference, log.t, load=setup.load, psi0=psi0
        )
    need = cache[key, psi0]
    tangent = np.asarray(setup.reference.path_heading(log.t), float)
    runs[f"heading floor: {label}"] = (log.t, tangent, need, log.column("psi"))
    return {
        "rms_heading_floor": float(np.sqrt(np.mean(wrap(tangent - need) ** 2))),
        "rms_heading_to_floor": float(np.sqrt(np.mean(wrap(log.column("psi") - need) ** 2))),
    }


def _c2_noise_gain(controller):
    """Paper B's C2 (Taylor order 1): the yaw-moment RMS [N m] per rad of white noise on its heading
    demand psi_ez, and the surge-force RMS [N] per m/s of white noise on u_ez (closed form of the law:
    r_ez and Tr each apply ((2 - k) - z^-1) / Ts to their input)."""
    k, ts, prm = float(controller.k), controller.period, controller.params
    one = math.hypot(2.0 - k, 1.0) / ts
    two = math.sqrt((2.0 - k) ** 4 + (2.0 * (2.0 - k)) ** 2 + 1.0) / ts**2
    return prm.m33 * two, prm.m11 * one, k


#: Sea realisations (scenario seeds) over which the full report repeats the container's rough-sea run.
SEA_SEEDS = tuple(range(1, 11))


def _rough_sea_seed(seed: int) -> tuple[float, float]:
    """Rudder rate RMS [rad/s] and route distance RMS [m] of the shipped rough-sea route at ``seed``."""
    from mjship.metrics.track import track_metrics

    sc = _scenario("container-ilos-route-rough-sea")
    sc.data["scenario"]["seed"] = int(seed)
    log, setup = sc.run()
    m = track_metrics(setup, log)
    return m["rms_rate_rudder"], m["rms_cross_track"]


def _rough_sea_spread(calm) -> list[dict]:
    """The rough-sea ratios to calm water over :data:`SEA_SEEDS`, the runs spread over the cores."""
    import os
    from concurrent.futures import ProcessPoolExecutor

    from mjship.core.outdir import default_sigterm

    _step(f"the rough sea at seeds {SEA_SEEDS[0]}..{SEA_SEEDS[-1]}")
    workers = max(1, min(os.cpu_count() or 1, len(SEA_SEEDS)))
    with ProcessPoolExecutor(max_workers=workers, initializer=default_sigterm) as pool:
        done = list(pool.map(_rough_sea_seed, SEA_SEEDS))
    return [
        {"seed": seed, "rate_ratio": rate / calm["rms_rate_rudder"], "cross_track_ratio": xte / calm["rms_cross_track"]}
        for seed, (rate, xte) in zip(SEA_SEEDS, done)
    ]


def _filter(quick, runs, targets, lines, summary):
    dur = 900.0 if quick else None
    calm = runs["ILOS + wheel-over + k=auto"][2]
    _, _, raw = _run(
        "rough sea, raw measurement",
        _scenario("container-ilos-route-rough-sea", duration=dur, drop=("observer",)),
        runs,
    )
    _, _, filt = _run("rough sea, wave filter", _scenario("container-ilos-route-rough-sea", duration=dur), runs)
    before = peak = None
    if not quick:
        _, _, before = _run("rough sea, paper A (k = 100)", _scenario("container-los-route-rough-sea"), runs)
        _, _, peak = _run(
            "rough sea, wave filter at the peak frequency",
            _scenario(
                "container-ilos-route-rough-sea",
                observer={"type": "wave_filter", "lf_bandwidth": 0.08, "frequency": "peak"},
            ),
            runs,
        )
    rate_ratio = filt["rms_rate_rudder"] / calm["rms_rate_rudder"]
    xte_ratio = filt["rms_cross_track"] / calm["rms_cross_track"]
    spread = [] if quick else _rough_sea_spread(calm)
    leg_calm = _max(leg["steady_rms"] for leg in _turns(calm))
    leg_filt = _max(leg["steady_rms"] for leg in _turns(filt))
    rows = [("calm (ILOS, k = auto)", calm), ("rough, raw measurement", raw)]
    if peak is not None:
        rows.append(("rough, wave filter at the peak frequency, zeta = 0.1 (before)", peak))
    rows.append(("rough, wave filter at the encounter frequency, zeta = 0.3 (shipped)", filt))
    if before is not None:
        rows.insert(0, ("rough, paper A (enclosure, k = 100, raw)", before))
    from mjship.controllers.observer import encounter_frequency
    from mjship.environment.seastate import sea_state

    w0 = 2 * math.pi / sea_state("rough").tp
    route = runs["rough sea, raw measurement"][1].controller.guidance.route
    speed = float(np.mean(runs["rough sea, raw measurement"][0].column("u")))
    enc = []
    for j in range(len(route.waypoints) - 1):
        heading = math.atan2(*route.tangent[j][::-1])
        enc.append(encounter_frequency(w0, speed * math.cos(math.radians(90.0) - heading)))
    lines += [
        "## 3. Wave filter",
        "",
        "### Container route, WMO rough sea (`container-ilos-route-rough-sea`)",
        "",
        f"The sea's peak frequency is {w0:.3f} rad/s; at the mean speed {speed:.2f} m/s the ship meets it at "
        + ", ".join(f"{w:.2f}" for w in enc)
        + " rad/s on legs 0.."
        + f"{len(enc) - 1} (waves towards +y; `w_e = w - w^2 U cos(beta - psi) / g`).  The shipped filter "
        "retunes its steady-state gains to the encounter frequency of its own low-frequency speed and heading "
        '(`frequency = "encounter"`, the default); its notch is widened (`zeta = 0.3`).',
        "",
        "| run | rudder rate RMS [deg/s] | at rate limit | route distance RMS [m] | worst straight-leg RMS [m] |",
        "|---|---|---|---|---|",
    ]
    for label, m in rows:
        lines.append(
            f"| {label} | {math.degrees(m['rms_rate_rudder']):.3g} | {100 * m['rate_limited_rudder']:.1f} % | "
            f"{m['rms_cross_track']:.3g} | {_max(leg['steady_rms'] for leg in _turns(m)) or float('nan'):.3g} |"
        )
    lines += ["", "One sea realisation (the scenario's seed 5).", ""]
    if spread:
        worst_rate = max(row["rate_ratio"] for row in spread)
        worst_xte = max(row["cross_track_ratio"] for row in spread)
        over = [row["seed"] for row in spread if row["rate_ratio"] > 1.5]
        lines += [
            f"The same run over {len(spread)} sea realisations (seeds {SEA_SEEDS[0]}-{SEA_SEEDS[-1]}, the shipped "
            "filter): rudder rate / calm "
            + ", ".join(f"{row['rate_ratio']:.3g}" for row in spread)
            + f" (mean {np.mean([row['rate_ratio'] for row in spread]):.3g}, worst {worst_rate:.3g}"
            + (f"; above 1.5 at seeds {', '.join(map(str, over))}" if over else "")
            + "); cross-track / calm "
            + ", ".join(f"{row['cross_track_ratio']:.3g}" for row in spread)
            + f" (worst {worst_xte:.3g})."
            + ("  The target holds for the shipped sea, not for every sea." if over and rate_ratio <= 1.5 else ""),
            "",
        ]
    targets.append(
        (
            "3",
            "container rough sea: rudder rate RMS / calm, wave filter",
            "<= 1.5",
            rate_ratio,
            _verdict(rate_ratio, 1.5, "<="),
            "ratio",
        )
    )
    targets.append(
        (
            "3",
            "container rough sea: cross-track (route distance) RMS / calm, wave filter",
            "<= 1.2",
            xte_ratio,
            _verdict(xte_ratio, 1.2, "<="),
            "ratio",
        )
    )
    if spread:
        targets.append(
            (
                "3",
                f"(also) rudder rate RMS / calm, worst of {len(spread)} sea realisations, wave filter",
                "reported",
                max(row["rate_ratio"] for row in spread),
                "reported",
                "ratio",
            )
        )
    targets.append(
        (
            "3",
            "(also) worst straight-leg RMS rough / calm, wave filter",
            "reported",
            None if not leg_calm else leg_filt / leg_calm,
            "reported",
            "ratio",
        )
    )
    # CyberShip eight, moderate sea
    dur_b = 100.0 if quick else None
    out = {}
    logs = {}
    floors: dict = {}
    for label, o, drop in (
        ("calm water (no disturbance)", None, ("disturbance",)),
        ("current + wind, no waves", "no waves", ()),
        ("sea, raw measurement", None, ()),
        (
            "sea, wave filter (u, v, r) at the peak frequency (before)",
            {"type": "wave_filter", "channels": ["u", "v", "r"], "frequency": "peak"},
            (),
        ),
        ("sea, model-based observer", MODEL_OBSERVER, ()),
    ):
        sc = _scenario(
            "cybership-eight-moderate-sea", duration=dur_b, observer=None if o == "no waves" else o, drop=drop
        )
        if o == "no waves":
            sc.data["disturbance"] = [d for d in sc.data["disturbance"] if d["type"] != "waves"]
        log, setup, m = _run(label, sc, runs)
        logs[label] = (log, setup)
        sat = max(m["saturated_surge"], m["saturated_yaw_moment"])
        back = float(np.mean(log.column("u") < 0))
        out[label] = {
            "saturated": sat,
            "astern_fraction": back,
            "rms_heading_error": m["rms_heading_error"],
            "rms_cross_track": m["rms_cross_track"],
            **_heading_floor(log, setup, runs, label, _loads_key(sc), floors),
        }
    wave = _wave_motion(runs["sea, raw measurement"][0], {"w0": 2 * math.pi / 0.82, "period": 0.1})
    hull_wave = _hull_wave_motion(runs["sea, model-based observer"][0])
    log_b, setup_b = logs["sea, model-based observer"]
    cur = next(d for d in _scenario("cybership-eight-moderate-sea").data["disturbance"] if d["type"] == "current")
    crab = _crab_floor(setup_b, log_b)
    gain_tr, gain_tu, k = _c2_noise_gain(setup_b.controller.controller)
    lines += [
        "### CyberShip figure-eight, moderate sea (`cybership-eight-moderate-sea`, C2)",
        "",
        'The model-based observer (`[observer] type = "model"`, `controllers.observer.ModelObserver`) is an '
        'extended Kalman filter on the controller\'s own model (paper B eq. 1, `nominal = "lefeber"`) driven '
        "by the command C2 just gave (clipped to the thrusters' range), Fossen's wave model on x, y, psi at the "
        "encounter frequency and a slowly varying world-frame bias (drift, wind, current).  In calm water it "
        "returns the measured state exactly (its model is the plant's), so C2 is unchanged there.",
        "",
        "Heading error is measured against the path tangent (the target's reading) and against the heading "
        "a hull that follows the path exactly must hold in the run's loads (next paragraph); the floor column "
        "is the angle between those two, which no controller that stays on the path can beat.",
        "",
        "| run | thrusters saturated (worst) | surging astern | heading error RMS, to the tangent [deg] | "
        "to the path-following heading [deg] | floor: path-following heading to the tangent [deg] | "
        "cross-track RMS [m] |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, v in out.items():
        lines.append(
            f"| {label} | {100 * v['saturated']:.0f} % | {100 * v['astern_fraction']:.0f} % | "
            f"{math.degrees(v['rms_heading_error']):.3g} | {math.degrees(v['rms_heading_to_floor']):.3g} | "
            f"{math.degrees(v['rms_heading_floor']):.3g} | {v['rms_cross_track']:.3g} |"
        )
    best = out["sea, model-based observer"]
    floor_sea = best["rms_heading_floor"]
    floor_calm_loads = out["current + wind, no waves"]["rms_heading_floor"]
    floor_calm = out["calm water (no disturbance)"]["rms_heading_floor"]
    prm_b = setup_b.plant.dynamics.params
    floor_tau = (prm_b.m22 - prm_b.m11) / prm_b.d22
    hull_wave_psi = _hull_wave_motion(log_b, ("psi",))
    path_speed = float(np.sqrt(np.mean(np.asarray(setup_b.reference.path_speed(log_b.t)) ** 2)))
    hull_wave_v = _hull_wave_motion(log_b, ("u", "v"))
    no_waves = math.degrees(out["current + wind, no waves"]["rms_heading_error"])
    demand = 1.0 / gain_tr  # [rad] white heading-demand noise that gives 1 N m RMS of yaw moment
    pos_eq, vel_eq = demand * path_speed / ((1.0 - k) / 0.1), demand * path_speed
    lines += [
        "",
        f"Wave-induced motion: {1000 * wave:.2g} mm (the measured position minus the peak-tuned filter's estimate in "
        f"the raw run, which C2's own thrust reversals inflate; the target's yardstick, as before) and "
        f"{1000 * hull_wave:.2g} mm, {1000 * hull_wave_v:.2g} mm/s (the hull's wave-frequency position and velocity "
        "under the model-based observer: the signal minus its zero-phase low-pass at a quarter of the peak frequency).",
        "",
        "What is reachable:",
        "",
        f"- **Heading error.** The path tangent is not the heading a hull without a sway actuator holds on "
        f"this path.  Its sway is not actuated, so once it follows the path its heading obeys the sway row "
        f"alone, `(m11 - m22) u_r r = Y - d22 v_r - m22 a_perp` (`mjship.metrics.crab`), which draws it to one "
        f"heading within (m22 - m11) / d22 = {floor_tau:.2g} s whatever the controller does with its yaw moment.  "
        f"Integrated on the exact eight with this run's low-frequency loads (current, gusty wind, the waves' "
        f"mean drift), that heading is {math.degrees(floor_sea):.3g} deg RMS off the tangent in the sea and "
        f"{math.degrees(floor_calm_loads):.3g} deg with the current and wind alone (calm water: "
        f"{math.degrees(floor_calm):.3g} deg, the drift angle of the turns).  The {cur['speed']:g} m/s current's "
        f"crab angle alone is {math.degrees(crab):.3g} deg (kinematics).  C2 holds it: its heading is "
        f"{math.degrees(best['rms_heading_to_floor']):.3g} deg RMS from it in the sea "
        f"({math.degrees(out['current + wind, no waves']['rms_heading_to_floor']):.3g} deg without waves; the "
        f"hull's own wave-frequency yaw is {math.degrees(hull_wave_psi):.2g} deg).  So the target, read against "
        f"the tangent, asks for less than the physics allows any controller that meets the cross-track target "
        f"on this hull: it is below the floor"
        + (", and missed." if floor_sea >= math.radians(10.0) else ".")
        + f"  ({no_waves:.3g} deg to the tangent without waves: already above 10.)",
        f"- **Noise gain of C2.** C2 (k = {k:.3g}, Ts = 0.1 s, Taylor order 1) differences its heading demand "
        f"twice: white noise on psi_ez reaches the yaw moment with {gain_tr:.0f} N m per rad "
        f"({gain_tr * math.radians(1.0):.1f} N m per deg; the thrusters give 1 N m), noise on u_ez the surge force "
        f"with {gain_tu:.0f} N per m/s.  psi_ez is the direction of the needed ground velocity (about "
        f"{path_speed:.3g} m/s here), built from the position error times (1 - k) / Ts and the sway velocity: "
        f"{1000 * pos_eq:.2g} mm of white position noise or {1000 * vel_eq:.2g} mm/s of sway-velocity noise in "
        "the controller's input give 1 N m RMS of yaw moment.  Against the hull's own wave motion above, an "
        f"observer has to take out about {100 * (1 - pos_eq / hull_wave):.1f} % of the wave position and "
        f"{100 * (1 - vel_eq / hull_wave_v):.1f} % of the wave velocity at every sample, without lag, to keep C2 "
        "off its limits most of the time; the model-based observer does most of that (its estimate is the model's "
        "response to the known command, corrected slowly), the velocity-only filter does not.",
        "",
    ]
    targets.append(
        (
            "3",
            "CyberShip eight: thrusters saturated, model-based observer",
            "< 20 %",
            best["saturated"],
            _verdict(best["saturated"], 0.2),
            "fraction",
        )
    )
    targets.append(
        (
            "3",
            "CyberShip eight: surging astern (reversals), model-based observer",
            "= 0",
            best["astern_fraction"],
            "met" if best["astern_fraction"] == 0 else "MISSED",
            "fraction",
        )
    )
    targets.append(
        (
            "3",
            "CyberShip eight: heading error RMS, model-based observer",
            "< 10 deg",
            math.degrees(best["rms_heading_error"]),
            _verdict(math.degrees(best["rms_heading_error"]), 10.0)
            + (
                f" (below the floor: following the path in these loads needs {math.degrees(floor_sea):.3g} deg)"
                if floor_sea >= math.radians(10.0)
                else ""
            ),
            "deg",
        )
    )
    targets.append(
        (
            "3",
            "(also) heading RMS against the heading that following the path in these loads needs "
            "(the reachable reading of the heading target), model-based observer",
            "< 10 deg",
            math.degrees(best["rms_heading_to_floor"]),
            _verdict(math.degrees(best["rms_heading_to_floor"]), 10.0),
            "deg",
        )
    )
    targets.append(
        (
            "3",
            "CyberShip eight: cross-track RMS / wave-induced motion, model-based observer",
            "<= 2",
            best["rms_cross_track"] / wave,
            _verdict(best["rms_cross_track"] / wave, 2.0, "<="),
            "ratio",
        )
    )
    targets.append(
        (
            "3",
            "(also) the same against the hull's own wave motion",
            "reported",
            best["rms_cross_track"] / hull_wave,
            "reported",
            "ratio",
        )
    )
    summary["wave_filter"] = {
        "container_route": {
            "calm": _strip(calm),
            "raw": _strip(raw),
            "filtered": _strip(filt),
            "peak_filtered": None if peak is None else _strip(peak),
            "encounter_frequencies": enc,
            "rate_ratio": rate_ratio,
            "cross_track_ratio": xte_ratio,
            "sea_realisations": spread,
        },
        "cybership_eight": out,
        "cybership_wave_motion": wave,
        "cybership_hull_wave_motion": hull_wave,
        "cybership_hull_wave_velocity": hull_wave_v,
        "cybership_crab_angle_floor": crab,
        "cybership_heading_floor": floor_sea,
        "cybership_heading_floor_time_constant": floor_tau,
        "cybership_hull_wave_yaw": hull_wave_psi,
        "c2_yaw_noise_gain": gain_tr,
        "c2_surge_noise_gain": gain_tu,
        "model_observer": MODEL_OBSERVER,
    }


def _station(quick, runs, targets, lines, summary, out: Path):
    seeds = range(4) if quick else range(40)
    _step("station_keep")
    t, rw, hw = station_keep_runs(seeds, "weathervane")
    _, rc, hc = station_keep_runs(seeds, "C1")
    _, rd, hd = station_keep_runs(seeds, "dp", task_kwargs=DP_TASK)
    _, rwd, hwd = station_keep_runs(seeds, "weathervane", task_kwargs=DP_TASK)
    fw, fc, fd, fwd = (float(np.mean(h)) for h in (hw, hc, hd, hwd))
    fig, ax = plt.subplots(1, 3, figsize=(14, 3.5), sharey=True, constrained_layout=True)
    for a, rs, title in (
        (ax[0], rc, "paper B C1 (stationary reference)"),
        (ax[1], rw, "weathervaning keeper"),
        (ax[2], rd, "DP, bow thruster, load from any side"),
    ):
        for r in rs:
            a.plot(t, r, lw=0.6)
        a.axhline(0.9, color="k", ls=":")
        a.axvline(SETTLE_STATION, color="k", ls="--", lw=0.8)
        a.set(title=title, xlabel="time [s]")
    ax[0].set_ylabel("station_keep reward [-]")
    fig.savefig(out / "station_keep.png", dpi=80)
    plt.close(fig)
    lines += [
        "## 4. Station keeping (suite `station_keep`, CyberShip)",
        "",
        f"Held = reward > 0.9 at every step after {SETTLE_STATION:g} s of the 100 s episode, seeds "
        f"0-{len(hw) - 1}: weathervaning keeper {sum(hw)}/{len(hw)}, paper B's C1 {sum(hc)}/{len(hc)}.  "
        "The CyberShip (surge thrust and yaw moment) and the Otter (two fixed propellers) have no sway "
        "actuator: they hold a position only bow into the mean load, which this task puts dead ahead of "
        "the target pose.",
        "",
        f"**DP-capable configuration** (`station_keep(bow_thruster=True, load_angle=None)`): the CyberShip "
        f"with a bow tunnel thruster ({BOW_THRUSTER['limit']:g} N, {BOW_THRUSTER['lever']:g} m forward of "
        "the centre of gravity: an assumption, not paper B's ship; `models_xml/cybership/scene_dp.xml`) and "
        "the same 0.2 N load from a random side each episode.  Dynamic positioning "
        "(`controllers/dynamic_positioning.py`: PID per axis on the body-frame pose error, the bow thruster "
        f"taking the sway demand) holds the pose from {sum(hd)}/{len(hd)} starts; the weathervaning keeper, "
        f"which must keep the bow near the target heading, from {sum(hwd)}/{len(hwd)}.",
        "",
        "![station keeping](station_keep.png)",
        "",
    ]
    targets.append(
        (
            "4",
            f"station_keep held from the task's random starts ({len(hw)} seeds)",
            ">= 95 %",
            fw,
            _verdict(fw, 0.95, ">="),
            "fraction",
        )
    )
    targets.append(("4", "(before) paper B's C1 on the same starts", "reported", fc, "reported", "fraction"))
    targets.append(
        (
            "4",
            f"DP configuration (bow tunnel thruster), load from any side: station_keep held ({len(hd)} seeds)",
            ">= 95 %",
            fd,
            _verdict(fd, 0.95, ">="),
            "fraction",
        )
    )
    targets.append(
        (
            "4",
            "(for comparison) the weathervaning keeper on those starts and loads",
            "reported",
            fwd,
            "reported",
            "fraction",
        )
    )
    summary["station_keep"] = {
        "weathervane_held": hw,
        "c1_held": hc,
        "dp_held": hd,
        "weathervane_any_side_held": hwd,
        "dp_task": DP_TASK,
        "bow_thruster": BOW_THRUSTER,
        "settle": SETTLE_STATION,
    }


#: The CyberShip runs whose headings ``heading_floor.png`` draws.
_FLOOR_FIGURE = ("current + wind, no waves", "sea, model-based observer")


def _figures(out: Path, runs):
    from mjship.metrics.legs import replay_legs

    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    for label, color in (("paper k=100", "C3"), ("k=auto", "C1"), ("ILOS + wheel-over + k=auto", "C0")):
        if label not in runs:
            continue
        log, setup, _ = runs[label]
        route = setup.controller.guidance.route
        legs = replay_legs(setup.controller.guidance, log)
        for j, ax in zip(range(1, 4), axes.flat):
            sel = legs == j
            if not sel.any():
                continue
            d = np.column_stack([log.column("x")[sel], log.column("y")[sel]]) - route.waypoints[j]
            e = -d[:, 0] * route.tangent[j][1] + d[:, 1] * route.tangent[j][0]
            ax.plot(log.t[sel] - log.t[sel][0], e, color=color, lw=1, label=label)
            ax.set(title=f"leg {j}", xlabel="time since the switch [s]", ylabel="cross-track to the leg [m]")
        axes.flat[3].plot(log.t, np.degrees(log.column("delta")), color=color, lw=0.6, label=label)
    axes.flat[3].set(title="rudder", xlabel="time [s]", ylabel="rudder angle [deg]")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle("container route, calm water: per-leg cross-track and rudder, before and after")
    fig.savefig(out / "legs.png", dpi=80)
    plt.close(fig)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.5), constrained_layout=True)
    for label, color in (("cross current plain LOS", "C3"), ("cross current ILOS", "C0")):
        if label in runs:
            log = runs[label][0]
            axes[0].plot(log.t, log.column("y"), color=color, lw=1, label=label)
    axes[0].set(title="0.3 m/s cross current", xlabel="time [s]", ylabel="cross-track y [m]")
    for label, color in (
        ("rough sea, raw measurement", "C3"),
        ("rough sea, wave filter", "C0"),
        ("ILOS + wheel-over + k=auto", "k"),
    ):
        if label in runs:
            log = runs[label][0]
            axes[1].plot(log.t, np.degrees(log.column("delta")), color=color, lw=0.5, label=label)
    axes[1].set(title="container route, rough sea", xlabel="time [s]", ylabel="rudder angle [deg]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.savefig(out / "current_and_sea.png", dpi=80)
    plt.close(fig)
    floors = [(label, runs[f"heading floor: {label}"]) for label in _FLOOR_FIGURE if f"heading floor: {label}" in runs]
    if floors:
        fig, axes = plt.subplots(
            1, len(floors), figsize=(5.5 * len(floors), 3.8), constrained_layout=True, squeeze=False
        )
        for ax, (label, (t, tangent, need, psi)) in zip(axes[0], floors):
            unwrap_to = np.unwrap(tangent)
            for value, name, style in (
                (tangent, "path tangent", "k:"),
                (need, "following the path needs", "C0-"),
                (psi, "C2 (run)", "C3-"),
            ):
                shown = unwrap_to + (value - tangent + math.pi) % (2 * math.pi) - math.pi
                ax.plot(t, np.degrees(shown), style, lw=0.9, label=name)
            ax.set(title=label, xlabel="time [s]", ylabel="heading [deg]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle("CyberShip eight: the heading a sway-free hull needs on the path, and C2's")
        fig.savefig(out / "heading_floor.png", dpi=80)
        plt.close(fig)


def build_report(out: Path, *, quick: bool = False) -> dict:
    """The report into ``out``; each run is announced on stderr as it starts, with an ETA."""
    global _progress
    from mjship.core.progress import Steps

    _progress = Steps("sea-keeping report", RUNS[0] if quick else RUNS[1])
    try:
        summary = _build_report(out, quick=quick)
    finally:
        _progress = None
    return summary


def _build_report(out: Path, *, quick: bool) -> dict:
    runs, targets, summary = {}, [], {"quick": quick}
    lines = [
        "# Sea-keeping report (issue 14)",
        "",
        "Every number below was computed for this report"
        + (" from SHORTENED runs (`--quick`): the verdicts are not the targets'." if quick else "."),
        "",
    ]
    body: list = []
    _gains(quick, runs, targets, body, summary)
    _ilos(quick, runs, targets, body, summary)
    _filter(quick, runs, targets, body, summary)
    _station(quick, runs, targets, body, summary, out)
    _figures(out, runs)
    lines += ["## Targets", "", "| item | target | limit | measured | verdict |", "|---|---|---|---|---|"]
    for item, what, limit, value, verdict, unit in targets:
        shown = "-" if value is None else (f"{100 * value:.1f} %" if unit == "fraction" else f"{value:.3g} {unit}")
        lines.append(f"| {item} | {what} | {limit} | {shown} | {verdict} |")
    lines += [
        "",
        *body,
        "![per-leg cross-track](legs.png)",
        "",
        "![current and sea](current_and_sea.png)",
        "",
        "![heading floor](heading_floor.png)",
        "",
    ]
    summary["targets"] = [
        {"item": i, "target": w, "limit": lim, "measured": v, "unit": u, "verdict": ver}
        for i, w, lim, v, ver, u in targets
    ]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    write_json(summary, out / "summary.json")
    return summary
