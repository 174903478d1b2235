"""Zero-lag low-pass filtering, marker gap filling and numerical derivatives (dissertation 5.2.1).

Filter: a Butterworth low-pass of order n run forwards and backwards (zero lag, squared magnitude).
One digital pass has |H(f)|^2 = 1 / (1 + (w(f) / w(f_a))^(2n)) with the pre-warped frequency
w(f) = tan(pi f / f_s).  Run twice the magnitude is |H(f)|^2, which must be 1/sqrt(2) (-3 dB) at the
requested cut-off f_c; solving 1 + (w(f_c) / w(f_a))^(2n) = sqrt(2) gives Winter's correction

    w(f_a) = w(f_c) / C,    C = (2^(1/2) - 1)^(1/(2n))    (C = 0.802 for n = 2),

i.e. f_a = (f_s / pi) arctan(tan(pi f_c / f_s) / C), a cut-off raised by about 1/C per pass.
``scipy.signal.butter`` pre-warps its digital design, so its -3 dB point lies exactly at f_a.

Gaps (NaN samples) in markers: each contiguous valid run is filtered on its own, then gaps no longer
than a limit are filled by a cubic spline through all valid filtered samples; longer gaps, and gaps at
the start or end of the record (nothing to interpolate between), stay NaN and are reported by marker
name as (start_s, stop_s) intervals so that the cycles overlapping them can be refused.  A gap's
duration is its number of missing samples divided by the rate; its interval runs from the time of its
first missing sample to the time of the first sample after it.

Derivatives: central differences, second-order one-sided at the ends (``np.gradient``, edge_order 2).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import butter, filtfilt

from .errors import LabDataError


def winter_correction(order: int) -> float:
    """C = (2^(1/2) - 1)^(1/(2 order)): the dual-pass cut-off correction factor."""
    return (np.sqrt(2.0) - 1.0) ** (1.0 / (2 * order))


def pass_cutoff_hz(cutoff_hz: float, rate_hz: float, order: int) -> float:
    """Cut-off f_a (Hz) of each pass that puts the -3 dB point of the double pass at cutoff_hz."""
    warped = np.tan(np.pi * cutoff_hz / rate_hz) / winter_correction(order)
    return float(rate_hz / np.pi * np.arctan(warped))


def _design(rate_hz: float, cutoff_hz: float, order: int, name: str):
    if rate_hz <= 0:
        raise LabDataError(None, name, f"sample rate must be positive, got {rate_hz} Hz")
    if not 0 < cutoff_hz < rate_hz / 2:
        raise LabDataError(None, name, f"cut-off {cutoff_hz} Hz must lie between 0 and the Nyquist "
                                       f"frequency {rate_hz / 2} Hz")
    if order < 1:
        raise LabDataError(None, name, f"filter order must be at least 1, got {order}")
    return butter(order, pass_cutoff_hz(cutoff_hz, rate_hz, order) / (rate_hz / 2))


def min_filter_length(order: int) -> int:
    """Fewest samples ``butterworth_dual_pass`` accepts: scipy's default padlen 3 (order + 1), plus one."""
    return 3 * (order + 1) + 1


def butterworth_dual_pass(signal, rate_hz: float, cutoff_hz: float = 6.0, order: int = 2, axis: int = 0,
                          *, name: str = "signal") -> np.ndarray:
    """Zero-lag low-pass (forwards and backwards, odd extension at the ends) with the -3 dB point of
    the double pass at ``cutoff_hz`` (module doc).  Refuses a cut-off at or above Nyquist, fewer than
    ``min_filter_length(order)`` samples and NaNs (filter valid runs with ``fill_gaps``)."""
    x = np.asarray(signal, dtype=float)
    b, a = _design(rate_hz, cutoff_hz, order, name)
    n = x.shape[axis]
    if n < min_filter_length(order):
        raise LabDataError(None, name, f"{n} samples are too few to filter; need at least "
                                       f"{min_filter_length(order)}")
    if not np.all(np.isfinite(x)):
        raise LabDataError(None, name, "contains NaN or infinite samples; filter the valid runs "
                                       "separately (fill_gaps)")
    return filtfilt(b, a, x, axis=axis)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) index ranges of the True runs of a 1-D boolean array."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


