"""The hull model on MJX (``mjship.mjx``): vessel-steps/s of the batched JAX/MJX fleet on the default
JAX device, against the CPU fleet and a lean bare step, in one run.

    python benchmarks/bench_gpu.py                      # 1024 CyberShips, 100 RK4 steps of 0.1 s
    python benchmarks/bench_gpu.py --hulls 4096 --steps 200

Prints, with the JAX device named and the load average at the start and the end (the machine is shared):
* lean: a bare ``mj_step`` of the CyberShip's model without the hull plugin (contacts off, RK4 at the same
  step, the bindings' timer callback off), one thread: vessel-steps/s;
* the CPU fleet: ``mujoco.rollout`` of the C plugin's model (``mjship.hull``, RK4), one model per hull, as
  ``EngineFleet`` steps it, on every core: vessel-steps/s;
* the MJX fleet: :class:`mjship.mjx.fleet.MjxFleet` (the hull in JAX at every RK4 stage, MJX's actuator
  loads), jitted, vmapped over the hulls, timed after its compile (its compile time printed apart):
  vessel-steps/s and the ratios against both.  Commands held over the run, every hull its own;
* the vector environments of the CyberShip's ``track_circle`` (0.1 s control steps, one RK4 step each, the
  observation and reward included, autoreset on): the CPU fleet's (:class:`mjship.gym.fleet.TrackFleet`, the C
  plugin, the default threads and shards) and the MJX one's (:class:`mjship.gym.mjx_vector.MjxTrackFleet`, every
  step one jitted call on the device, the actions a device array): env-steps/s and their ratio, in calm water
  and in a sea (first-order and drift loads at every physics step: on the CPU the sea's numpy code hull by hull,
  on the device :func:`mjship.environment.waves.first_order_wrench` batched).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from mujoco import rollout  # noqa: E402

from mjship.core.engine_fleet import lean_timer  # noqa: E402
from mjship.mjx import hull as jhull  # noqa: E402

jhull.enable_x64()

import jax  # noqa: E402

from mjship.mjx.fleet import MjxFleet, as_device, vessel_steps  # noqa: E402
from mjship.native import mjcf  # noqa: E402

SCENE = Path(__file__).resolve().parent.parent / "models_xml" / "cybership" / "cybership.xml"


def load() -> str:
    return Path("/proc/loadavg").read_text().split(" ")[0] if Path("/proc/loadavg").exists() else "n/a"


def _rk4(model: mujoco.MjModel, timestep: float) -> mujoco.MjModel:
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.timestep = timestep
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return model


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hulls", type=int, default=1024)
    parser.add_argument("--steps", type=int, default=100, help="RK4 steps per hull")
    parser.add_argument("--timestep", type=float, default=0.1, help="the CyberShip's RK4 step [s]")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--envs", type=int, default=1024, help="vector environments' size")
    parser.add_argument("--env-steps", type=int, default=50, help="control steps timed per vector-env repeat")
    args = parser.parse_args(argv)
    n, steps, h = args.hulls, args.steps, args.timestep
    lean_timer()
    device = jax.devices()[0]
    print(f"load average at start: {load()}")
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}, "
        f"MuJoCo {mujoco.__version__}, JAX {jax.__version__}, device: {device.platform} ({device.device_kind})"
    )
    rng = np.random.default_rng(0)
    command = rng.uniform(-1.0, 1.0, (n, 2))

    plain = _rk4(mjcf.load_model(SCENE, plugin=False), h)
    data = mujoco.MjData(plain)
    data.ctrl[:] = 0.5
    best = np.inf
    for _ in range(args.repeats):
        t = time.perf_counter()
        mujoco.mj_step(plain, data, 20000)
        best = min(best, time.perf_counter() - t)
    lean = 20000 / best
    print(f"lean bare mj_step (no plugin, 1 thread): {lean:,.0f} vessel-steps/s ({1e6 / lean:.2f} us/step)")

    plugin = _rk4(mjcf.load_model(SCENE, plugin=True), h)
    nthread = os.cpu_count() or 1
    datas = [mujoco.MjData(plugin) for _ in range(nthread)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    row = np.empty(mujoco.mj_stateSize(plugin, spec))
    mujoco.mj_getState(plugin, datas[0], row, spec)
    initial = np.repeat(row[None], n, axis=0)
    control = np.repeat(command[:, None, :], steps, axis=1)
    best = np.inf
    with rollout.Rollout(nthread=nthread) as pool:
        for _ in range(args.repeats):
            t = time.perf_counter()
            pool.rollout([plugin] * n, datas, initial, control, nstep=steps)
            best = min(best, time.perf_counter() - t)
    cpu = n * steps / best
    print(f"CPU fleet (mujoco.rollout, C plugin, {nthread} threads, {n} hulls): {cpu:,.0f} vessel-steps/s")

    fleet = MjxFleet(plugin, mjcf.load_model(SCENE, plugin=False), n=n)
    inputs = as_device(np.zeros((n, 3)), np.zeros((n, 3)), command[:, None, :], np.zeros((n, 2)))
    t = time.perf_counter()
    fleet.run(*inputs, steps)[0].block_until_ready()
    compile_s = time.perf_counter() - t
    best = np.inf
    for _ in range(args.repeats):
        t = time.perf_counter()
        fleet.run(*inputs, steps)[0].block_until_ready()
        best = min(best, time.perf_counter() - t)
    gpu = vessel_steps(n, 1, steps) / best
    print(
        f"MJX fleet on {device.platform} ({n} hulls, first call {compile_s:.1f} s with the compile): "
        f"{gpu:,.0f} vessel-steps/s = {gpu / cpu:.3g} x the CPU fleet, {gpu / lean:.3g} x lean"
    )
    vector(args.envs, args.env_steps, args.repeats, device, None)
    from mjship.environment import Waves
    from mjship.vessels.cybership.hull import CYBERSHIP

    sea = Waves(hs=0.03, tp=1.0, direction=0.8, hull=CYBERSHIP, n_components=40, drift_coefficient=0.5)
    vector(args.envs, args.env_steps, args.repeats, device, sea)
    print(f"load average at end: {load()}")


def vector(n: int, steps: int, repeats: int, device, sea) -> None:
    """env-steps/s of the CPU and MJX vector environments of the CyberShip's track_circle (see the docstring),
    in calm water (``sea`` None) or in a sea (its first-order and drift loads at every physics step)."""
    import jax.numpy as jnp

    from mjship.gym.fleet import TrackFleet
    from mjship.gym.mjx_vector import MjxTrackFleet

    where = "calm water" if sea is None else f"a sea (Hs {sea.hs} m, Tp {sea.tp} s, {sea.n_components} harmonics)"
    print(f"vector environments, CyberShip track_circle, {where}:")
    kw = {} if sea is None else {"load": sea}
    actions = np.random.default_rng(1).uniform(-1.0, 1.0, (steps, n, 2))
    cpu = TrackFleet(n, domain="cybership", task="track_circle", **kw)
    cpu.seed(range(n))
    cpu.reset()
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        for a in actions:
            _, failed, timed_out = cpu.step(a)
            cpu.reset(failed | timed_out)
        best = min(best, time.perf_counter() - t)
    cpu_rate, threads = n * steps / best, cpu.threads
    cpu.close()
    print(f"CPU vector env (TrackFleet, C plugin, {threads} threads, {n} envs): {cpu_rate:,.0f} env-steps/s")
    dev = MjxTrackFleet(n, domain="cybership", task="track_circle", **kw)
    dev.reset(seed=0)
    on_device = jnp.asarray(actions)
    t = time.perf_counter()
    dev.step(on_device[0])[0].block_until_ready()
    compile_s = time.perf_counter() - t
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        for a in on_device:
            reward = dev.step(a)[0]
        reward.block_until_ready()
        best = min(best, time.perf_counter() - t)
    rate = n * steps / best
    print(
        f"MJX vector env on {device.platform} ({n} envs, first step {compile_s:.1f} s with the compile): "
        f"{rate:,.0f} env-steps/s = {rate / cpu_rate:.3g} x the CPU vector env"
    )


if __name__ == "__main__":
    main()
