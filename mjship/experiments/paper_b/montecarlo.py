"""Paper B's Monte Carlo tuning (section 4.1-4.2) on the batched simulator.

Every sample ``i`` of controller ``C_{p+1}`` draws its ``p + 1`` error-polynomial
roots uniformly from ``(a, b)`` (paper: 0.5, 0.99), optionally a plant scale and
a disturbance seed, all from its own generator
``numpy.random.default_rng([seed, p, i])``: a sample is the same whatever the
batch size, the chunking, the executor or an interruption.  It then runs the
scenario with the gains of those roots and is scored by the cost of eq. 29.

The experiment is a ``[montecarlo]`` table in a scenario file (see
:data:`MC_FIELDS`); the rest of the file is an ordinary scenario with a
``linear_algebra`` controller whose options (Taylor order, heading form, ...)
every sample shares.  Samples run in chunks on any
:class:`concurrent.futures.Executor`; each finished chunk is saved at once
under ``OUT/chunks/``, so Ctrl-C keeps what is done and ``resume=True`` runs
only what is missing.

A chunk file holds what the outputs need, not the run: every sample's draws,
gains and scores (~0.2 KB a sample) and the decimated trajectories of a
bounded, deterministic subset (:func:`kept_samples`: every ``stride``-th sample,
and the chunk's best and worst converged one), from which ``fig3`` draws the
experiment's best, worst and evenly spaced trials.  It also records which chunk
it is (:meth:`Chunk.identity`): the experiment's id (:func:`run_id`, a hash of
``run.json``), the chunk's index, name, controller and sample range.  A resumed
run checks every chunk file there before it runs anything (:func:`check_chunk`)
and refuses, naming the file, one that is not this run's chunk (another chunk's
file copied over it, another experiment's), one written by an older mjship
without that record, and one that cannot be read (truncated, empty, not a
``.npz``, a ``.npz`` of something else, pickled objects: never unpickled).  It
refuses rather than recomputes so that nothing of the user's is overwritten:
deleting the file named lets ``--resume`` recompute that chunk.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import math
import multiprocessing
import os
import signal
import zipfile
from concurrent.futures import Executor, ProcessPoolExecutor
from pathlib import Path

import numpy as np

from mjship import vessels
from mjship.controllers import LinearAlgebraController
from mjship.core.batch_sim import simulate_batch
from mjship.core.schema import ScenarioError
from mjship.environment.loads import ConstantLoad, PaperBDisturbance, SumOfLoads
from mjship.scenario import scenario as scn
from mjship.scenario.builders import PLANT_NOMINAL, nominal_model
from mjship.scenario.mc_fields import MC_FIELDS, check_montecarlo, take_montecarlo  # noqa: F401  (re-exported)


def sample_size(eps: float, delta: float) -> int:
    """Tempo & Ishii: the least ``N >= ln(1/delta) / ln(1/(1 - eps))`` (paper B eq. 26).

    With ``N`` samples the empirical maximum ``J_max`` satisfies
    ``Prob{J <= J_max} >= 1 - eps`` with confidence ``1 - delta``.
    """
    if not (0 < eps < 1 and 0 < delta < 1):
        raise ValueError(f"eps and delta must lie in (0, 1), got eps={eps!r}, delta={delta!r}")
    return math.ceil(math.log(1.0 / delta) / math.log(1.0 / (1.0 - eps)) - 1e-12)


def checked_samples_and_seed(n, seed) -> tuple[int, int]:
    """``(samples, seed)`` of a Monte Carlo run or sweep, refused in one line unless whole numbers >= 1 / >= 0."""
    if not isinstance(n, int) or n < 1:
        raise ScenarioError(f"samples: must be a positive integer, got {n!r}")
    if not isinstance(seed, int) or seed < 0:
        raise ScenarioError(f"seed: must be a non-negative integer, got {seed!r}")
    return n, seed


def achieved_eps(n: int, delta: float) -> float:
    """The accuracy ``eps = 1 - delta^(1/n)`` that ``n`` samples guarantee at confidence ``1 - delta``."""
    return 1.0 - delta ** (1.0 / n)


# ----------------------------------------------------------------- config
@dataclasses.dataclass(frozen=True)
class Variant:
    """One controller of the experiment: ``p`` integrators, with or without anti-windup."""

    p: int
    anti_windup: bool

    @property
    def label(self) -> str:
        return f"C{self.p + 1}" + ("-aw" if self.anti_windup else "")


@dataclasses.dataclass(frozen=True)
class Chunk:
    """A picklable unit of work: samples ``start .. stop-1`` of one variant."""

    data: dict
    variant: Variant
    start: int
    stop: int
    seed: int
    stride: int = 1  # keep the trajectory of every stride-th sample (and the chunk's best and worst)
    index: int = 0  # its place in Experiment.chunks()
    run: str = ""  # the experiment's id (:func:`run_id` of run.json)

    @property
    def name(self) -> str:
        return f"{self.variant.label}-{self.start:06d}"

    def identity(self) -> dict:
        """What its chunk file records so that ``--resume`` can tell it is this run's chunk (:func:`check_chunk`)."""
        return {
            "format": CHUNK_FORMAT,
            "run": self.run,
            "index": self.index,
            "name": self.name,
            "label": self.variant.label,
            "p": self.variant.p,
            "anti_windup": self.variant.anti_windup,
            "start": self.start,
            "stop": self.stop,
        }

    def describe(self) -> str:
        return f"{self.name} ({self.variant.label}, samples {self.start}..{self.stop - 1})"