@dataclass(frozen=True)
class GapFill:
    """One filtered, gap-filled signal: ``signal`` like the input (NaN where not filled),
    ``filled`` (n,) True at interpolated samples, ``long_gaps`` the unfilled (start_s, stop_s)."""

    signal: np.ndarray
    filled: np.ndarray
    long_gaps: list[tuple[float, float]]


def fill_gaps(signal, rate_hz: float, max_gap_s: float, name: str, *, cutoff_hz: float = 6.0,
              order: int = 2, start_s: float = 0.0) -> GapFill:
    """Filter each valid run of ``signal`` (n,) or (n, k) (a sample is missing if any component is
    NaN), then fill interior gaps of at most ``max_gap_s`` by a cubic spline (module doc).  Valid runs
    shorter than ``min_filter_length(order)`` cannot be filtered and are discarded (treated as
    missing).  Times are ``start_s`` + index / rate."""
    x = np.asarray(signal, dtype=float)
    if x.ndim not in (1, 2):
        raise LabDataError(None, name, f"expected samples along the first axis, (n,) or (n, k); got "
                                       f"shape {x.shape}")
    if max_gap_s < 0:
        raise LabDataError(None, name, f"maximum gap must not be negative, got {max_gap_s} s")
    _design(rate_hz, cutoff_hz, order, name)
    out = np.full(x.shape, np.nan)
    valid = np.all(np.isfinite(x.reshape(len(x), -1)), axis=1)
    for i0, i1 in _runs(valid):
        if i1 - i0 >= min_filter_length(order):
            out[i0:i1] = butterworth_dual_pass(x[i0:i1], rate_hz, cutoff_hz, order, name=name)
        else:
            valid[i0:i1] = False
    filled = np.zeros(len(x), dtype=bool)
    long_gaps = []
    for g0, g1 in _runs(~valid):
        interior = g0 > 0 and g1 < len(x)
        if interior and (g1 - g0) / rate_hz <= max_gap_s:
            filled[g0:g1] = True
        else:
            long_gaps.append((start_s + g0 / rate_hz, start_s + g1 / rate_hz))
    if filled.any():
        index = np.flatnonzero(valid)
        out[filled] = CubicSpline(index, out[valid], axis=0)(np.flatnonzero(filled))
    return GapFill(out, filled, long_gaps)


@dataclass(frozen=True)
class FilteredMarkers:
    """Filtered, gap-filled marker positions (n, m, 3) with NaN in unfilled gaps; ``filled_mask``
    (n, m) True at interpolated samples; ``long_gaps`` {marker name: [(start_s, stop_s), ...]} for
    the markers that have unfilled gaps."""

    positions: np.ndarray
    filled_mask: np.ndarray
    long_gaps: dict[str, list[tuple[float, float]]]


def filter_markers(positions, rate_hz: float, names: Sequence[str], *, cutoff_hz: float = 6.0,
                   max_gap_s: float, order: int = 2, start_s: float = 0.0) -> FilteredMarkers:
    """``fill_gaps`` for every marker of ``positions`` (n, m, d) named by ``names`` (m)."""
    p = np.asarray(positions, dtype=float)
    if p.ndim != 3 or p.shape[1] != len(names):
        raise LabDataError(None, "marker", f"positions of shape {p.shape} do not match {len(names)} "
                                           "marker names as (samples, markers, coordinates)")
    out = np.empty_like(p)
    mask = np.zeros(p.shape[:2], dtype=bool)
    long_gaps = {}
    for j, marker in enumerate(names):
        result = fill_gaps(p[:, j], rate_hz, max_gap_s, f"marker {marker}", cutoff_hz=cutoff_hz,
                           order=order, start_s=start_s)
        out[:, j], mask[:, j] = result.signal, result.filled
        if result.long_gaps:
            long_gaps[marker] = result.long_gaps
    return FilteredMarkers(out, mask, long_gaps)


def derivative(signal, rate_hz: float, axis: int = 0) -> np.ndarray:
    """d/dt by central differences (second-order one-sided at the ends), units per second."""
    x = np.asarray(signal, dtype=float)
    if x.shape[axis] < 3:
        raise LabDataError(None, "signal", f"{x.shape[axis]} samples are too few to differentiate; "
                                           "need at least 3")
    return np.gradient(x, 1.0 / rate_hz, axis=axis, edge_order=2)
