"""Run a scenario in ``mjship view`` (a real passive viewer; DISPLAY must name an X server) and take three
screenshots at the end of the run: as drawn, with the path and track removed, with the ship made invisible.

``python viewer_screenshots.py SCENARIO DURATION OUT.npz`` (tests/cli/test_viewer.py runs it under Xvfb).
"""

import sys
import time

import numpy as np
from PIL import ImageGrab

import mjship.render.live as live
from mjship.scenario.scenario import load_scenario

name, duration, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
shots = {}


def _shot():
    return np.asarray(ImageGrab.grab(xdisplay=None).convert("RGB"), np.int16)


def grab(before=None):
    """The screen once the viewer's render thread has drawn the synced scene: first changed from ``before``
    (the previous screenshot; up to 30 s), then settled (two grabs 0.5 s apart agree).  llvmpipe on a
    loaded machine takes from 0.1 s to over a second a frame."""
    deadline = time.monotonic() + 30.0
    last = _shot()
    while before is not None and np.array_equal(last, before) and time.monotonic() < deadline:
        time.sleep(0.2)
        last = _shot()
    for _ in range(60):
        time.sleep(0.5)
        shot = _shot()
        if np.array_equal(shot, last):
            return shot
        last = shot
    raise SystemExit("the viewer's frame never settled")


original = live.LiveRun.__call__


def hook(self, done, total):
    original(self, done, total)
    if done != total:
        return
    shots["all"] = grab()
    with self.handle.lock():
        self._redraw = lambda: None
        self.handle.user_scn.ngeom = 0  # the path and the track gone
    self.handle.sync()
    shots["no_path"] = grab(shots["all"])
    model = self.handle.m
    body = self.plant.vessel.body
    subtree = [b for b in range(1, model.nbody) if model.body_rootid[b] == model.body_rootid[body]]
    with self.handle.lock():
        model.geom_rgba[np.isin(model.geom_bodyid, subtree), 3] = 0.0  # the ship gone
    self.handle.sync()
    shots["no_ship"] = grab(shots["no_path"])


live.LiveRun.__call__ = hook
scenario = load_scenario(name).with_changes("scenario", duration=duration)
live.view(scenario, speed=1000.0, close_at_end=True)
np.savez(out, **shots)
