"""Force plates to :class:`PlateRecord`: from OpenSim GRF motion tables and from C3D type-2 plates.

Every record holds the force the ground exerts ON THE FOOT (N), the centre of pressure (m) and the
free moment about it (N·m), in the lab frame.

OpenSim GRF tables (.mot) already hold that: per plate the nine columns ``<prefix>force_vx/vy/vz``
(N), ``<prefix>force_px/py/pz`` (m) and ``<prefix>torque_x/y/z`` (N·m, about the point); they are
taken as they are.

C3D type-2 plates record six analog channels Fx Fy Fz Mx My Mz: the force the foot exerts ON THE
PLATE and its moment about the plate's origin, in the plate frame.  The plate axes come from
FORCE_PLATFORM:CORNERS (lab frame, POINT:UNITS), numbered by quadrant of the plate's x-y plane:
corner 1 (+x,+y), 2 (-x,+y), 3 (-x,-y), 4 (+x,-y); so x points from corner 2 to corner 1, y from
corner 3 to corner 2 and z = x × y (usually down into the floor).  FORCE_PLATFORM:ORIGIN is the
vector from the plate origin to the centre of the working surface, in the plate frame (z negative
when the origin lies below the surface).  With moments moved to the surface centre, the COP in the
plate frame is (-My/Fz, Mx/Fz) where |Fz| exceeds a threshold (NaN elsewhere), the free moment
Tz = Mz - x Fy + y Fx; the results are rotated into the lab frame and the force and free moment are
negated (plate → foot)."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .errors import LabDataError
from .records import ForcePlateData, PlateRecord

MOT_SUFFIXES = ("force_vx", "force_vy", "force_vz", "force_px", "force_py", "force_pz",
                "torque_x", "torque_y", "torque_z")
C3D_CHANNELS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
METRES_PER_UNIT = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
NEWTON_METRES_PER_MOMENT_UNIT = {"nmm": 1e-3, "nm": 1.0}
#: Vertical force (N) below which a C3D plate's centre of pressure is undefined (NaN): above a
#: plate's noise floor (a COP computed from noise puts noise forces anywhere on the plate).  Winter's
#: method leaves the force out there (lab/trial.py), at most this force times the lever arm.
MIN_FZ_N = 10.0


def uniform_rate(time_s: np.ndarray, *, file: str | Path | None, field: str = "time") -> float:
    """The sampling rate of ``time_s`` (Hz) from its mean step; refuses fewer than two samples and
    steps that differ from the median step by more than 10 % (which tolerates times printed with
    few decimals)."""
    time_s = np.asarray(time_s, dtype=float)
    if len(time_s) < 2:
        raise LabDataError(file, field, f"{len(time_s)} samples: no time step")
    steps = np.diff(time_s)
    typical = np.median(steps)
    if not typical > 0:
        raise LabDataError(file, field, "time does not increase")
    bad = np.flatnonzero(~(np.abs(steps - typical) <= 0.1 * typical))
    if len(bad):
        i = bad[0]
        raise LabDataError(file, field, f"time step from row {i + 1} ({time_s[i]:g} s) to row {i + 2} "
                           f"({time_s[i + 1]:g} s) is not the uniform step {typical:g} s")
    return (len(time_s) - 1) / (time_s[-1] - time_s[0])


def plates_from_mot(df: pd.DataFrame, *, file: str | Path | None = None,
                    prefixes: Sequence[str] | None = None) -> ForcePlateData:
    """The plates of an OpenSim GRF table (see :func:`gaitstudy.lab.sto.read_sto`).  Without
    ``prefixes``, every prefix that has any of the nine columns is a plate and must have all."""
    file = df.attrs.get("file") if file is None else file
    columns = [str(c) for c in df.columns]
    if prefixes is None:
        found = [c[: -len(s)] for c in columns for s in MOT_SUFFIXES if c.endswith(s)]
        prefixes = list(dict.fromkeys(found))
        if not prefixes:
            raise LabDataError(file, "force_vx", "no force plate columns (<prefix>force_vx, ...)")
    if "time" not in columns:
        raise LabDataError(file, "time", "no time column")
    time_s = df["time"].to_numpy(dtype=float)
    rate = uniform_rate(time_s, file=file)
    plates = []
    for prefix in prefixes:
        missing = [prefix + s for s in MOT_SUFFIXES if prefix + s not in columns]
        if missing:
            raise LabDataError(file, ", ".join(missing), f"plate {prefix!r} lacks these columns")
        values = df[[prefix + s for s in MOT_SUFFIXES]].to_numpy(dtype=float)
        plates.append(PlateRecord(name=prefix.rstrip("_") or "plate", force_n=values[:, 0:3],
                                  cop_m=values[:, 3:6], free_moment_nm=values[:, 6:9]))
    return ForcePlateData(rate_hz=rate, time_s=time_s, plates=tuple(plates))


def plates_to_mot(plates: ForcePlateData) -> pd.DataFrame:
    """The OpenSim GRF table of ``plates`` (inverse of :func:`plates_from_mot`): plate ``name`` has the
    columns ``name_force_vx`` ... ``name_torque_z``; write it with ``sto.write_sto``."""
    table = {"time": plates.time_s}
    for plate in plates.plates:
        values = np.column_stack([plate.force_n, plate.cop_m, plate.free_moment_nm])
        table.update({f"{plate.name}_{suffix}": values[:, k] for k, suffix in enumerate(MOT_SUFFIXES)})
    return pd.DataFrame(table)


def plate_axes(corners_m: np.ndarray) -> np.ndarray:
    """The rotation from plate to lab frame (columns: plate x, y, z in the lab) from the (4, 3)
    corners, numbered by quadrant as in the C3D standard."""
    x = corners_m[0] - corners_m[1]
    y = corners_m[1] - corners_m[2]
    z = np.cross(x, y)
    if np.linalg.norm(x) == 0 or np.linalg.norm(z) == 0:
        raise ValueError("degenerate corners")
    x = x / np.linalg.norm(x)
    z = z / np.linalg.norm(z)
    return np.column_stack([x, np.cross(z, x), z])


def _value(parameters: Mapping, group: str, name: str, file) -> np.ndarray | list:
    try:
        return parameters[group][name]["value"]
    except KeyError:
        raise LabDataError(file, f"{group}:{name}", "parameter missing") from None


def plates_from_c3d(parameters: Mapping, analogs: np.ndarray, *, start_s: float = 0.0,
                    file: str | Path | None = None, min_fz_n: float = MIN_FZ_N) -> ForcePlateData | None:
    """The type-2 plates of a C3D file at ANALOG:RATE, or None when FORCE_PLATFORM:USED is 0 or
    absent.

    ``parameters`` is the group → name → {"value": ...} mapping ezc3d returns; ``analogs``
    (channels, samples) are the analog values with ANALOG:OFFSET, SCALE and GEN_SCALE already
    applied (ezc3d does that on reading); the first sample is at ``start_s``.  The COP is NaN
    where |Fz| <= ``min_fz_n``."""
    if "FORCE_PLATFORM" not in parameters or "USED" not in parameters["FORCE_PLATFORM"]:
        return None
    n_plates = int(np.ravel(_value(parameters, "FORCE_PLATFORM", "USED", file))[0])
    if n_plates == 0:
        return None
    types = np.ravel(_value(parameters, "FORCE_PLATFORM", "TYPE", file))
    channels = np.asarray(_value(parameters, "FORCE_PLATFORM", "CHANNEL", file))
    corners = np.asarray(_value(parameters, "FORCE_PLATFORM", "CORNERS", file), dtype=float)
    origins = np.asarray(_value(parameters, "FORCE_PLATFORM", "ORIGIN", file), dtype=float)
    for name, arr, shape in (("TYPE", types, (n_plates,)), ("CHANNEL", channels, (6, n_plates)),
                             ("CORNERS", corners, (3, 4, n_plates)), ("ORIGIN", origins, (3, n_plates))):
        if arr.shape[:-1] != shape[:-1] or arr.shape[-1] < n_plates:
            raise LabDataError(file, f"FORCE_PLATFORM:{name}", f"shape {arr.shape}, expected {shape} "
                               f"for {n_plates} plates")
    point_units = list(_value(parameters, "POINT", "UNITS", file))
    unit = point_units[0].strip().lower() if point_units else ""
    if unit not in METRES_PER_UNIT:
        raise LabDataError(file, "POINT:UNITS", f"units {unit!r} not known (use mm, cm or m)")
    labels = [str(s).strip() for s in _value(parameters, "ANALOG", "LABELS", file)]
    units = [str(s).strip() for s in _value(parameters, "ANALOG", "UNITS", file)]

    plates = []
    for k in range(n_plates):
        if int(types[k]) != 2:
            raise LabDataError(file, "FORCE_PLATFORM:TYPE", f"plate {k + 1} is type {int(types[k])}; "
                               "only type 2 (Fx Fy Fz Mx My Mz) is supported")
        signals = []
        for j, number in enumerate(channels[:, k]):
            index = int(number) - 1
            if not 0 <= index < analogs.shape[0]:
                raise LabDataError(file, "FORCE_PLATFORM:CHANNEL", f"plate {k + 1} {C3D_CHANNELS[j]} "
                                   f"uses analog channel {int(number)}; the file has {analogs.shape[0]}")
            signals.append(analogs[index] * _channel_scale(file, labels, units, index, j >= 3))
        try:
            rotation = plate_axes(corners[:, :, k].T * METRES_PER_UNIT[unit])
        except ValueError:
            raise LabDataError(file, "FORCE_PLATFORM:CORNERS", f"plate {k + 1}: corners do not span "
                               "a plane") from None
        centre = corners[:, :, k].mean(axis=1) * METRES_PER_UNIT[unit]
        plates.append(_plate_record(f"plate{k + 1}", np.array(signals).T, rotation, centre,
                                    origins[:, k] * METRES_PER_UNIT[unit], min_fz_n))
    rate = float(np.ravel(_value(parameters, "ANALOG", "RATE", file))[0])
    if not rate > 0:
        raise LabDataError(file, "ANALOG:RATE", f"must be positive, got {rate}")
    time_s = start_s + np.arange(analogs.shape[1]) / rate
    return ForcePlateData(rate_hz=rate, time_s=time_s, plates=tuple(plates))


def _channel_scale(file, labels: list[str], units: list[str], index: int, moment: bool) -> float:
    """Factor from the channel's ANALOG:UNITS to N (forces) or N·m (moments)."""
    label = labels[index] if index < len(labels) else f"analog channel {index + 1}"
    unit = units[index] if index < len(units) else ""
    key = unit.lower().replace(".", "").replace("*", "").replace("·", "").replace(" ", "")
    if moment and key in NEWTON_METRES_PER_MOMENT_UNIT:
        return NEWTON_METRES_PER_MOMENT_UNIT[key]
    if not moment and key == "n":
        return 1.0
    expected = "Nmm or Nm" if moment else "N"
    raise LabDataError(file, label, f"analog units {unit!r} not known for a "
                       f"{'moment' if moment else 'force'} channel (use {expected})")


