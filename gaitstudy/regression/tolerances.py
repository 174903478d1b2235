"""Tolerances per outcome family, read from a YAML file (``baselines/tolerances.yaml``).

  version: 1
  families:                      # the first family with a matching pattern wins
    - name: angles
      patterns: ["*_deg", "*_rad"]   # fnmatch patterns on the value name
      rel: 1.0e-3                # relative to |baseline|
      abs: 1.0e-3                # in the value's own unit
      spread: {rel: 4.3e-4, abs: 3.0e-3}   # optional: the largest difference measured between
                                           # machines and runs, which must pass
      matters: {rel: 6.0e-3, abs: 0.05}    # optional: the smallest change that must fail
    - name: other
      patterns: ["*"]

A value is within tolerance when |now - baseline| <= abs + rel |baseline|.  ``spread`` and
``matters`` are checked by the suite (tests/regression/test_tolerance_guard.py): every stored
baseline value moved by its family's spread passes, moved by what matters fails.  Value names are the
outcome names of summary.json, ``term_<name>`` for the unweighted objective terms and ``objective``.
Baseline values are stored with :data:`SIGNIFICANT_DIGITS` significant digits, so ``rel`` must be
at least :data:`MIN_REL` (rounding then uses at most 5 % of any tolerance).
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass
from pathlib import Path

import yaml

from .baseline import SIGNIFICANT_DIGITS, BaselineError

MIN_REL = 1e-8


@dataclass(frozen=True)
class Margin:
    """A difference abs + rel |baseline| (abs in the value's unit)."""

    rel: float
    abs: float

    def of(self, baseline: float) -> float:
        return self.abs + self.rel * abs(baseline)


@dataclass(frozen=True)
class Family:
    """One outcome family: name, fnmatch patterns, relative and absolute tolerance, and optionally
    the measured spread it must accept and the change that matters, which it must refuse."""

    name: str
    patterns: tuple
    rel: float
    abs: float
    spread: Margin | None = None
    matters: Margin | None = None

    def allowed(self, baseline: float) -> float:
        """The largest accepted |now - baseline| for this baseline value (value's unit)."""
        return Margin(self.rel, self.abs).of(baseline)


@dataclass(frozen=True)
class Tolerances:
    """Families in file order; :meth:`family` maps a value name to the first matching one."""

    path: Path
    families: tuple

    def family(self, name: str) -> Family:
        for fam in self.families:
            if any(fnmatch.fnmatchcase(name, p) for p in fam.patterns):
                return fam
        raise BaselineError(f"{self.path}: no family matches the value {name!r}; add a catch-all "
                            f"family with patterns ['*'] at the end")


def load_tolerances(path: str | Path) -> Tolerances:
    """Read and check a tolerance file; BaselineError names the file and the entry."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise BaselineError(f"{path}: tolerance file not found") from None
    except (OSError, yaml.YAMLError) as exc:
        raise BaselineError(f"{path}: cannot read the tolerance file ({exc})") from None
    if not isinstance(data, dict) or data.get("version") != 1 or not isinstance(data.get("families"), list):
        raise BaselineError(f"{path}: expected 'version: 1' and a list 'families'")
    families = []
    for i, entry in enumerate(data["families"]):
        where = f"{path}: families[{i}]"
        if not isinstance(entry, dict) or set(entry) - {"name", "patterns", "rel", "abs", "spread", "matters"}:
            raise BaselineError(f"{where}: expected keys name, patterns, rel, abs (and spread, matters)")
        patterns = entry.get("patterns")
        if not isinstance(entry.get("name"), str) or not isinstance(patterns, list) or not patterns \
                or not all(isinstance(p, str) for p in patterns):
            raise BaselineError(f"{where}: needs a 'name' and a non-empty list of string 'patterns'")
        rel = _number(entry.get("rel", MIN_REL), f"{where}.rel")
        absolute = _number(entry.get("abs", 0.0), f"{where}.abs")
        if rel < MIN_REL:
            raise BaselineError(f"{where}.rel: must be at least {MIN_REL:g} (baselines keep "
                                f"{SIGNIFICANT_DIGITS} significant digits), got {rel!r}")
        margins = {key: _margin(entry[key], f"{where}.{key}") if key in entry else None
                   for key in ("spread", "matters")}
        families.append(Family(entry["name"], tuple(patterns), rel, absolute, **margins))
    return Tolerances(path, tuple(families))


def _number(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0:
        raise BaselineError(f"{where}: must be a number >= 0, got {value!r}")
    return float(value)


def _margin(entry, where: str) -> Margin:
    if not isinstance(entry, dict) or set(entry) != {"rel", "abs"}:
        raise BaselineError(f"{where}: expected {{rel: R, abs: A}}, got {entry!r}")
    return Margin(_number(entry["rel"], f"{where}.rel"), _number(entry["abs"], f"{where}.abs"))