@dataclasses.dataclass
class Experiment:
    """A validated Monte Carlo experiment built from a scenario."""

    scenario: scn.Scenario
    options: dict
    samples: int
    seed: int

    @classmethod
    def from_scenario(
        cls, scenario: scn.Scenario, *, samples: int | None = None, seed: int | None = None
    ) -> "Experiment":
        options = take_montecarlo(scenario.data.get("montecarlo", {}))
        vessel_type, _ = scenario.vessel()
        if not vessel_type.batchable:
            batchable = [name for name in vessels.names() if vessels.get(name).batchable]
            raise ScenarioError(
                f"[vessel].model: {vessel_type.name!r} has no batched plant (batched: {', '.join(batchable)})"
            )
        controller = scenario.data["controller"]
        if controller.get("type") != "linear_algebra":
            raise ScenarioError("[controller].type: the Monte Carlo experiment needs 'linear_algebra'")
        if options["plant_scale_range"] is not None and "scale" not in vessel_type.fields:
            raise ScenarioError(f"[montecarlo].plant_scale_range: vessel {vessel_type.name!r} has no [vessel].scale")
        if options["plant_scale_range"] is not None and scenario.section("controller")["nominal"] == PLANT_NOMINAL:
            raise ScenarioError(
                '[montecarlo].plant_scale_range: with [controller].nominal = "plant" every '
                "sample would need its own controller model; name a parameter set"
            )
        n = samples if samples is not None else options["samples"]
        if n is None:
            n = sample_size(options["eps"], options["delta"])
        n, seed = checked_samples_and_seed(n, scenario.settings["seed"] if seed is None else seed)
        experiment = cls(scenario, options, n, seed)
        experiment.chunk_setup(Chunk(scenario.data, experiment.variants[0], 0, 1, seed))  # fail early
        return experiment

    @property
    def variants(self) -> list[Variant]:
        return [Variant(p, aw) for aw in self.options["anti_windup"] for p in self.options["integrators"]]

    def chunk_size(self, workers: int | None = None) -> int:
        """``[montecarlo].chunk`` where set, else :func:`default_chunk` for ``workers`` (None: this machine's CPUs)."""
        if self.options["chunk"] is not None:
            return self.options["chunk"]
        return default_chunk(self.samples, len(self.variants), workers or os.cpu_count() or 1)

    def chunks(self, size: int | None = None, run: str = "") -> list[Chunk]:
        """The units of work, ``size`` samples each (None: :meth:`chunk_size`), in the order of ``variants``;
        ``run`` is the experiment's id their files record (:func:`run_id`)."""
        size = self.chunk_size() if size is None else size
        stride = fig3_stride(self.samples)
        starts = [(v, start) for v in self.variants for start in range(0, self.samples, size)]
        return [
            Chunk(self.scenario.data, v, start, min(start + size, self.samples), self.seed, stride, i, run)
            for i, (v, start) in enumerate(starts)
        ]

    def config(self) -> dict:
        """What a resumed run must share with the original (``run.json``)."""
        return {
            "scenario": self.scenario.data,
            "source": self.scenario.source,
            "samples": self.samples,
            "seed": self.seed,
            "variants": [v.label for v in self.variants],
        }

    # --- one sample's draws, and the batch they make --------------------
    def draws(self, variant: Variant, index: int) -> dict:
        """Roots, plant scale and disturbance seed of sample ``index`` of ``variant``."""
        o = self.options
        rng = np.random.default_rng([self.seed, variant.p, index])
        roots = rng.uniform(o["roots_range"][0], o["roots_range"][1], variant.p + 1)
        _, vessel = self.scenario.vessel()
        scale = vessel.get("scale", 1.0)
        if o["plant_scale_range"] is not None:
            scale = float(rng.uniform(*o["plant_scale_range"]))
        dseed = int(rng.integers(2**63)) if o["sample_disturbance_seeds"] else self.scenario.settings["seed"]
        return {"roots": roots, "scale": scale, "disturbance_seed": dseed}

    def single_scenario(self, variant: Variant, index: int) -> scn.Scenario:
        """Sample ``index`` as an ordinary scenario, to run alone with :func:`mjship.core.simulate.simulate`."""
        d = self.draws(variant, index)
        data = copy.deepcopy(self.scenario.data)
        data.pop("montecarlo", None)
        data["controller"].update(
            integrators=variant.p, anti_windup=variant.anti_windup, roots=[float(r) for r in d["roots"]]
        )
        data["controller"].pop("k", None)
        data["controller"].pop("gains", None)
        if "scale" in self.scenario.vessel()[0].fields:
            data["vessel"]["scale"] = d["scale"]
        data["scenario"]["seed"] = d["disturbance_seed"]
        return scn.Scenario(data, self.scenario.source)

    def chunk_setup(self, chunk: Chunk) -> dict:
        """Plant, controller, reference, load and initial state of a chunk's batch."""
        scenario, variant = self.scenario, chunk.variant
        s = scenario.settings
        vessel_type, vessel = scenario.vessel()
        draws = [self.draws(variant, i) for i in range(chunk.start, chunk.stop)]
        plant, params = vessel_type.fleet(
            vessel, [d["scale"] for d in draws], s["timestep"], integrator=s["integrator"]
        )
        cvalues = scenario.section("controller")
        roots = np.stack([d["roots"] for d in draws], axis=1)  # (p+1, n)
        nominal = nominal_model(cvalues, params[0], vessel_type, vessel)
        design = LinearAlgebraController(
            params=nominal,
            period=s["control_period"],
            roots=roots,
            taylor_order=cvalues["taylor_order"],
            heading=cvalues["heading"],
            integral_on=cvalues["integral_on"],
            anti_windup=variant.anti_windup,
            limits=vessel_type.controller_limits(vessel, plant.limits),
        )
        controller = vessel_type.wrap_controller(design, vessel)
        # [observer]: the wave filter between the fleet's measured states and the controllers
        if "observer" in scenario.data:
            from mjship.scenario.observer import wrap_batch

            controller = wrap_batch(
                scenario.data["observer"],
                controller,
                state_names=plant.dynamics.state_names,
                period=s["control_period"],
            )
        reference = scenario.build_reference()
        if reference is None:
            raise ScenarioError("[reference]: the Monte Carlo experiment needs a reference to score")
        q0, nu0 = scenario.initial_state(reference)
        load = batch_load(scenario, params, [d["disturbance_seed"] for d in draws], s["control_period"])
        if self.options["engine"] == "mjx":
            plant = on_mjx(plant, vessel_type, vessel, s["timestep"])
        return {
            "plant": plant,
            "controller": controller,
            "design": design,
            "reference": reference,
            "q0": q0,
            "nu0": nu0,
            "load": load,
            "draws": draws,
        }


