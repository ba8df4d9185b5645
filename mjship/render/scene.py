"""The offscreen renderer of a logged run: one MuJoCo renderer, two cameras, overlay geoms.

One :class:`ShipRenderer` owns one ``mujoco.Renderer`` (one GL context, one
``MjvScene``) for all its frames.  Each frame replays the log at time ``t``
(:mod:`mjship.render.replay`), updates the scene for the chosen camera, adds
the overlay geoms -- reference path, wake trail, line-of-sight point, spinning
propeller blades on hulls without a propeller joint -- straight into
``renderer.scene``, sets the rudder and propeller joints (where the model has
them) to the logged rudder angle and a spin angle, and draws the caption
strip and the stern inset.  The MJCF is not edited:
the renderer works on its own copy of the plant's model (in a sea with waves,
the scene compiled again with the sea surface's height field,
:mod:`mjship.render.sea`).
"""

from __future__ import annotations

import copy
import math

import mujoco
import numpy as np
from scipy.ndimage import gaussian_filter1d

from mjship.core.simulate import load_spec
from mjship.render import backend, geoms, sea
from mjship.render.caption import Caption
from mjship.render.inset import SternView
from mjship.render.replay import Replay, signed_distance_to_path
from mjship.render.water import paint_water

CAMERAS = ("chase", "top")
#: (shadows, reflections, multisamples) of each quality.  On a CPU (Mesa llvmpipe) the
#: multisampled offscreen buffer and the reflection pass cost most: "fast" drops them to
#: stay above 30 frames/s at 640x480; "high" is for stills and short gallery clips.
QUALITY = {
    "fast": (False, False, 0),
    "high": (True, True, 4),
}
PATH_RGBA = (1.0, 0.85, 0.2, 0.9)  # reference path: amber
TRAIL_RGBA = (0.55, 0.9, 1.0, 0.9)  # the track sailed: pale cyan, fading with age
WAKE_RGBA = (1.0, 1.0, 1.0, 0.7)  # Kelvin wake arms: white foam
LOS_RGBA = (1.0, 0.2, 0.8, 1.0)  # line-of-sight point: magenta
BLADE_RGBA = (0.75, 0.65, 0.25, 1.0)  # bronze propeller blades
MAX_SEGMENTS = 300  # per polyline: keeps the per-frame geom count and cost bounded
MARKER_PX = 24  # from above, hulls shorter than this many pixels get a ring
MARKER_RGBA = (1.0, 1.0, 1.0, 0.9)
WAKE_LENGTHS = 2.0  # Kelvin wake drawn over the last 2 hull lengths sailed


