"""The one JSON writer of mjship: strict JSON that every parser reads.

* ``NaN`` and ``+-Infinity`` (not JSON) become ``null``;
* numpy scalars and arrays become numbers, booleans and lists (``numpy.bool_``
  -> ``true``/``false``, never ``1.0``);
* tuples become lists, paths and other objects their ``str``.

``json.dumps(..., allow_nan=False)`` then guarantees the output is valid.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np


def plain(value: Any) -> Any:
    """``value`` as plain JSON types (see the module docstring)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()] if value.ndim else plain(value.item())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "item"):
        return plain(value.item())
    return str(value)


def dumps(data: Any) -> str:
    return json.dumps(plain(data), indent=2, sort_keys=True, allow_nan=False)


def write_json(data: Any, path: str | Path) -> None:
    """Write ``data`` as strict, indented, key-sorted JSON to ``path``."""
    text = dumps(data)
    with open(path, "w") as fh:
        fh.write(text + "\n")
