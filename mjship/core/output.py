"""Run outputs: ``log.csv``, ``summary.json`` and figures, written all-or-nothing.

Everything goes into a temporary sibling folder first; only when every file is
complete is it renamed to the requested folder, so a failed run leaves no
half-written output behind.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mjship.core.simulate import Log


def log_columns(log: Log) -> tuple[list[str], np.ndarray]:
    """CSV header and rows: ``t, x, y, psi, u, v, r`` first, then references, commands, extras."""
    first = ["x", "y", "psi", "u", "v", "r"]
    extras = [n for n in log.state_names if n not in first]
    names = ["t"] + first + ["x_ref", "y_ref"]
    names += [f"{a}_cmd" for a in log.actuator_names] + list(log.actuator_names) + extras
    columns = [log.t] + [log.column(n) for n in first] + [log.reference[:, 0], log.reference[:, 1]]
    columns += list(log.command.T) + list(log.applied.T) + [log.column(n) for n in extras]
    return names, np.column_stack(columns)


def write_log_csv(log: Log, path: Path) -> None:
    names, rows = log_columns(log)
    np.savetxt(path, rows, delimiter=",", header=",".join(names), comments="", fmt="%.17g")


def read_log_csv(path: Path) -> dict[str, np.ndarray]:
    """Columns of a ``log.csv`` by name."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names or ()}


def atomic_directory(out: str | Path, *, force: bool = False, expected=()):
    """Yield a temporary folder that becomes ``out`` only if the block succeeds.

    The policy (refusing non-empty folders, ``--force``, the manifest, the lock, ``expected``
    names) lives in :func:`mjship.core.outdir.output_folder`.
    """
    from mjship.core.outdir import output_folder

    return output_folder(out, force=force, expected=expected)


def write_json(data: dict, path: Path) -> None:
    """Strict JSON (NaN/inf -> null): :func:`mjship.core.jsonout.write_json`."""
    from mjship.core.jsonout import write_json as _write_json

    _write_json(data, path)
