"""C3D files through ezc3d: markers from the POINT data, type-2 force plates from the analogs.

Markers: POINT:LABELS, POINT:RATE and POINT:UNITS (mm, cm or m; returned in metres); a point with a
negative residual, or at exactly (0, 0, 0), was not seen and is NaN.  Frame times are
(first frame + i) / POINT:RATE with the header's first frame counted from 0.  Force plates are
returned at ANALOG:RATE (an integer multiple of the point rate) with the conventions of
:mod:`gaitstudy.lab.forceplates`.  The writer stores markers in mm, plates as type 2 with channels
Fx..Mz in N and N·mm about a plate origin at the centre of the surface (ORIGIN = 0)."""

from __future__ import annotations

import struct
from pathlib import Path

import ezc3d
import numpy as np

from .errors import LabDataError
from .forceplates import C3D_CHANNELS, METRES_PER_UNIT, plates_from_c3d, type2_channels
from .records import ForcePlateData, MarkerData, write_atomically


def read_c3d(path: str | Path) -> tuple[MarkerData, ForcePlateData | None]:
    """Markers (metres) and force plates (None when the file has none) of a C3D file."""
    path = Path(path)
    if not path.is_file():
        raise LabDataError(path, None, "no such file")
    try:
        c3d = ezc3d.c3d(str(path))
    except Exception as exc:  # ezc3d raises bare RuntimeErrors and IO errors from C++
        raise LabDataError(path, None, f"not a readable C3D file ({exc})") from None
    _check_complete(path, c3d)
    parameters = c3d["parameters"]
    point = parameters["POINT"]
    rate = float(np.ravel(point["RATE"]["value"])[0])
    if not rate > 0:
        raise LabDataError(path, "POINT:RATE", f"must be positive, got {rate}")
    units = [str(u).strip().lower() for u in point["UNITS"]["value"]]
    points = c3d["data"]["points"]
    n_markers, n_frames = points.shape[1], points.shape[2]
    if n_markers and (not units or units[0] not in METRES_PER_UNIT):
        raise LabDataError(path, "POINT:UNITS", f"units {units[0] if units else ''!r} not known "
                           "(use mm, cm or m)")
    labels = list(point["LABELS"]["value"])
    extra = 2
    while f"LABELS{extra}" in point:
        labels += list(point[f"LABELS{extra}"]["value"])
        extra += 1
    names = tuple(str(s).strip() for s in labels[:n_markers])
    if len(names) != n_markers:
        raise LabDataError(path, "POINT:LABELS", f"{len(names)} labels for {n_markers} points")

    xyz = np.transpose(points[:3], (2, 1, 0)) * (METRES_PER_UNIT[units[0]] if n_markers else 1.0)
    residuals = np.transpose(c3d["data"]["meta_points"]["residuals"][0], (1, 0))
    xyz[(residuals < 0) | np.all(xyz == 0, axis=2)] = np.nan
    start = c3d["header"]["points"]["first_frame"] / rate
    markers = MarkerData(rate_hz=rate, time_s=start + np.arange(n_frames) / rate, names=names,
                         positions_m=xyz)
    plates = plates_from_c3d(parameters, c3d["data"]["analogs"][0], start_s=start, file=path)
    if plates is not None and n_frames and not _is_multiple(plates.rate_hz, rate):
        raise LabDataError(path, "ANALOG:RATE", f"analog rate {plates.rate_hz:g} Hz is not an "
                           f"integer multiple of the point rate {rate:g} Hz")
    return markers, plates


def _check_complete(path: Path, c3d) -> None:
    """Refuse a file cut short: ezc3d silently returns the frames it could read, so compare them
    with the first and last frame numbers of the file's own header (words 4 and 5, in the byte
    order of the processor type stored in the parameter section: 86 = big-endian MIPS)."""
    with open(path, "rb") as stream:
        header = stream.read(512)
        stream.seek((header[0] - 1) * 512 + 3)
        processor = stream.read(1)
    order = ">" if processor == b"\x56" else "<"
    first, last = struct.unpack(order + "HH", header[6:10])
    frames = c3d["data"]["points"].shape[2]
    if frames < last - first + 1:
        raise LabDataError(path, "POINT:FRAMES", f"truncated: the header announces frames {first} to "
                           f"{last}, the file holds {frames}")


def _is_multiple(analog_rate: float, point_rate: float) -> bool:
    ratio = analog_rate / point_rate
    return round(ratio) >= 1 and abs(ratio - round(ratio)) < 1e-9