class ShipRenderer:
    """Render frames of a logged run of one hull.

    Parameters
    ----------
    plant : the :class:`~mjship.core.simulate.Plant` that ran (its model is copied, not changed).
    log : the run.
    width, height : frame size [px].
    quality : "fast" (no shadows or reflections) or "high".
    speedup : playback speed-up; sets how fast the chase camera turns and the propellers spin.
    los : optional (n, 2) line-of-sight points [m] at the log's times.
    path : optional (m, 2) route [m] to draw (and measure cross-track error from) instead
        of the logged reference.
    title : text at the left of the caption strip.
    caption_fields : which caption figures to show (None: all there are).
    stern_view : draw the stern inset (propellers, rudder); None: when the hull has either.
    waves : the run's :class:`~mjship.environment.Waves` (e.g. ``sea.waves_of(setup.load)``);
        the water then follows its elevation (:mod:`mjship.render.sea`).  None, or a plant
        without a ``scene`` MJCF path to compile again: a flat sea.
    wave_scale : vertical exaggeration of the drawn waves (1: true scale).
    """

    def __init__(
        self,
        plant,
        log,
        *,
        width: int = 640,
        height: int = 480,
        quality: str = "fast",
        speedup: float = 1.0,
        los: np.ndarray | None = None,
        path: np.ndarray | None = None,
        title: str = "",
        caption_fields: tuple[str, ...] | None = None,
        stern_view: bool | None = None,
        waves=None,
        wave_scale: float = 1.0,
    ):
        if quality not in QUALITY:
            raise ValueError(f"quality must be one of {', '.join(QUALITY)}, got {quality!r}")
        if backend.select_backend() is not None:
            raise backend.gl_error()
        self.width, self.height = int(width), int(height)
        model = self._render_model(plant, waves, wave_scale)
        # The offscreen buffer is exactly the frame: llvmpipe clears (and resolves) all of it per frame.
        model.vis.global_.offwidth, model.vis.global_.offheight = self.width, self.height
        shadow, reflection, model.vis.quality.offsamples = QUALITY[quality]
        self.model, self.data = model, mujoco.MjData(model)
        self.index = plant.vessel.index
        self.replay = Replay(log, model, plant.dynamics, self.index)
        self._hull_geometry()
        tile = 3.0 * self.length  # [m] per repeat of the water texture
        paint_water(model, tile=tile)
        self.sea = None
        if model.nbody > plant.model.nbody:  # compiled with the sea's height field
            self.sea = sea.SeaPatch(model, waves, length=self.length, tile=tile, scale=wave_scale)
        # Clip planes from the hull's size, not the scene's extent: the stern inset looks from
        # a fraction of a hull length, the top camera from a few route lengths.
        model.vis.map.znear = 0.02 * self.length / model.stat.extent
        model.vis.map.zfar = 500.0 * self.length / model.stat.extent
        try:
            self.renderer = mujoco.Renderer(model, self.height, self.width)
        except Exception as err:  # GL context or MjrContext creation: no usable OpenGL
            raise backend.gl_error(err) from None
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadow
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = reflection
        self.speedup = float(speedup)
        self.los = None if los is None else np.asarray(los, float)
        self.caption = Caption(self.width, self.height, title=title, fields=caption_fields)
        self._prepare_overlays(log, path)
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.stern = None
        if stern_view if stern_view is not None else bool(self.propellers or self._joints):
            w = max(16, round(self.width * 0.3) // 2 * 2)
            self.stern = SternView(
                model, width=w, height=max(16, round(w * 0.75) // 2 * 2), length=self.length, stern_x=self.stern_x
            )

    # ------------------------------------------------------------ set-up
    @staticmethod
    def _render_model(plant, waves, scale: float) -> mujoco.MjModel:
        """The renderer's own model: a copy of the plant's, or (with waves) its scene compiled again
        with the sea's height field added."""
        scene = getattr(plant, "scene", None)
        if waves is None or scene is None:
            return copy.deepcopy(plant.model)
        spec = load_spec(scene, plugin=False)  # a kinematic replay: no hydrodynamics
        sea.add_to_spec(spec, depth=sea.depth(waves, scale))
        model = spec.compile()
        model.opt.timestep = plant.model.opt.timestep
        if (model.nq, model.nv) != (plant.model.nq, plant.model.nv):
            raise ValueError(f"the scene {scene} no longer compiles to the plant's model")
        return model

    def _hull_geometry(self) -> None:
        """Vessel geoms, length [m], propeller and rudder geoms, from the model at rest."""
        m, d = self.model, self.data
        joint = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, self.replay.dynamics.joints[0])
        root = m.body_rootid[m.jnt_bodyid[joint]]
        self.hull_body = int(m.jnt_bodyid[joint])
        self.vessel_geoms = np.flatnonzero(m.body_rootid[m.geom_bodyid] == root)
        mujoco.mj_forward(m, d)
        body_pos, body_rot = d.xpos[self.hull_body], d.xmat[self.hull_body].reshape(3, 3)
        corners = []
        for g in self.vessel_geoms:
            centre, half = m.geom_aabb[g, :3], m.geom_aabb[g, 3:]
            box = centre + half * np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
            world = d.geom_xpos[g] + box @ d.geom_xmat[g].reshape(3, 3).T
            corners.append((world - body_pos) @ body_rot)
        corners = np.concatenate(corners)
        self.length = float(np.ptp(corners[:, 0]))  # hull length over all [m]
        self.stern_x = float(corners[:, 0].min())  # aft end in the body frame [m]
        # The parts the vessel declares (its dynamics' render_hints), looked up in the hull's tree.
        hints = self.replay.dynamics.render_hints
        self.joint_qpos = {}  # machinery joints: "rudder", "propeller" -> qpos address
        for kind, name in (("rudder", hints.rudder_joint), ("propeller", hints.propeller_joint)):
            jid = -1 if name is None else mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid >= 0 and m.body_rootid[m.jnt_bodyid[jid]] == root:
                self.joint_qpos[kind] = int(m.jnt_qposadr[jid])
        # a propeller without a joint gets blades drawn on its disc geoms
        discs = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name) for name in hints.propeller_geoms]
        self.propellers = [] if "propeller" in self.joint_qpos else [int(g) for g in self.vessel_geoms if g in discs]

    def _prepare_overlays(self, log, path) -> None:
        r = self.replay
        self.z_line = 0.01 * self.length  # just above the water: no z-fighting
        self.path = None
        if path is not None:
            self.path = np.asarray(path, float)
        elif r.has_reference:
            ref = log.reference[np.all(np.isfinite(log.reference), axis=1)]
            step = max(1, len(ref) // MAX_SEGMENTS)
            self.path = np.vstack([ref[::step], ref[-1:]])
        self.line_px = max(1.5, self.height / 240 * 1.5)
        # the route does not change: its line geoms are made once and copied into every frame's scene
        self._path_geoms = (
            None
            if self.path is None
            else geoms.line_geoms(self.path, z=self.z_line, rgba=PATH_RGBA, width=self.line_px)
        )
        # Propeller spin: thrust fraction integrated in time, 1.5 rev/s of video at full thrust.
        signal = self._propeller_signal(log)
        spin = None
        if signal is not None:
            rate = 1.5 * 2 * math.pi / self.speedup * signal  # [rad per simulated second]
            spin = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(log.t))])
        self._spin = spin if self.propellers else None
        # Machinery joints replayed from the log: (qpos address, value at each log time).
        self._joints = []
        if "rudder" in self.joint_qpos and "delta" in log.state_names:
            self._joints.append((self.joint_qpos["rudder"], log.column("delta")))
        if "propeller" in self.joint_qpos and spin is not None:
            self._joints.append((self.joint_qpos["propeller"], spin))
        self._rudder_column = "delta" if "delta" in log.state_names else None
        # Chase camera heading: the hull's heading smoothed (Gaussian, sigma = half a second of video).
        psi = r.column("psi", log.t) if "psi" in log.state_names else np.zeros(len(log.t))
        dt = float(np.median(np.diff(log.t))) if len(log.t) > 1 else 1.0
        self._chase_psi = gaussian_filter1d(psi, sigma=max(1e-6, 0.5 * self.speedup / dt), mode="nearest")
        pos = log.state[:, :2]
        self._sailed = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pos, axis=0).T))])  # [m]
        lo, hi = pos.min(axis=0), pos.max(axis=0)
        if self.path is not None:
            lo, hi = np.minimum(lo, self.path.min(axis=0)), np.maximum(hi, self.path.max(axis=0))
        if self.los is not None:
            finite = self.los[np.all(np.isfinite(self.los), axis=1)]
            if len(finite):
                lo, hi = np.minimum(lo, finite.min(axis=0)), np.maximum(hi, finite.max(axis=0))
        self.bounds = (lo - 0.6 * self.length, hi + 0.6 * self.length)

    @staticmethod
    def _propeller_signal(log) -> np.ndarray | None:
        """Shaft speed, or thrust, as a fraction of its largest magnitude in the run, (n,)."""
        if "n" in log.state_names:
            s = log.column("n")
        elif "surge" in log.actuator_names:
            s = log.applied[:, log.actuator_names.index("surge")]
        else:
            return None
        peak = np.max(np.abs(s))
        return s / peak if peak > 0 else s

    # ------------------------------------------------------------ cameras
    def _set_camera(self, kind: str, t: float, state: np.ndarray) -> None:
        cam, L = self.camera, self.length
        if kind == "chase":
            psi = float(np.interp(t, self.replay.log.t, self._chase_psi))
            cam.lookat[:] = (state[0], state[1], 0.1 * L)
            cam.distance = 2.2 * L
            cam.azimuth = math.degrees(psi) + 25.0  # from behind, a little to port
            cam.elevation = -24.0
        elif kind == "top":
            (x0, y0), (x1, y1) = self.bounds
            aspect = self.width / self.height
            half = max((y1 - y0) / 2, (x1 - x0) / 2 / aspect) / 0.92  # room for the caption strip
            fovy = math.radians(self.model.vis.global_.fovy)
            cam.lookat[:] = ((x0 + x1) / 2, (y0 + y1) / 2 - 0.06 * half, 0.0)
            cam.distance = half / math.tan(fovy / 2)
            cam.azimuth, cam.elevation = 90.0, -90.0
        else:
            raise ValueError(f"camera must be one of {', '.join(CAMERAS)}, got {kind!r}")

    # ------------------------------------------------------------ overlays
    def _overlays(self, scn: mujoco.MjvScene, t: float, state: np.ndarray, camera: str) -> None:
        z, px, log = self.z_line, self.line_px, self.replay.log
        # From above, a hull or LOS point smaller than a few pixels gets a marker of fixed pixel size.
        metres_per_px = 0.0
        if camera == "top":
            fovy = math.radians(self.model.vis.global_.fovy)
            metres_per_px = self.camera.distance * math.tan(fovy / 2) / (self.height / 2)
            if self.length < MARKER_PX * metres_per_px:
                ring = np.linspace(0, 2 * np.pi, 33)
                circle = state[:2] + MARKER_PX / 2 * metres_per_px * np.column_stack([np.cos(ring), np.sin(ring)])
                geoms.polyline(scn, circle, z=2 * z, rgba=MARKER_RGBA, width=px)
        if self._path_geoms is not None:
            geoms.add_block(scn, self._path_geoms)
        k = int(np.searchsorted(log.t, t, side="right"))
        past = log.state[:k, :2]
        if len(past):
            step = max(1, len(past) // MAX_SEGMENTS)
            trail = np.vstack([past[::step], state[None, :2]])
            fade = 0.15 + 0.85 * np.arange(1, len(trail)) / max(1, len(trail) - 1)
            geoms.polyline(scn, trail, z=1.5 * z, rgba=TRAIL_RGBA, width=px, alpha=fade)  # above the path
            self._kelvin_wake(scn, k, state)
        if self.los is not None:
            p = np.array([np.interp(t, log.t, self.los[:, j]) for j in range(2)])
            if np.all(np.isfinite(p)):
                radius = max(0.12 * self.length, 4 * px * metres_per_px)
                geoms.add_geom(
                    scn,
                    mujoco.mjtGeom.mjGEOM_SPHERE,
                    np.full(3, radius),
                    np.array([p[0], p[1], z]),
                    np.eye(3).ravel(),
                    np.array(LOS_RGBA),
                )
                geoms.polyline(scn, np.array([state[:2], p]), z=z, rgba=LOS_RGBA, width=px)

    def _kelvin_wake(self, scn: mujoco.MjvScene, k: int, state: np.ndarray) -> None:
        """The two arms of the Kelvin wake over the last ``WAKE_LENGTHS`` hull lengths sailed."""
        log, L = self.replay.log, self.length
        psi_col = log.state_names.index("psi") if "psi" in log.state_names else None
        if psi_col is None:
            return
        first = int(np.searchsorted(self._sailed, self._sailed[k - 1] - WAKE_LENGTHS * L)) if k else 0
        rows = np.arange(first, k)[::-1]
        if len(rows) < 2:
            return
        rows = rows[:: max(1, len(rows) // 40)]
        psi = log.state[rows, psi_col]
        stern = log.state[rows, :2] - 0.5 * L * np.column_stack([np.cos(psi), np.sin(psi)])
        travelled = self._sailed[k - 1] - self._sailed[rows]
        fade = np.clip(1 - travelled / (WAKE_LENGTHS * L), 0, 1)[:-1]
        for arm in geoms.kelvin_arms(stern, psi, travelled):
            geoms.polyline(scn, arm, z=2 * self.z_line, rgba=WAKE_RGBA, width=self.line_px, alpha=fade)

    def _moving_parts(self, scn: mujoco.MjvScene, t: float) -> None:
        """Propeller blades at their spin angle (hulls without a propeller joint)."""
        if self._spin is not None:
            geoms.propeller_blades(
                scn,
                self.model,
                self.data,
                self.propellers,
                float(np.interp(t, self.replay.log.t, self._spin)),
                BLADE_RGBA,
            )

    def _set_state(self, t: float) -> np.ndarray:
        extra = [(adr, float(np.interp(t, self.replay.log.t, values))) for adr, values in self._joints]
        return self.replay.set(self.data, self.model, t, extra_qpos=extra)

    # ------------------------------------------------------------ frames
    def render(self, t: float, *, camera: str = "chase", caption: bool = True) -> np.ndarray:
        """The frame at simulation time ``t`` [s]: (height, width, 3) uint8."""
        t = float(np.clip(t, self.replay.log.t[0], self.replay.t_end))
        state = self._set_state(t)
        self._set_camera(camera, t, state)
        if self.sea is not None:
            self._update_sea(t, camera)
        self.renderer.update_scene(self.data, self.camera)
        scn = self.renderer.scene
        self._moving_parts(scn, t)
        self._overlays(scn, t, state, camera)
        frame = self.renderer.render()
        if self.stern is not None:
            self.stern.update(self.data, self.hull_body)
            self._moving_parts(self.stern.scene, t)
            inset = self.stern.render()
            m = max(4, self.height // 80)
            frame[m : m + inset.shape[0], -m - inset.shape[1] : -m] = inset
        if caption:
            frame = self.caption.draw(frame, self.caption_values(t, state))
        return frame

    def _update_sea(self, t: float, camera: str) -> None:
        """Move the sea patch under ``camera``'s view, fill it at ``t`` and upload it to the GL context."""
        if camera == "top":
            fovy = math.radians(self.model.vis.global_.fovy)
            view = self.camera.distance * math.tan(fovy / 2)  # half height of the view [m]
            half = math.hypot(view, view * self.width / self.height) / (1.0 - sea.TAPER)
        else:
            half = self.sea.chase_half
        self.sea.place(np.asarray(self.camera.lookat[:2]), half)
        self.sea.fill(t)
        mujoco.mj_kinematics(self.model, self.data)  # the patch's body moved
        self.renderer._gl_context.make_current()  # the stern inset has a context of its own
        self.sea.upload(self.renderer._mjr_context)

    def caption_values(self, t: float, state: np.ndarray) -> dict[str, float]:
        """Time [s], speed [m/s], heading [rad], cross-track error [m] and rudder angle [rad] at ``t``."""
        r = self.replay
        values = {"t": t}
        names = r.log.state_names
        if "u" in names and "v" in names:
            values["speed"] = math.hypot(state[names.index("u")], state[names.index("v")])
        if "psi" in names:
            values["heading"] = float(state[names.index("psi")])
        if self.path is not None:
            values["cross_track"] = float(signed_distance_to_path(state[None, :2], self.path)[0])
        if self._rudder_column is not None:
            values["rudder"] = float(state[names.index(self._rudder_column)])
        return values

    def segmentation(self, t: float, *, camera: str = "top") -> np.ndarray:
        """Boolean mask (height, width) of the pixels showing the vessel at ``t`` (no overlays)."""
        state = self._set_state(float(t))
        self._set_camera(camera, float(t), state)
        self.renderer.update_scene(self.data, self.camera)
        self.renderer.enable_segmentation_rendering()
        try:
            seg = self.renderer.render()
        finally:
            self.renderer.disable_segmentation_rendering()
        return (seg[..., 1] == mujoco.mjtObj.mjOBJ_GEOM) & np.isin(seg[..., 0], self.vessel_geoms)

    def close(self) -> None:
        self.renderer.close()
        if self.stern is not None:
            self.stern.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