def on_mjx(fleet, vessel_type, vessel: dict, timestep: float):
    """``fleet`` (an engine fleet) with its physics on MJX (:class:`mjship.mjx.engine.MjxEngineFleet`), or
    ``ScenarioError`` naming ``[montecarlo].engine`` where it cannot run there."""
    from mjship.mjx import missing

    why = missing()
    if why is None:
        from mjship.mjx.engine import unsupported

        why = unsupported(fleet)
    if why is not None:
        fleet.close()
        raise ScenarioError(f'[montecarlo].engine: "mjx": {why}')
    from mjship.mjx.engine import MjxEngineFleet

    single, _ = vessel_type.build(vessel, timestep)
    out = MjxEngineFleet.of_scene(fleet, single.scene)
    fleet.close()
    return out


def batch_load(scenario: scn.Scenario, params, seeds, period: float):
    """The scenario's ``[disturbance]`` tables as one batched load (or ``None``)."""
    loads, random_loads = [], 0
    for values in scenario.disturbances():
        kind = values["type"]
        if kind == "none":
            continue
        if kind == "paper_b":
            random_loads += 1
            amplitude = np.stack([np.array(values["scale"], float) * [p.m11, p.m22, p.m33] for p in params])
            loads.append(PaperBDisturbance.batched(amplitude, hold=period, seeds=seeds))
        elif kind == "constant":
            loads.append(
                ConstantLoad(
                    np.broadcast_to(np.asarray(values["force"], float), (len(params), 3)), frame=values["frame"]
                )
            )
        else:
            raise ScenarioError(
                f"[disturbance].type: {kind!r} has no batched version (batched: none, paper_b, constant)"
            )
    if random_loads > 1:
        raise ScenarioError("[disturbance]: the batch supports at most one random (paper_b) load")
    return None if not loads else loads[0] if len(loads) == 1 else SumOfLoads(loads)