def write_c3d(path: str | Path, markers: MarkerData, plates: ForcePlateData | None, *,
              analog_rate_hz: float | None = None) -> Path:
    """Write ``markers`` and ``plates`` as a C3D file; ``analog_rate_hz`` (default: the plates'
    rate, else the marker rate) must equal the plates' rate and be an integer multiple of the
    marker rate, and the plates must span the marker frames."""
    path = Path(path)
    rate = float(markers.rate_hz)
    n_frames, n_markers = markers.positions_m.shape[:2]
    first = round(markers.time_s[0] * rate) if n_frames else 0
    grid = (first + np.arange(n_frames)) / rate
    if n_frames and np.max(np.abs(markers.time_s - grid)) > 0.1 / rate:
        raise LabDataError(path, "time", f"marker times are not the uniform {rate:g} Hz frames")
    analog_rate = float(analog_rate_hz or (plates.rate_hz if plates is not None else rate))
    if not _is_multiple(analog_rate, rate):
        raise LabDataError(path, "ANALOG:RATE", f"analog rate {analog_rate:g} Hz is not an integer "
                           f"multiple of the marker rate {rate:g} Hz")
    c3d = ezc3d.c3d()
    c3d["header"]["points"]["first_frame"] = first
    parameters = c3d["parameters"]
    parameters["POINT"]["RATE"]["value"] = np.array([rate])
    parameters["POINT"]["LABELS"]["value"] = list(markers.names)
    parameters["POINT"]["UNITS"]["value"] = ["mm"]
    missing = np.isnan(markers.positions_m).any(axis=2)
    points = np.ones((4, n_markers, n_frames))
    points[:3] = np.transpose(np.where(missing[..., None], 0.0, markers.positions_m) * 1e3, (2, 1, 0))
    c3d["data"]["points"] = points
    c3d["data"]["meta_points"] = {"residuals": np.where(missing.T, -1.0, 0.0)[None]}

    channels = np.zeros((0, n_frames * round(analog_rate / rate)))
    parameters["ANALOG"]["RATE"]["value"] = np.array([analog_rate])
    if plates is not None and plates.plates:
        channels = _plate_channels(path, plates, markers, analog_rate, parameters)
    c3d["data"]["analogs"] = channels[None]
    try:
        write_atomically(path, lambda temporary: c3d.write(str(temporary)), suffix=".c3d")
    except (RuntimeError, ValueError, TypeError) as exc:
        raise LabDataError(path, None, f"ezc3d could not write the file ({exc})") from None
    return path


def _plate_channels(path: Path, plates: ForcePlateData, markers: MarkerData, analog_rate: float,
                    parameters) -> np.ndarray:
    """Fill the ANALOG and FORCE_PLATFORM parameters; the (6 × plates, samples) channels."""
    if abs(plates.rate_hz - analog_rate) > 1e-9 * analog_rate:
        raise LabDataError(path, "ANALOG:RATE", f"plates are sampled at {plates.rate_hz:g} Hz, not "
                           f"at the requested {analog_rate:g} Hz (no resampling)")
    expected = len(markers.time_s) * round(analog_rate / markers.rate_hz)
    if len(plates.time_s) != expected or (
            expected and abs(plates.time_s[0] - markers.time_s[0]) > 0.5 / analog_rate):
        raise LabDataError(path, "time", f"plates have {len(plates.time_s)} samples from "
                           f"{plates.time_s[0] if len(plates.time_s) else float('nan'):g} s; the "
                           f"markers need {expected} from {markers.time_s[0]:g} s")
    n = len(plates.plates)
    corners, signals = zip(*(type2_channels(p, file=path) for p in plates.plates))
    analog = parameters["ANALOG"]
    analog["LABELS"]["value"] = [f"{c}{k + 1}" for k in range(n) for c in C3D_CHANNELS]
    analog["UNITS"]["value"] = ["N", "N", "N", "Nmm", "Nmm", "Nmm"] * n
    analog["SCALE"]["value"] = np.ones(6 * n)
    analog["OFFSET"]["value"] = np.zeros(6 * n, dtype=int)
    analog["DESCRIPTIONS"]["value"] = [""] * (6 * n)
    platform = parameters["FORCE_PLATFORM"]
    platform["USED"]["value"] = np.array([n])
    platform["TYPE"]["value"] = np.full(n, 2)
    platform["CHANNEL"]["value"] = np.arange(1, 6 * n + 1).reshape(n, 6).T
    platform["CORNERS"]["value"] = np.transpose(np.array(corners) * 1e3, (2, 1, 0))
    platform["ORIGIN"]["value"] = np.zeros((3, n))
    return np.vstack([(s * np.array([1, 1, 1, 1e3, 1e3, 1e3])).T for s in signals])
