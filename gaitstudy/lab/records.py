"""The records the lab-data readers return: frozen dataclasses of numpy arrays in SI units.

Positions in metres, forces in newtons, moments in newton-metres, time in seconds, all in the lab
frame of the file they came from (no axis swapping happens on reading).  Also the atomic file
replacement every writer uses."""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from .errors import LabDataError


def _array(value, shape: tuple, field: str) -> np.ndarray:
    """``value`` as a float array, checked against ``shape`` (None = any length)."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim != len(shape) or any(s is not None and a != s for a, s in zip(arr.shape, shape)):
        raise LabDataError(None, field, f"expected shape {shape}, got {arr.shape}")
    return arr


@dataclass(frozen=True, eq=False)
class MarkerData:
    """Marker trajectories: ``positions_m[i, j]`` is marker ``names[j]`` at ``time_s[i]``, in metres,
    NaN where the marker was not seen.  ``rate_hz`` is the capture rate."""

    rate_hz: float
    time_s: np.ndarray
    names: tuple[str, ...]
    positions_m: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "time_s", _array(self.time_s, (None,), "time_s"))
        n = len(self.time_s)
        object.__setattr__(self, "positions_m",
                           _array(self.positions_m, (n, len(self.names), 3), "positions_m"))

    def marker(self, name: str, *, file: str | Path | None = None) -> np.ndarray:
        """The (n, 3) trajectory of marker ``name`` in metres."""
        if name not in self.names:
            raise LabDataError(file, name, "no such marker; the file has "
                               + (", ".join(self.names) or "no markers"))
        return self.positions_m[:, self.names.index(name)]


@dataclass(frozen=True, eq=False)
class PlateRecord:
    """One force plate: ``force_n`` (n, 3) is the force the ground exerts on the foot in N,
    ``cop_m`` (n, 3) the centre of pressure in m (NaN while unloaded) and ``free_moment_nm`` (n, 3)
    the free moment about the centre of pressure in N·m, all in the lab frame."""

    name: str
    force_n: np.ndarray
    cop_m: np.ndarray
    free_moment_nm: np.ndarray

    def __post_init__(self):
        force = _array(self.force_n, (None, 3), "force_n")
        object.__setattr__(self, "force_n", force)
        object.__setattr__(self, "cop_m", _array(self.cop_m, force.shape, "cop_m"))
        object.__setattr__(self, "free_moment_nm",
                           _array(self.free_moment_nm, force.shape, "free_moment_nm"))


@dataclass(frozen=True, eq=False)
class ForcePlateData:
    """All force plates of a trial, sampled at ``rate_hz`` at times ``time_s`` (seconds)."""

    rate_hz: float
    time_s: np.ndarray
    plates: tuple[PlateRecord, ...]

    def __post_init__(self):
        time = _array(self.time_s, (None,), "time_s")
        object.__setattr__(self, "time_s", time)
        object.__setattr__(self, "plates", tuple(self.plates))
        for plate in self.plates:
            if len(plate.force_n) != len(time):
                raise LabDataError(None, plate.name, f"{len(plate.force_n)} samples but "
                                   f"{len(time)} times")


@dataclass(frozen=True, eq=False)
class GasExchange:
    """Breath-by-breath or averaged gas exchange: ``vo2_ml_per_min_per_kg`` (mL O2 per minute per kg
    body mass) and the respiratory exchange ratio ``rer`` (VCO2/VO2) at ``time_s`` (seconds), read
    from ``file``."""

    time_s: np.ndarray
    vo2_ml_per_min_per_kg: np.ndarray
    rer: np.ndarray
    file: str

    def __post_init__(self):
        time = _array(self.time_s, (None,), "time_s")
        object.__setattr__(self, "time_s", time)
        for field in ("vo2_ml_per_min_per_kg", "rer"):
            object.__setattr__(self, field, _array(getattr(self, field), time.shape, field))


def write_atomically(path: str | Path, write: Callable[[Path], None], *, suffix: str = "") -> Path:
    """Call ``write(temporary)`` for a temporary file (name ending in ``suffix``) in ``path``'s
    folder, then rename it onto ``path``: a reader sees the old file or the complete new one."""
    path = Path(path)
    handle, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp" + suffix, dir=path.parent)
    os.close(handle)
    temporary = Path(name)
    try:
        write(temporary)
        os.chmod(temporary, 0o644)  # mkstemp makes it private
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    return path
