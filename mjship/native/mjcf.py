"""Attach a native hull plugin to a body of a scene (the XML route; MjSpec's plugin attributes are
not usable from Python in MuJoCo 4.0.1: setting a body's plugin config crashes)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping
from pathlib import Path

import mujoco


def model_with_plugin(
    scene: str | Path | mujoco.MjSpec,
    *,
    body: str,
    plugin: str,
    config: Mapping[str, str] | Callable[[mujoco.MjModel, int], Mapping[str, str]],
    exact_inertial: bool = True,
) -> mujoco.MjModel:
    """Compile ``scene`` (an MJCF file or an MjSpec) with ``plugin`` on ``body``, configured by ``config``.

    ``config`` is the config itself or ``config(compiled, body_id)``, formed from the scene compiled
    without the plugin (a config that depends on the body's rigid body: ``mjship.hull``'s added mass).

    The native library must be loaded (:func:`mjship.native.available`).  The MJCF is
    flattened by MuJoCo (includes resolved), the plugin declared in ``<extension>`` and
    instantiated as the body's first child.  MuJoCo writes numbers to 6 significant digits,
    which would round an inertia given as ``fullinertia`` (the Otter's, 1e-5 kg m^2 off): the
    body's inertial is rewritten from the scene's compiled model at full precision, so the
    hull's rigid body (and the load the plugin makes up, ``Vessel.wrench``) is the scene's.
    ``exact_inertial=False`` leaves the flattened inertial as MuJoCo wrote it (the CyberShip's and
    the container ship's hulls, whose compiled models predate the rewrite).
    """
    spec = scene if isinstance(scene, mujoco.MjSpec) else mujoco.MjSpec.from_file(str(scene))
    root = ET.fromstring(spec.to_xml())
    hull = next((b for b in root.iter("body") if b.get("name") == body), None)
    if hull is None:
        raise ValueError(f"scene {scene} has no body {body!r}")
    inertial = hull.find("inertial")
    compiled = None
    if (inertial is not None and exact_inertial) or callable(config):
        compiled = spec.copy().compile() if hasattr(spec, "copy") else spec.compile()
    if callable(config):
        assert compiled is not None
        config = config(compiled, mujoco.mj_name2id(compiled, mujoco.mjtObj.mjOBJ_BODY, body))
    if inertial is not None and exact_inertial:
        assert compiled is not None
        b = mujoco.mj_name2id(compiled, mujoco.mjtObj.mjOBJ_BODY, body)
        inertial.attrib.clear()
        for key, values in (
            ("pos", compiled.body_ipos[b]),
            ("quat", compiled.body_iquat[b]),
            ("mass", [compiled.body_mass[b]]),
            ("diaginertia", compiled.body_inertia[b]),
        ):
            inertial.set(key, " ".join(repr(float(v)) for v in values))
    extension = root.find("extension")
    if extension is None:
        extension = ET.Element("extension")
        root.insert(0, extension)
    if not any(p.get("plugin") == plugin for p in extension.iter("plugin")):
        ET.SubElement(extension, "plugin", plugin=plugin)
    element = ET.Element("plugin", plugin=plugin)
    for key, value in config.items():
        ET.SubElement(element, "config", key=key, value=value)
    hull.insert(0, element)
    return mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