#: Largest default chunk [samples]: bounds a worker's memory (the batch keeps every sample's error
#: at every control period: 8 bytes x samples x periods, 16 MB for 500 x 4000).
MAX_CHUNK = 500

#: Chunks per worker the default chunk size gives at least: every worker of a cluster has work, and
#: the last chunks to finish are short.  Not more: a chunk's batch costs ~2.3 s of fixed per-step
#: overhead (paper-b-mc-eight, 20000 steps) besides ~12 ms a sample, so 4 chunks per worker made
#: paper B's experiment 1.3x slower on 2 cores than 2 (benchmarks/README.md, bench_mc).
CHUNKS_PER_WORKER = 2

#: About how many evenly spaced trials per controller ``fig3`` draws (besides the best and the worst).
FIG3_EVEN = 40


def default_chunk(samples: int, variants: int, workers: int, *, cap: int = MAX_CHUNK) -> int:
    """Samples per chunk: at most ``cap``, and small enough for at least ``CHUNKS_PER_WORKER x workers``
    chunks in all (a multiple of ``workers`` where the samples allow, so that no worker idles at the end).
    """
    if samples < 1 or variants < 1 or workers < 1:
        raise ValueError(f"default_chunk: samples, variants and workers must be >= 1, got {samples, variants, workers}")
    per_variant = -(-CHUNKS_PER_WORKER * workers // variants)
    while (per_variant * variants) % workers and per_variant < samples:
        per_variant += 1
    size = -(-samples // per_variant)
    if -(-samples // size) < per_variant:  # rounding up left too few chunks: round down instead
        size = max(1, samples // per_variant)
    return max(1, min(cap, size))


def fig3_stride(samples: int) -> int:
    """Every how many samples a trajectory is kept for ``fig3``: about :data:`FIG3_EVEN` per controller."""
    return max(1, -(-samples // FIG3_EVEN))


def kept_samples(sample: np.ndarray, cost: np.ndarray, diverged: np.ndarray, stride: int) -> np.ndarray:
    """Positions (into ``sample``) of the trajectories a chunk keeps for ``fig3``.

    Every sample whose number is a multiple of ``stride``, and the least- and
    largest-cost converged samples (first on ties): the experiment's best and
    worst are then among the chunks' kept ones, whatever the chunking.
    """
    keep = set(np.flatnonzero(sample % stride == 0).tolist())
    ok = np.flatnonzero(~diverged)
    if len(ok):
        keep.add(int(ok[np.argmin(cost[ok])]))
        keep.add(int(ok[np.argmax(cost[ok])]))
    return np.array(sorted(keep), dtype=np.int64)


def executor_workers(executor) -> int | None:
    """How many chunks ``executor`` runs at once, where it says: a local pool's ``max_workers``,
    a Dask executor's total threads; else None."""
    count = getattr(executor, "_max_workers", None)
    if isinstance(count, int) and count > 0:
        return count
    client = getattr(executor, "_client", None)  # distributed.client.ClientExecutor
    if client is not None:
        try:
            return max(1, sum(client.nthreads().values()))
        except Exception:  # noqa: BLE001  (a cluster that cannot say: fall back to the default)
            return None
    return None


def run_chunk(chunk: Chunk) -> dict:
    """Simulate one chunk; returns its columns and the kept trajectories (:func:`kept_samples`). Runs in a worker.

    In a worker process (not the caller's own) MuJoCo steps without the bindings' timer callback
    (:func:`mjship.core.engine_fleet.lean_timer`: ``data.timer`` is not kept there).
    """
    if multiprocessing.parent_process() is not None:
        from mjship.core.engine_fleet import lean_timer

        lean_timer()
    experiment = Experiment(
        scn.Scenario(chunk.data),
        take_montecarlo(chunk.data.get("montecarlo", {})),
        chunk.stop,
        chunk.seed,
    )
    setup = experiment.chunk_setup(chunk)
    s, o = experiment.scenario.settings, experiment.options
    result = simulate_batch(
        setup["plant"],
        setup["controller"],
        setup["reference"],
        duration=s["duration"],
        control_period=s["control_period"],
        q0=setup["q0"],
        nu0=setup["nu0"],
        load=setup["load"],
        divergence_error=o["divergence_error"],
        max_speed=o["max_speed"],
        trajectory_every=o["trajectory_every"],
    )
    p, controller = chunk.variant.p, setup["design"]
    roots = np.stack([d["roots"] for d in setup["draws"]])
    gains = np.concatenate([controller.k[None, :], controller.integral_gains]).T  # (n, p+1), eq. 30-31
    sample = np.arange(chunk.start, chunk.stop)
    cost, diverged = result.cost, result.diverged
    kept = kept_samples(sample, cost, diverged, chunk.stride)
    return {
        "name": chunk.name,
        "label": chunk.variant.label,
        "p": p,
        "anti_windup": chunk.variant.anti_windup,
        "sample": sample,
        "roots": roots,
        "gains": gains,
        "scale": np.array([d["scale"] for d in setup["draws"]]),
        "disturbance_seed": np.array([d["disturbance_seed"] for d in setup["draws"]], np.uint64),
        "cost": cost,
        "max_error": result.max_error,
        "final_error": result.final_error,
        "diverged": diverged,
        "reason": result.reason.astype(str),
        "diverged_at": result.diverged_at,
        "kept": sample[kept],
        "trajectory": result.trajectory[kept].astype(np.float32),
        "reference": result.reference[:: o["trajectory_every"]],
    }


def default_executor(n_chunks: int, engine: str = "mujoco") -> Executor:
    """Local processes, one per CPU (at most one per chunk); Ctrl-C goes to the parent only.  On the mjx
    engine one thread of this process: JAX parallelises on its device, and a process forked from one that
    has started JAX can deadlock."""
    if engine == "mjx":
        from concurrent.futures import ThreadPoolExecutor

        return ThreadPoolExecutor(1)
    return ProcessPoolExecutor(max_workers=max(1, min(os.cpu_count() or 1, n_chunks)), initializer=_ignore_sigint)


def _ignore_sigint() -> None:
    from mjship.core.outdir import die_with_parent

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a forked worker must not inherit the CLI's cleanup handler
    die_with_parent()  # a parent killed with kill -9 leaves no orphaned worker


def stop_workers(executor: Executor) -> None:
    """Cancel what is queued and end a local process pool's workers now (their chunks are lost)."""
    processes = list((getattr(executor, "_processes", None) or {}).values())  # gone after shutdown
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()


# -------------------------------------------------------------- chunk files
#: The chunk files' format: 2 since each records its identity (:meth:`Chunk.identity`); 1 (no ``format``) before.
CHUNK_FORMAT = 2

#: What a chunk file's ``meta`` records besides the arrays.
_META_KEYS = ("format", "run", "index", "name", "label", "p", "anti_windup", "start", "stop")

#: The arrays of a chunk file with one row per sample.
_PER_SAMPLE = (
    "sample",
    "roots",
    "gains",
    "scale",
    "disturbance_seed",
    "cost",
    "max_error",
    "final_error",
    "diverged",
    "reason",
    "diverged_at",
)


class ChunkError(ScenarioError):
    """A chunk file that ``--resume`` cannot use (unreadable, or not this run's chunk); the message names it."""


def run_id(run: dict) -> str:
    """The experiment's id: a hash of ``run.json``'s contents (the resolved experiment and the chunk size)."""
    text = json.dumps(run, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(text.encode()).hexdigest()


def save_chunk(folder: Path, result: dict, identity: dict | None = None) -> None:
    """Write a finished chunk atomically (a half-written file never counts as done).

    ``identity`` (:meth:`Chunk.identity`) goes into the file's ``meta`` with the chunk's name and controller.
    """
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / f".{result['name']}{_HALF_SAVED}"
    meta = {k: result[k] for k in _META_KEYS if k in result} | (identity or {})
    arrays = {k: v for k, v in result.items() if k not in meta}
    np.savez(tmp, meta=json.dumps(meta), **arrays)
    os.replace(tmp, folder / f"{result['name']}.npz")


#: The suffix of the hidden temporary :func:`save_chunk` writes before renaming it.
_HALF_SAVED = ".tmp.npz"


def remove_half_saved(folder: Path) -> None:
    """Delete :func:`save_chunk`'s temporaries left in ``folder`` by a run stopped while saving."""
    for path in folder.glob(f".*{_HALF_SAVED}") if folder.is_dir() else ():
        path.unlink(missing_ok=True)


def load_chunk(path: Path) -> dict:
    """A chunk file's arrays and ``meta``; :class:`ChunkError` (one line, naming ``path``) if it cannot be read.

    Never unpickles: a file holding Python objects is refused.
    """
    try:
        size = path.stat().st_size
    except OSError as err:
        raise _unreadable(path, err.strerror or str(err)) from None
    if size == 0:
        raise _unreadable(path, "an empty file")
    try:
        f = np.load(path, allow_pickle=False)
        if not isinstance(f, np.lib.npyio.NpzFile):
            raise _unreadable(path, "a single .npy array, not a chunk's .npz archive")
        with f:
            if "meta" not in f.files:
                raise _unreadable(path, "a .npz archive of something else: no chunk meta")
            out = {k: f[k] for k in f.files if k != "meta"}
            meta = json.loads(str(f["meta"]))
    except ChunkError:
        raise
    except zipfile.BadZipFile as err:
        raise _unreadable(path, f"truncated or corrupt .npz archive: {_one_line(err)}") from None
    except EOFError:
        raise _unreadable(path, "truncated") from None
    except ValueError as err:
        if "Object arrays" in str(err):  # numpy refuses an object array without allow_pickle
            raise _unreadable(path, "it holds pickled Python objects, which are never loaded") from None
        if "pickled" in str(err):  # neither .npz nor .npy: numpy would read it as a pickle
            raise _unreadable(path, "not a .npz archive") from None
        raise _unreadable(path, _one_line(err)) from None
    except OSError as err:
        raise _unreadable(path, err.strerror or str(err)) from None
    except Exception as err:  # noqa: BLE001  (anything else a damaged file raises: one line, never a traceback)
        raise _unreadable(path, f"{type(err).__name__}: {_one_line(err)}") from None
    if not isinstance(meta, dict):
        raise _unreadable(path, "a .npz archive of something else: its meta is not a chunk's")
    out.update(meta)
    if "kept" not in out and "trajectory" in out:  # written before chunks kept only fig3's trajectories
        out["kept"] = out.get("sample")
    return out


def check_chunk(path: Path, chunk: Chunk) -> dict:
    """Load ``path`` and check that it is ``chunk``'s file: its identity and its arrays' shapes.

    A file of another chunk of this run, of another experiment, of an older mjship (no identity),
    or one that cannot be read raises :class:`ChunkError` naming ``path`` and what to do.
    """
    r = load_chunk(path)
    try:
        _check_identity_and_shapes(path, r, chunk)
    except ChunkError:
        raise
    except (TypeError, ValueError, AttributeError, IndexError, KeyError) as err:  # a meta or array of another kind
        raise _unreadable(path, f"a damaged chunk: {type(err).__name__}: {_one_line(err)}") from None
    return r


def _check_identity_and_shapes(path: Path, r: dict, chunk: Chunk) -> None:
    fix = "delete it and --resume recomputes it"
    if r.get("format") != CHUNK_FORMAT or not isinstance(r.get("run"), str):
        raise ChunkError(
            f"{path}: written by an older mjship (it does not record which experiment and chunk it is); "
            f"{fix}, or rerun into a new --out"
        )
    want = chunk.identity()
    if r["run"] != want["run"]:
        raise ChunkError(f"{path}: a chunk of another experiment (not the one run.json describes); {fix}")
    if any(type(r.get(k)) is not type(want[k]) or r.get(k) != want[k] for k in _META_KEYS):
        held = _describe(r)
        raise ChunkError(f"{path}: holds chunk {held}, not {chunk.describe()}; {fix}")
    n, width = chunk.stop - chunk.start, chunk.variant.p + 1
    missing = [k for k in (*_PER_SAMPLE, "kept", "trajectory", "reference") if k not in r]
    if missing:
        raise _unreadable(path, f"a damaged chunk: no {missing[0]!r}")
    bad = [k for k in _PER_SAMPLE if r[k].ndim < 1 or len(r[k]) != n]
    bad += [k for k in ("roots", "gains") if r[k].shape != (n, width)]
    if bad:
        raise _unreadable(path, f"a damaged chunk: {bad[0]!r} has shape {r[bad[0]].shape} for {n} samples")
    if not np.array_equal(r["sample"], np.arange(chunk.start, chunk.stop)):
        raise _unreadable(path, f"a damaged chunk: its samples are not {chunk.start}..{chunk.stop - 1}")
    if r["kept"].ndim != 1 or len(r["trajectory"]) != len(r["kept"]) or not np.isin(r["kept"], r["sample"]).all():
        raise _unreadable(path, "a damaged chunk: its kept trajectories do not match its samples")


def _describe(r: dict) -> str:
    try:
        return f"{r['name']} ({r['label']}, samples {int(r['start'])}..{int(r['stop']) - 1})"
    except (KeyError, TypeError, ValueError):
        return repr(r.get("name"))


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split()) or type(err).__name__


def _unreadable(path: Path, why: str) -> ChunkError:
    return ChunkError(f"{path}: not a usable chunk file ({why}); delete it and --resume recomputes it")
