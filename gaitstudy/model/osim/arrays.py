"""Per-entry parameter arrays of the 3D model's parameter dataclasses (muscles, passive joints)."""

from __future__ import annotations

import numpy as np


def per_entry(kind: str, name: str, value, n: int) -> np.ndarray:
    """``value`` as a read-only float array of n entries (a single value is repeated); ValueError,
    naming ``kind`` and ``name``, for another size or a value that is not finite."""
    array = np.array(value, dtype=float).reshape(-1)
    if array.size == 1 and n != 1:
        array = np.full(n, array[0])
    if array.size != n:
        raise ValueError(f"{kind} parameter {name!r} needs {n} values, got {array.size}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{kind} parameter {name!r} must be finite")
    array.setflags(write=False)
    return array
