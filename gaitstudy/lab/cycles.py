"""Gait cycles: cut at heel strikes, resampled to 100 points, left and right averaged (5.2.1).

A cycle runs from one heel strike to the next of the same foot; its signals are resampled by linear
interpolation in time at the phases k / N, k = 0 .. N-1 (N = 100), i.e. t_k = t_0 + (k / N) T
with T the cycle duration: the closing heel strike is excluded, as on a periodic collocation grid.
A cycle is refused (skipped, with a reason) when it overlaps a marker gap that filtering could not
fill (naming the marker), when a signal has NaN samples within it, or when it extends beyond the
record.

Averaging (``average_sides``): right cycles (phase 0 at right heel strike) and left cycles (phase 0
at left heel strike, signals of the left leg) are pooled into one average cycle of one leg, in the
right leg's phase.  Mean and sample standard deviation (ddof 1; NaN for a single cycle) per phase
point, and the mean duration.  No sign changes: both legs are described in the same sagittal frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Optional, Sequence

import numpy as np

from .errors import LabDataError

N_POINTS = 100


@dataclass(frozen=True)
class Cycle:
    """One resampled cycle: start time (s), duration (s), signals {name: (N, ...)}."""

    start_s: float
    duration_s: float
    signals: dict[str, np.ndarray]


@dataclass(frozen=True)
class SkippedCycle:
    """A refused cycle [start_s, stop_s] and why."""

    start_s: float
    stop_s: float
    reason: str


@dataclass(frozen=True)
class CycleSet:
    """The accepted cycles in time order and the refused ones."""

    cycles: list[Cycle]
    skipped: list[SkippedCycle]


def _resample(time: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Linear interpolation of values (n, ...) at times ``at`` inside [time[0], time[-1]]."""
    i = np.clip(np.searchsorted(time, at, side="right") - 1, 0, len(time) - 2)
    w = ((at - time[i]) / (time[i + 1] - time[i])).reshape((-1,) + (1,) * (values.ndim - 1))
    return values[i] * (1.0 - w) + values[i + 1] * w


def _refusal(t0: float, t1: float, time: np.ndarray, signals: dict[str, np.ndarray],
             long_gaps: Mapping[str, Sequence[tuple[float, float]]]) -> Optional[str]:
    if t0 < time[0] or t1 > time[-1]:
        return f"cycle {t0:.3f}-{t1:.3f} s extends beyond the record {time[0]:.3f}-{time[-1]:.3f} s"
    for marker, gaps in long_gaps.items():
        for g0, g1 in gaps:
            if g0 < t1 and g1 > t0:
                return f"marker {marker} has an unfilled gap {g0:.3f}-{g1:.3f} s"
    i0 = max(int(np.searchsorted(time, t0, side="right")) - 1, 0)
    i1 = int(np.searchsorted(time, t1, side="left")) + 1
    for name, values in signals.items():
        if not np.all(np.isfinite(values[i0:i1])):
            return f"signal {name} has NaN samples"
    return None


def cut_cycles(time_s, heel_strikes_s, signals: Mapping[str, np.ndarray], *,
               long_gaps: Optional[Mapping[str, Sequence[tuple[float, float]]]] = None,
               n_points: int = N_POINTS) -> CycleSet:
    """Cycles between consecutive ``heel_strikes_s`` of one foot of ``signals`` {name: (n, ...)}
    sampled at ``time_s`` (n,), refusing those that overlap ``long_gaps`` {marker: [(start_s,
    stop_s)]} (from ``filtering.filter_markers``) or contain NaN (module doc)."""
    time = np.asarray(time_s, dtype=float)
    if time.ndim != 1 or len(time) < 2 or not np.all(np.diff(time) > 0):
        raise LabDataError(None, "signal time", "time must be a strictly increasing 1-D series")
    strikes = np.asarray(heel_strikes_s, dtype=float)
    if strikes.ndim != 1 or not np.all(np.diff(strikes) > 0):
        raise LabDataError(None, "cycle", f"heel strikes must be strictly increasing times, got {strikes}")
    arrays = {}
    for name, values in signals.items():
        arrays[name] = np.asarray(values, dtype=float)
        if len(arrays[name]) != len(time):
            raise LabDataError(None, f"signal {name}", f"{len(arrays[name])} samples, time has {len(time)}")
    cycles, skipped = [], []
    for t0, t1 in zip(strikes[:-1], strikes[1:]):
        reason = _refusal(t0, t1, time, arrays, long_gaps or {})
        if reason is not None:
            skipped.append(SkippedCycle(float(t0), float(t1), reason))
            continue
        at = t0 + (t1 - t0) * np.arange(n_points) / n_points
        cycles.append(Cycle(float(t0), float(t1 - t0),
                            {name: _resample(time, values, at) for name, values in arrays.items()}))
    return CycleSet(cycles, skipped)


@dataclass(frozen=True)
class AverageCycle:
    """One leg's average cycle: mean and standard deviation {name: (N, ...)} over ``n_cycles``
    cycles, mean duration and its standard deviation (s)."""

    mean: dict[str, np.ndarray]
    sd: dict[str, np.ndarray]
    duration_s: float
    duration_sd_s: float
    n_cycles: int


def _sd(stack: np.ndarray) -> np.ndarray:
    if len(stack) < 2:
        return np.full(stack.shape[1:], np.nan)
    return np.std(stack, axis=0, ddof=1)


def average_sides(right_cycles: Sequence[Cycle], left_cycles: Sequence[Cycle]) -> AverageCycle:
    """Pool right and left cycles, each with its own heel strike at phase 0, into one average cycle
    (module doc).  Every cycle must carry the same signal names and shapes."""
    pooled = list(right_cycles) + list(left_cycles)
    if not pooled:
        raise LabDataError(None, "cycle", "no cycles to average")
    names = list(pooled[0].signals)
    for cycle in pooled:
        if list(cycle.signals) != names or any(cycle.signals[k].shape != pooled[0].signals[k].shape
                                               for k in names):
            raise LabDataError(None, "cycle", f"cycle at {cycle.start_s:.3f} s has signals "
                                              f"{list(cycle.signals)} unlike {names} or other shapes")
    stacks = {k: np.stack([c.signals[k] for c in pooled]) for k in names}
    durations = np.array([c.duration_s for c in pooled])
    return AverageCycle(
        mean={k: s.mean(axis=0) for k, s in stacks.items()},
        sd={k: _sd(s) for k, s in stacks.items()},
        duration_s=float(durations.mean()),
        duration_sd_s=float(_sd(durations)),
        n_cycles=len(pooled),
    )
