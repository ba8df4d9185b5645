"""The caption strip under each frame: time, speed, heading, cross-track error, rudder angle."""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw, ImageFont

#: (key, label, format) of each caption field; values arrive in SI units and radians.
FIELDS = (
    ("t", "t", lambda v: f"{v:7.1f} s"),
    ("speed", "speed", lambda v: f"{v:.3f} m/s" if abs(v) < 10 else f"{v:.1f} m/s"),
    ("heading", "heading", lambda v: f"{math.degrees(v) % 360:5.1f}\u00b0"),
    ("cross_track", "cross-track", lambda v: f"{round(v, 3) + 0.0:+.3f} m" if abs(v) < 10 else f"{v:+.1f} m"),
    ("rudder", "rudder", lambda v: f"{math.degrees(v):+5.1f}\u00b0"),
)


class Caption:
    """Draws a translucent strip with the run's figures along the bottom of a frame.

    Parameters
    ----------
    width, height : frame size [px]; the strip is ~6 % of the height.
    title : text at the left of the strip (e.g. the scenario name).
    fields : keys of :data:`FIELDS` to show (None: all that a frame provides).
    """

    def __init__(self, width: int, height: int, *, title: str = "", fields: tuple[str, ...] | None = None):
        self.width, self.height, self.title, self.fields = width, height, title, fields
        self.strip = max(12, round(height * 0.065))
        self.font = None  # sized on the first frame, so that its text fits the width
        self.top = height - self.strip

    def _fit(self, text: str):
        """The largest font up to 55 % of the strip whose rendering of ``text`` (and 3 spare digits) fits."""
        room = self.width - 2 * max(4, self.strip // 3)
        size = max(7, round(self.strip * 0.55))
        font = ImageFont.load_default(size=size)
        while size > 7 and font.getlength(text + "000") > room:
            size -= 1
            font = ImageFont.load_default(size=size)
        return font

    def text(self, values: dict[str, float]) -> str:
        parts = [
            f"{label} {fmt(values[key])}"
            for key, label, fmt in FIELDS
            if key in values and (self.fields is None or key in self.fields)
        ]
        return "  ".join(([self.title] if self.title else []) + parts)

    def draw(self, frame: np.ndarray, values: dict[str, float]) -> np.ndarray:
        """``frame`` (height, width, 3) uint8 with the strip drawn in; returns a new array."""
        text = self.text(values)
        if self.font is None:
            self.font = self._fit(text)
        out = frame.copy()
        band = out[self.top :].astype(np.uint16)
        out[self.top :] = (band * 2 // 5).astype(np.uint8)  # darken to 40 %
        image = Image.fromarray(out[self.top :])
        ImageDraw.Draw(image).text(
            (max(4, self.strip // 3), self.strip // 2), text, font=self.font, fill=(255, 255, 255), anchor="lm"
        )
        out[self.top :] = np.asarray(image)
        return out