def _plate_record(name: str, wrench: np.ndarray, rotation: np.ndarray, centre_m: np.ndarray,
                  origin_m: np.ndarray, min_fz_n: float) -> PlateRecord:
    """A record from (n, 6) plate-frame channels (N, N·m about the plate origin)."""
    force = wrench[:, :3]
    moment = wrench[:, 3:] - np.cross(origin_m, force)  # about the surface centre
    fz = force[:, 2]
    loaded = np.abs(fz) > min_fz_n
    safe_fz = np.where(loaded, fz, np.nan)
    x = -moment[:, 1] / safe_fz
    y = moment[:, 0] / safe_fz
    tz = moment[:, 2] - x * force[:, 1] + y * force[:, 0]
    cop_plate = np.column_stack([x, y, np.zeros_like(x)])
    free_plate = np.column_stack([np.zeros_like(tz), np.zeros_like(tz), tz])
    return PlateRecord(name=name, force_n=-force @ rotation.T, cop_m=centre_m + cop_plate @ rotation.T,
                       free_moment_nm=-free_plate @ rotation.T)


def type2_channels(plate: PlateRecord, *, file: str | Path | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
    """The inverse of the C3D reading above, for writing: a virtual type-2 plate carrying
    ``plate``.  Returns the (4, 3) corners in the lab frame (m) and the (n, 6) channels Fx Fy Fz
    (N, force on the plate) and Mx My Mz (N·m about the plate origin, which is put at the centre
    of the surface: ORIGIN = 0).

    The plate's normal is the lab axis along which the force is largest, its z pointing against
    the force on the foot; x is the next lab axis.  The COP must lie in one plane normal to that
    axis; the plate covers it with a margin.  Only the normal component of the free moment is kept;
    samples without a COP are written with the moment at the surface centre and no free moment."""
    force = np.nan_to_num(plate.force_n)
    axis = int(np.argmax(np.abs(force).sum(axis=0))) if force.any() else 2
    up = 1.0 if force[:, axis].sum() >= 0 else -1.0
    z = -up * np.eye(3)[axis]
    x = np.eye(3)[(axis + 1) % 3]
    rotation = np.column_stack([x, np.cross(z, x), z])

    seen = np.all(np.isfinite(plate.cop_m), axis=1)
    cop = plate.cop_m[seen]
    centre = (cop.min(axis=0) + cop.max(axis=0)) / 2 if len(cop) else np.zeros(3)
    if len(cop) and np.ptp(cop[:, axis]) > 1e-6:
        raise LabDataError(file, plate.name, f"the centre of pressure moves along lab axis {axis} "
                           f"by {np.ptp(cop[:, axis]):.3g} m; a plate surface is a plane")
    half = np.maximum((np.ptp(cop, axis=0) if len(cop) else np.zeros(3)) / 2 + 0.05, 0.2)
    hx, hy = half[(axis + 1) % 3], half[(axis + 2) % 3]
    corners = np.array([centre + sx * hx * rotation[:, 0] + sy * hy * rotation[:, 1]
                        for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))])

    on_plate = -force @ rotation
    arm = np.where(seen[:, None], plate.cop_m - centre, 0.0) @ rotation
    arm[:, 2] = 0.0  # on the surface
    free = np.where(seen, np.nan_to_num(-plate.free_moment_nm @ rotation)[:, 2], 0.0)
    moment = np.cross(arm, on_plate) + np.column_stack([np.zeros_like(free), np.zeros_like(free), free])
    return corners, np.hstack([on_plate, moment])
