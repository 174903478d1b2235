"""TRC marker files (Motion Analysis / OpenSim), tab separated.

Line 1 ``PathFileType 4 (X/Y/Z) <name>``; line 2 the keys (DataRate CameraRate NumFrames NumMarkers
Units ...) and line 3 their values; line 4 ``Frame# Time Name1 _ _ Name2 ...``; line 5 ``X1 Y1 Z1
...``; then (after optional blank lines) one row per frame: frame number, time in seconds and X Y Z
of every marker.  Coordinates are in the header's Units (mm, cm or m) and are returned in metres; an
empty cell triple is a marker that was not seen (NaN)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import LabDataError
from .records import MarkerData, write_atomically

METRES_PER_UNIT = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
_HEADER_LINES = 5


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.rstrip("\r\n").split("\t")]


def read_trc(path: str | Path) -> MarkerData:
    """Read a TRC file into :class:`MarkerData` (metres, NaN for missing markers)."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise LabDataError(path, None, f"cannot read: {exc}") from None
    if len(lines) < _HEADER_LINES or not lines[0].startswith("PathFileType"):
        raise LabDataError(path, "PathFileType", "not a TRC file (no PathFileType header)", line=1)
    keys = [k for k in _cells(lines[1]) if k]
    values = _cells(lines[2])
    if len(values) < len(keys):
        raise LabDataError(path, keys[len(values)], f"{len(keys)} header keys on line 2 but "
                           f"{len(values)} values", line=3)
    header = dict(zip(keys, values))
    rate = _header_number(path, header, "DataRate", float)
    n_frames = _header_number(path, header, "NumFrames", int)
    n_markers = _header_number(path, header, "NumMarkers", int)
    units = header.get("Units", "")
    if units.lower() not in METRES_PER_UNIT:
        raise LabDataError(path, "Units", f"units {units!r} not known (use mm, cm or m)", line=3)
    scale = METRES_PER_UNIT[units.lower()]

    names = tuple(c for c in _cells(lines[3])[2:] if c)
    if len(names) != n_markers:
        raise LabDataError(path, "NumMarkers", f"NumMarkers is {n_markers} (line 3) but line 4 "
                           f"names {len(names)} markers", line=4)
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise LabDataError(path, duplicates[0], "marker named twice", line=4)

    width = 2 + 3 * n_markers
    rows = []
    for number, line in enumerate(lines[_HEADER_LINES:], start=_HEADER_LINES + 1):
        if not line.strip():
            continue
        cells = _cells(line)
        while len(cells) > width and not cells[-1]:
            cells.pop()  # trailing tabs
        if len(cells) != width:
            raise LabDataError(path, "columns", f"{len(cells)} columns, expected {width} (frame, "
                               f"time and 3 per marker)", line=number)
        rows.append((number, _row(path, number, cells, names)))
    if len(rows) != n_frames:
        span = f" (lines {rows[0][0]}-{rows[-1][0]})" if rows else ""
        raise LabDataError(path, "NumFrames", f"NumFrames is {n_frames} (line 3) but the file has "
                           f"{len(rows)} data rows{span}", line=3)
    data = np.array([r for _, r in rows], dtype=float).reshape(len(rows), width - 1)
    return MarkerData(rate_hz=rate, time_s=data[:, 0], names=names,
                      positions_m=data[:, 1:].reshape(len(rows), n_markers, 3) * scale)


def _header_number(path: Path, header: dict, key: str, kind):
    if key not in header:
        raise LabDataError(path, key, "missing from the header", line=2)
    try:
        value = kind(header[key])
    except ValueError:
        raise LabDataError(path, key, f"{header[key]!r} is not a number", line=3) from None
    if value <= 0 and key != "NumFrames":
        raise LabDataError(path, key, f"must be positive, got {value}", line=3)
    return value


def _row(path: Path, number: int, cells: list[str], names: tuple[str, ...]) -> list[float]:
    """Time and coordinates of one data row; empty coordinate triples become NaN."""
    try:
        out = [float(cells[1])]
    except ValueError:
        raise LabDataError(path, "Time", f"{cells[1]!r} is not a number", line=number) from None
    for j, name in enumerate(names):
        triple = cells[2 + 3 * j: 5 + 3 * j]
        if not any(triple):
            out.extend((np.nan,) * 3)
            continue
        for k, cell in enumerate(triple):
            try:
                out.append(float(cell))
            except ValueError:
                what = f"{cell!r} is not a number" if cell else "empty, the other coordinates not"
                raise LabDataError(path, f"{name} {'XYZ'[k]}{j + 1}",
                                   f"{what} (column {3 + 3 * j + k})", line=number) from None
    return out


def write_trc(path: str | Path, markers: MarkerData, units: str = "mm") -> Path:
    """Write ``markers`` as a TRC file in ``units`` (mm, cm or m); NaN markers are left empty."""
    path = Path(path)
    if units not in METRES_PER_UNIT:
        raise LabDataError(path, "Units", f"units {units!r} not known (use mm, cm or m)")
    n, m = len(markers.time_s), len(markers.names)
    rate = f"{markers.rate_hz:g}"
    lines = [
        f"PathFileType\t4\t(X/Y/Z)\t{path.name}",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
        "\tOrigNumFrames",
        f"{rate}\t{rate}\t{n}\t{m}\t{units}\t{rate}\t1\t{n}",
        "\t".join(["Frame#", "Time"] + [f"{name}\t\t" for name in markers.names]),
        "\t\t" + "\t".join(f"X{j}\tY{j}\tZ{j}" for j in range(1, m + 1)),
        "",
    ]
    coordinates = markers.positions_m / METRES_PER_UNIT[units]
    for i in range(n):
        cells = [str(i + 1), repr(float(markers.time_s[i]))]
        cells += ["" if np.isnan(v) else repr(float(v)) for v in coordinates[i].ravel()]
        lines.append("\t".join(cells))
    text = "\n".join(lines) + "\n"
    return write_atomically(path, lambda temporary: temporary.write_text(text))
