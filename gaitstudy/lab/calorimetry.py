"""Measured metabolic cost from pulmonary gas exchange (indirect calorimetry, dissertation 5.2.1).

Per trial: the first ``discard_s`` seconds (time from the file's first sample: 30 s of the resting
trial, 180 s of a walking trial) are disregarded; VO2 (mL/min/kg) and R (respiratory exchange ratio)
are averaged over the rest of the file; the metabolic rate follows from the means (eq 5.11, Brockway):

    W = 4.184/60 (3.941 + 1.106 R) VO2                       W/kg

and the measured cost of walking at speed v (eq 5.12):

    C_meas = (W_walk - W_rest) / v                            J/(kg m)

Averages are time-weighted (trapezoid rule), because breath-by-breath samples are irregular: a
breath that lasts twice as long counts twice as much.  The averaging window starts at the discard
time, where VO2 and R are linearly interpolated between the neighbouring breaths, and ends at the
last sample.  It must last at least ``min_window_s`` (MIN_WINDOW_S, 60 s: one minute of steady
state, the shortest average we accept), otherwise the file is too short (LabDataError, field
``time``).  A negative C_meas (walking below the resting rate) is returned as it is.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from .errors import LabDataError

WALK_DISCARD_S = 180.0
REST_DISCARD_S = 30.0
MIN_WINDOW_S = 60.0


class GasSeries(Protocol):
    """What :func:`measured_cost` reads from a gas-exchange record (e.g. records.GasExchange)."""

    time_s: np.ndarray
    vo2_ml_per_min_per_kg: np.ndarray
    rer: np.ndarray
    file: str | Path | None


@dataclass(frozen=True)
class MeasuredCost:
    """Steady-state means of a walking and the resting trial, their rates (W/kg, eq 5.11) and the
    net cost of walking (J/(kg m), eq 5.12)."""

    w_walk: float
    w_rest: float
    cost_j_per_kg_m: float
    vo2_walk: float
    rer_walk: float
    vo2_rest: float
    rer_rest: float


def metabolic_rate_w_per_kg(vo2_ml_per_min_per_kg, rer):
    """Eq 5.11: W = 4.184/60 (3.941 + 1.106 R) VO2, W/kg for VO2 in mL/min/kg (floats or arrays)."""
    return 4.184 / 60.0 * (3.941 + 1.106 * rer) * vo2_ml_per_min_per_kg


def _series(values, name: str, n: int | None, file, trial) -> np.ndarray:
    """``values`` as a finite 1-D float array (of length n when given), else LabDataError."""
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise LabDataError(file, name, "not numeric", trial=trial) from None
    if array.ndim != 1:
        raise LabDataError(file, name, f"expected one value per sample, got shape {array.shape}", trial=trial)
    if n is not None and len(array) != n:
        raise LabDataError(file, name, f"{len(array)} values for {n} time samples", trial=trial)
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise LabDataError(file, name, f"{bad.size} missing or non-finite values (first at sample {bad[0]})",
                           trial=trial)
    return array


def steady_state(time_s, vo2, rer, discard_s: float, *, file=None, trial: str | None = None,
                 min_window_s: float = MIN_WINDOW_S) -> tuple[float, float]:
    """(mean VO2 mL/min/kg, mean R) over [t0 + discard_s, t_last], t0 the first sample's time:
    trapezoid integral / window duration, the values at the window start interpolated linearly.
    LabDataError (field ``time``) for non-increasing times or a window shorter than min_window_s."""
    t = _series(time_s, "time", None, file, trial)
    v = _series(vo2, "vo2_ml_per_min_per_kg", len(t), file, trial)
    r = _series(rer, "rer", len(t), file, trial)
    if len(t) < 2:
        raise LabDataError(file, "time", f"{len(t)} samples; need at least 2 to average", trial=trial)
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0)) + 1
        raise LabDataError(file, "time", f"times must increase; sample {k} is at {t[k]:g} s after {t[k - 1]:g} s",
                           trial=trial)
    start, end = t[0] + discard_s, t[-1]
    if end - start < min_window_s:
        raise LabDataError(file, "time", f"the file lasts {end - t[0]:g} s; discarding the first {discard_s:g} s "
                           f"leaves {max(end - start, 0.0):g} s, less than the {min_window_s:g} s averaging window",
                           trial=trial)
    inside = t > start
    window = np.concatenate(([start], t[inside]))

    def mean(values: np.ndarray) -> float:
        series = np.concatenate(([np.interp(start, t, values)], values[inside]))
        return float(np.trapezoid(series, window) / (end - start))

    return mean(v), mean(r)


def measured_cost(walk: GasSeries, rest: GasSeries, speed_m_per_s: float, *, trial: str | None = None,
                  walk_discard_s: float = WALK_DISCARD_S, rest_discard_s: float = REST_DISCARD_S,
                  min_window_s: float = MIN_WINDOW_S) -> MeasuredCost:
    """Eq 5.12 for one walking trial (``trial`` names it in errors) against the resting trial (named
    'rest'): C = (W_walk - W_rest) / v, each W from the steady-state means (eq 5.11).
    LabDataError (field ``speed``) unless v > 0."""
    speed = float(speed_m_per_s)
    if not np.isfinite(speed) or speed <= 0.0:
        raise LabDataError(walk.file, "speed", f"walking speed must be > 0 m/s, got {speed_m_per_s!r}", trial=trial)
    vo2_walk, rer_walk = steady_state(walk.time_s, walk.vo2_ml_per_min_per_kg, walk.rer, walk_discard_s,
                                      file=walk.file, trial=trial, min_window_s=min_window_s)
    vo2_rest, rer_rest = steady_state(rest.time_s, rest.vo2_ml_per_min_per_kg, rest.rer, rest_discard_s,
                                      file=rest.file, trial="rest", min_window_s=min_window_s)
    w_walk = float(metabolic_rate_w_per_kg(vo2_walk, rer_walk))
    w_rest = float(metabolic_rate_w_per_kg(vo2_rest, rer_rest))
    return MeasuredCost(w_walk=w_walk, w_rest=w_rest, cost_j_per_kg_m=(w_walk - w_rest) / speed,
                        vo2_walk=vo2_walk, rer_walk=rer_walk, vo2_rest=vo2_rest, rer_rest=rer_rest)
