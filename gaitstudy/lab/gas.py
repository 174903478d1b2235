"""Gas-exchange CSV files: one header row, one row per breath or averaging window.

Column names are matched case-insensitively and must state their units:
time ``time_s`` or ``time_min``; oxygen uptake ``vo2_ml_per_min_per_kg``, ``vo2_ml_per_min`` or
``vo2_l_per_min`` (the last two need the body mass); and either ``rer`` or ``vco2_<the VO2 unit>``
(RER = VCO2/VO2; when both are given they must agree to 1e-6).  Other columns are ignored, except
that a time, VO2 or VCO2 column without a known unit, or a quantity given twice, is refused.  Line
numbers in errors count file lines from 1 (the header)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from .errors import LabDataError
from .records import GasExchange

SECONDS_PER_TIME_UNIT = {"s": 1.0, "min": 60.0}
ML_PER_MIN_PER_VO2_UNIT = {"ml_per_min_per_kg": 1.0, "ml_per_min": 1.0, "l_per_min": 1000.0}
_QUANTITIES = ("time", "vo2", "vco2", "rer")


def read_gas_exchange(path: str | Path, *, mass_kg: float | None = None) -> GasExchange:
    """Read a gas-exchange CSV; VO2 is returned in mL/min/kg (``mass_kg`` divides absolute VO2)."""
    path = Path(path)
    try:
        with open(path, newline="") as stream:
            rows = list(csv.reader(stream))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise LabDataError(path, None, f"cannot read: {exc}") from None
    if not rows:
        raise LabDataError(path, "header", "empty file: a header row is required", line=1)
    columns = _columns(path, [c.strip() for c in rows[0]])
    data = [(number, row) for number, row in enumerate(rows[1:], start=2) if any(c.strip() for c in row)]
    values = {key: _numbers(path, data, index, name) for key, (index, name, _) in columns.items()}

    time_name, time_unit = columns["time"][1], columns["time"][2]
    time_s = values["time"] * SECONDS_PER_TIME_UNIT[time_unit]
    for k in np.flatnonzero(np.diff(time_s) <= 0):
        raise LabDataError(path, time_name, f"time {values['time'][k + 1]:g} does not increase "
                           f"(previous row {values['time'][k]:g})", line=data[k + 1][0])

    vo2_name, vo2_unit = columns["vo2"][1], columns["vo2"][2]
    vo2 = values["vo2"]
    for k in np.flatnonzero(vo2 < 0):
        raise LabDataError(path, vo2_name, f"negative VO2 {vo2[k]:g}", line=data[k][0])
    rer = _rer(path, columns, values, data)
    vo2 = vo2 * ML_PER_MIN_PER_VO2_UNIT[vo2_unit]
    if vo2_unit != "ml_per_min_per_kg":
        if mass_kg is None or not mass_kg > 0:
            raise LabDataError(path, vo2_name, f"VO2 per minute needs the body mass (mass_kg), got "
                               f"{mass_kg}")
        vo2 = vo2 / mass_kg
    return GasExchange(time_s=time_s, vo2_ml_per_min_per_kg=vo2, rer=rer, file=str(path))


def _columns(path: Path, header: list[str]) -> dict[str, tuple[int, str, str]]:
    """quantity → (column index, column name, unit) for time, vo2 and vco2 or rer."""
    found: dict[str, tuple[int, str, str]] = {}
    for index, name in enumerate(header):
        lower = name.lower()
        quantity = next((q for q in _QUANTITIES if lower == q or lower.startswith(q + "_")), None)
        if quantity is None:
            continue
        unit = lower[len(quantity) + 1:]
        units = {"time": SECONDS_PER_TIME_UNIT, "vo2": ML_PER_MIN_PER_VO2_UNIT,
                 "vco2": ML_PER_MIN_PER_VO2_UNIT, "rer": {"": None}}[quantity]
        if unit not in units:
            known = ", ".join(f"{quantity}_{u}" if u else quantity for u in units)
            raise LabDataError(path, name, f"unit of column {name!r} not known (use {known})", line=1)
        if quantity in found:
            raise LabDataError(path, name, f"{quantity} given twice (also {found[quantity][1]!r})",
                               line=1)
        found[quantity] = (index, name, unit)
    for quantity, example in (("time", "time_s or time_min"), ("vo2", "vo2_ml_per_min_per_kg")):
        if quantity not in found:
            raise LabDataError(path, quantity, f"no {quantity} column (e.g. {example})", line=1)
    if "rer" not in found and "vco2" not in found:
        raise LabDataError(path, "rer", "neither rer nor vco2_<unit> column", line=1)
    if "vco2" in found and found["vco2"][2] != found["vo2"][2]:
        raise LabDataError(path, found["vco2"][1], f"VCO2 unit differs from VO2 column "
                           f"{found['vo2'][1]!r}", line=1)
    return found


def _numbers(path: Path, data: list, index: int, name: str) -> np.ndarray:
    out = np.empty(len(data))
    for k, (number, row) in enumerate(data):
        cell = row[index].strip() if index < len(row) else ""
        try:
            out[k] = float(cell)
        except ValueError:
            raise LabDataError(path, name, f"{cell!r} is not a number", line=number) from None
        if not math.isfinite(out[k]):
            raise LabDataError(path, name, f"{cell!r} is not a finite number", line=number)
    return out


def _rer(path: Path, columns: dict, values: dict, data: list) -> np.ndarray:
    """RER from the rer column, or VCO2/VO2; both must agree when both are given."""
    if "vco2" in columns:
        vo2 = values["vo2"]
        for k in np.flatnonzero(vo2 == 0):
            raise LabDataError(path, columns["vo2"][1], "VO2 is 0: no RER from VCO2", line=data[k][0])
        ratio = values["vco2"] / vo2
        if "rer" not in columns:
            return ratio
        for k in np.flatnonzero(np.abs(ratio - values["rer"]) > 1e-6):
            raise LabDataError(path, columns["rer"][1], f"RER {values['rer'][k]:g} disagrees with "
                               f"VCO2/VO2 = {ratio[k]:.6g}", line=data[k][0])
    return values["rer"]
