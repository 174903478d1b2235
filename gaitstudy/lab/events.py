"""Heel strikes and toe-offs of one foot from its vertical ground reaction force.

The foot is loaded where Fy > threshold_n.  The threshold (N) is the caller's decision, commonly a
few per cent of body weight (e.g. 0.05 m g) or a fixed 20-50 N above the plate's noise.  Noise is
rejected by duration: a swing interval shorter than ``min_swing_s`` between two loaded intervals is
taken as loaded, then a loaded interval shorter than ``min_contact_s`` as unloaded (only intervals
bounded by the record on neither side; those touching its ends have unknown duration and are
kept).  A heel strike is an upward crossing of the threshold, a toe-off a downward one; the index
is the first sample after the crossing, the time (s, sample 0 at ``start_s``) is interpolated
linearly between the two samples that bracket the threshold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import LabDataError


@dataclass(frozen=True)
class FootEvents:
    """Heel strike and toe-off times (s) and sample indices (first sample after the crossing)."""

    heel_strike_s: np.ndarray
    heel_strike_index: np.ndarray
    toe_off_s: np.ndarray
    toe_off_index: np.ndarray


def _drop_short_runs(mask: np.ndarray, value: bool, min_samples: int) -> None:
    """Flip interior runs of ``value`` shorter than ``min_samples`` in place."""
    edges = np.diff(np.concatenate([[0], (mask == value).astype(np.int8), [0]]))
    for i0, i1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        if i0 > 0 and i1 < len(mask) and i1 - i0 < min_samples:
            mask[i0:i1] = not value


def foot_events(vertical_force_n, rate_hz: float, threshold_n: float, *, min_contact_s: float = 0.1,
                min_swing_s: float = 0.1, start_s: float = 0.0,
                name: str = "vertical force") -> FootEvents:
    """Heel strikes and toe-offs in ``vertical_force_n`` (n,) sampled at ``rate_hz`` (module doc)."""
    f = np.asarray(vertical_force_n, dtype=float)
    field = f"signal {name}"
    if f.ndim != 1 or len(f) < 2:
        raise LabDataError(None, field, f"expected a 1-D force series, got shape {f.shape}")
    if not np.all(np.isfinite(f)):
        raise LabDataError(None, field, "contains NaN or infinite samples")
    if rate_hz <= 0:
        raise LabDataError(None, field, f"sample rate must be positive, got {rate_hz} Hz")
    loaded = f > threshold_n
    _drop_short_runs(loaded, False, int(round(min_swing_s * rate_hz)))
    _drop_short_runs(loaded, True, int(round(min_contact_s * rate_hz)))
    step = np.diff(loaded.astype(np.int8))
    strikes, offs = np.flatnonzero(step == 1) + 1, np.flatnonzero(step == -1) + 1

    def times(index: np.ndarray) -> np.ndarray:
        before, after = f[index - 1], f[index]
        span = after - before
        frac = np.divide(threshold_n - before, span, out=np.full(len(index), 0.5), where=span != 0)
        return start_s + (index - 1 + np.clip(frac, 0.0, 1.0)) / rate_hz

    return FootEvents(times(strikes), strikes, times(offs), offs)
