"""OpenSim Storage files (.sto, .mot): a header, a column-name row and numeric rows.

The first line is the file's name; then ``key=value`` lines (``version=1``, ``nRows=``,
``nColumns=`` counting the time column, ``inDegrees=yes|no``) and free text up to ``endheader``.
Cells are tab separated (whitespace when a line has no tab); trailing empty cells are ignored.
Values are not converted: angles stay in degrees when ``inDegrees=yes`` (``df.attrs["in_degrees"]``),
other quantities are in the SI units OpenSim uses (m, N, N·m, s)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .errors import LabDataError
from .records import write_atomically


def _cells(line: str) -> list[str]:
    line = line.rstrip("\r\n")
    cells = [c.strip() for c in line.split("\t")] if "\t" in line else line.split()
    while cells and not cells[-1]:
        cells.pop()
    return cells


def read_sto(path: str | Path) -> pd.DataFrame:
    """Read a .sto/.mot file; ``attrs`` holds ``in_degrees``, ``name`` (first line) and ``file``."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise LabDataError(path, None, f"cannot read: {exc}") from None
    end = next((i for i, line in enumerate(lines) if line.strip().lower() == "endheader"), None)
    if end is None:
        raise LabDataError(path, "endheader", "no 'endheader' line: not an OpenSim storage file")
    keys: dict[str, tuple[str, int]] = {}
    for number, line in enumerate(lines[1:end], start=2):
        cells = _cells(line)
        if len(cells) == 1 and "=" in cells[0]:
            key, value = cells[0].split("=", 1)
            keys[key.strip()] = (value.strip(), number)

    header_line = end + 2
    columns = _cells(lines[end + 1]) if end + 1 < len(lines) else []
    if not columns:
        raise LabDataError(path, "columns", "no column names after endheader", line=header_line)
    duplicates = sorted({c for c in columns if columns.count(c) > 1})
    if duplicates:
        raise LabDataError(path, duplicates[0], "column named twice", line=header_line)
    time_columns = [c for c in columns if c.lower() == "time"]
    if not time_columns:
        raise LabDataError(path, "time", "no time column", line=header_line)
    columns[columns.index(time_columns[0])] = "time"
    _check_count(path, keys, "nColumns", len(columns), "columns")

    rows, numbers = [], []
    for number, line in enumerate(lines[end + 2:], start=header_line + 1):
        cells = _cells(line)
        if not cells:
            continue
        if len(cells) != len(columns):
            raise LabDataError(path, "columns", f"{len(cells)} cells, expected {len(columns)}",
                               line=number)
        rows.append(_numbers(path, number, cells, columns))
        numbers.append(number)

    _check_count(path, keys, "nRows", len(rows), "data rows")
    in_degrees = _in_degrees(path, keys)
    df = pd.DataFrame(np.array(rows, dtype=float).reshape(len(rows), len(columns)), columns=columns)
    df.attrs = {"in_degrees": in_degrees, "name": lines[0].strip(), "file": str(path)}
    return df


def _numbers(path: Path, number: int, cells: list[str], columns: list[str]) -> list[float]:
    try:
        return [float(c) for c in cells]
    except ValueError:
        bad = next(j for j, c in enumerate(cells) if not _is_number(c))
        raise LabDataError(path, columns[bad], f"{cells[bad]!r} is not a number (column {bad + 1})",
                           line=number) from None


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _check_count(path: Path, keys: dict, key: str, actual: int, what: str) -> None:
    if key not in keys:
        return
    value, number = keys[key]
    if value != str(actual):
        raise LabDataError(path, key, f"header says {key}={value} but the file has {actual} {what}",
                           line=number)


def _in_degrees(path: Path, keys: dict) -> bool:
    value, number = keys.get("inDegrees", ("no", None))
    if value.lower() not in ("yes", "no"):
        raise LabDataError(path, "inDegrees", f"{value!r} is neither yes nor no", line=number)
    return value.lower() == "yes"


def write_sto(path: str | Path, df: pd.DataFrame, in_degrees: bool, name: str) -> Path:
    """Write ``df`` (with a ``time`` column, numeric values) as an OpenSim storage file."""
    path = Path(path)
    columns = [str(c) for c in df.columns]
    if "time" not in columns:
        raise LabDataError(path, "time", "the table has no time column")
    values = df.to_numpy(dtype=float)
    lines = [name, "version=1", f"nRows={len(df)}", f"nColumns={len(columns)}",
             f"inDegrees={'yes' if in_degrees else 'no'}", "endheader", "\t".join(columns)]
    lines += ["\t".join(repr(float(v)) for v in row) for row in values]
    text = "\n".join(lines) + "\n"
    return write_atomically(path, lambda temporary: temporary.write_text(text))
