"""The MJCF carries the hydrodynamic parameters mjship applies, as <custom><numeric> fields."""

import dataclasses

import mujoco
import numpy as np
import pytest

from mjship.core.simulate import model_path
from mjship.vessels.container.params import ContainerParams
from mjship.vessels.cybership.params import PAPER_B


def _custom(scene: str) -> tuple[dict, dict]:
    model = mujoco.MjModel.from_xml_path(str(model_path(scene)))
    numeric = {model.numeric(i).name: np.array(model.numeric(i).data) for i in range(model.nnumeric)}
    adr, size = model.text_adr, model.text_size
    text = {
        mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_TEXT, i): bytes(
            model.text_data[adr[i] : adr[i] + size[i] - 1]
        ).decode()
        for i in range(model.ntext)
    }
    return numeric, text


def test_cybership_scene_carries_paper_b():
    numeric, text = _custom("cybership/scene.xml")
    assert text["mjship/parameter_set"] == PAPER_B.name
    expected = {f"mjship/{f}": getattr(PAPER_B, f) for f in PAPER_B.hydro_fields}
    assert set(numeric) == set(expected)
    for name, value in expected.items():
        assert numeric[name].shape == (1,) and numeric[name][0] == value, name  # exactly, not approximately


def test_container_scene_carries_son_nomoto():
    numeric, text = _custom("container/scene.xml")
    assert text["mjship/parameter_set"] == "son_nomoto_1982"
    params = ContainerParams()
    expected = {
        f"mjship/{f.name}": getattr(params, f.name)
        for f in dataclasses.fields(params)
        if isinstance(getattr(params, f.name), (int, float))
    }
    assert set(numeric) == set(expected)
    for name, value in expected.items():
        assert numeric[name][0] == value, name


@pytest.mark.parametrize("vessel", ["cybership", "container"])
def test_vessel_readme_and_preview_exist(vessel):
    folder = model_path(vessel)
    readme = (folder / "README.md").read_text()
    for heading in (
        "## Source",
        "## Licence",
        "## Frames and units",
        "## What scene.xml adds",
        "## Parameters in the MJCF",
    ):
        assert heading in readme, heading
    assert "(preview.png)" in readme and (folder / "preview.png").stat().st_size > 10_000
