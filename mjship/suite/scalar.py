"""Plain-float versions of what the suite's tasks compute every step on scalars.

``dm_control.utils.rewards.tolerance`` and :class:`mjship.core.references.Reference`
work on numpy arrays; on one scalar their array machinery costs tens of
microseconds a call.  These give the same values (to the last bit or two:
``math.exp`` against ``numpy.exp``; ``tests/suite/test_suite_scalar.py``).
"""

from __future__ import annotations

import math


def tolerance(
    x: float, *, bounds=(0.0, 0.0), margin: float = 0.0, sigmoid: str = "gaussian", value_at_margin: float = 0.1
) -> float:
    """``dm_control.utils.rewards.tolerance`` for one float and the gaussian or quadratic sigmoid."""
    lower, upper = bounds
    if lower <= x <= upper:
        return 1.0
    if margin == 0:
        return 0.0
    d = (lower - x if x < lower else x - upper) / margin
    if sigmoid == "gaussian":
        scale = math.sqrt(-2 * math.log(value_at_margin))
        return math.exp(-0.5 * (d * scale) ** 2)
    if sigmoid == "quadratic":
        scaled = d * math.sqrt(1 - value_at_margin)
        return 1 - scaled**2 if abs(scaled) < 1 else 0.0
    raise ValueError(f"sigmoid {sigmoid!r} has no scalar version here (gaussian, quadratic)")


def reference_point(reference, t: float, order: int = 0) -> tuple[float, float]:
    """``reference.position / velocity / acceleration (t)`` (``order`` 0 / 1 / 2) as two floats."""
    x, y = reference._derivatives(float(t), order)
    return float(x), float(y)
