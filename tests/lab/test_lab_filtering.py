"""Dual-pass Butterworth with Winter's correction, gap filling and derivatives."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.signal import butter, freqz

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.filtering import (
    butterworth_dual_pass, derivative, fill_gaps, filter_markers, pass_cutoff_hz, winter_correction,
)

RATE = 100.0


def test_correction_factor_of_second_order_is_0802():
    assert winter_correction(2) == pytest.approx(0.8022, abs=1e-4)


@pytest.mark.parametrize("rate, cutoff, order", [(100.0, 6.0, 2), (1000.0, 6.0, 2), (120.0, 10.0, 4)])
def test_double_pass_is_minus_3db_at_cutoff(rate, cutoff, order):
    b, a = butter(order, pass_cutoff_hz(cutoff, rate, order) / (rate / 2))
    _, h = freqz(b, a, worN=[cutoff], fs=rate)
    assert abs(h[0]) ** 2 == pytest.approx(1 / np.sqrt(2), abs=1e-3)
    assert pass_cutoff_hz(cutoff, rate, order) > cutoff


def test_double_pass_response_measured_on_a_sinusoid_at_cutoff():
    t = np.arange(4000) / RATE
    x = np.sin(2 * np.pi * 6.0 * t)
    y = butterworth_dual_pass(x, RATE)
    middle = slice(1000, 3000)
    gain = np.sqrt(np.mean(y[middle] ** 2) / np.mean(x[middle] ** 2))
    assert gain == pytest.approx(1 / np.sqrt(2), abs=2e-3)


def test_slow_sinusoid_passes_unchanged_without_lag():
    t = np.arange(1000) / RATE
    x = np.sin(2 * np.pi * 0.8 * t + 0.3)
    y = butterworth_dual_pass(x, RATE)
    middle = slice(100, 900)
    assert np.max(np.abs(y[middle] - x[middle])) < 2e-3
    lags = np.arange(-5, 6)
    corr = [np.dot(x[middle], np.roll(y, -k)[middle]) for k in lags]
    assert lags[int(np.argmax(corr))] == 0


def test_filters_along_the_requested_axis():
    t = np.arange(500) / RATE
    x = np.stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)])
    y = butterworth_dual_pass(x, RATE, axis=1)
    assert np.allclose(y, butterworth_dual_pass(x.T, RATE).T)


@pytest.mark.parametrize("kwargs, message", [
    (dict(cutoff_hz=50.0), "Nyquist"),
    (dict(cutoff_hz=0.0), "Nyquist"),
])
def test_refuses_bad_cutoff(kwargs, message):
    with pytest.raises(LabDataError, match=message):
        butterworth_dual_pass(np.zeros(100), RATE, **kwargs)


def test_refuses_short_signals_and_nan():
    with pytest.raises(LabDataError, match="too few"):
        butterworth_dual_pass(np.zeros(9), RATE)
    assert butterworth_dual_pass(np.ones(10), RATE) == pytest.approx(np.ones(10))
    x = np.zeros(100)
    x[50] = np.nan
    with pytest.raises(LabDataError, match="NaN") as err:
        butterworth_dual_pass(x, RATE, name="marker RKNE")
    assert err.value.field == "marker RKNE"


def _marker(n=600):
    t = np.arange(n) / RATE
    return t, np.column_stack([1.2 * t + 0.05 * np.sin(2 * np.pi * t), 0.5 + 0.02 * np.cos(2 * np.pi * t),
                               np.full(n, 0.1)])


def test_short_gap_is_filled_by_spline_and_flagged():
    t, x = _marker()
    holed = x.copy()
    holed[200:205] = np.nan
    out = fill_gaps(holed, RATE, max_gap_s=0.1, name="marker RHEE")
    assert out.long_gaps == []
    assert np.flatnonzero(out.filled).tolist() == list(range(200, 205))
    assert np.all(np.isfinite(out.signal))
    # filtering each run separately costs a few mm at the run ends; the fill is the cubic spline
    assert np.max(np.abs(out.signal[200:205] - x[200:205])) < 5e-3
    valid = np.flatnonzero(~out.filled)
    spline = CubicSpline(valid, out.signal[valid], axis=0)
    assert np.allclose(out.signal[200:205], spline(np.arange(200, 205)), atol=1e-12)


def test_long_and_edge_gaps_are_reported_not_filled():
    t, x = _marker()
    holed = x.copy()
    holed[:3] = np.nan
    holed[300:330, 1] = np.nan  # one coordinate missing counts as a missing sample
    holed[400:403] = np.nan
    out = fill_gaps(holed, RATE, max_gap_s=0.1, name="marker RTOE", start_s=2.0)
    assert out.long_gaps == [(2.0, 2.03), (5.0, 5.3)]
    assert np.all(np.isnan(out.signal[300:330])) and np.all(np.isnan(out.signal[:3]))
    assert out.filled[400:403].all() and not out.filled[300:330].any()


def test_runs_too_short_to_filter_are_discarded():
    t, x = _marker()
    holed = x.copy()
    holed[200:205] = np.nan
    holed[210:220] = np.nan  # leaves a 5-sample island 205..209
    out = fill_gaps(holed, RATE, max_gap_s=0.5, name="marker RANK")
    assert out.filled[200:220].all()
    assert np.max(np.abs(out.signal[200:220] - x[200:220])) < 1e-2


def test_filter_markers_names_the_marker_with_a_long_gap():
    t, x = _marker()
    positions = np.stack([x, x + 1.0], axis=1)
    positions[100:150, 1] = np.nan
    out = filter_markers(positions, RATE, ["RHEE", "RTOE"], max_gap_s=0.2)
    assert out.long_gaps == {"RTOE": [(1.0, 1.5)]}
    assert out.positions.shape == positions.shape and out.filled_mask.shape == (600, 2)
    assert np.allclose(out.positions[:, 0], butterworth_dual_pass(x, RATE))
    with pytest.raises(LabDataError, match="marker names"):
        filter_markers(positions, RATE, ["RHEE"], max_gap_s=0.2)


def test_derivative_is_second_order_accurate_including_ends():
    t = np.arange(200) / RATE
    x = np.column_stack([t ** 2, np.sin(t)])
    v = derivative(x, RATE)
    assert np.allclose(v[:, 0], 2 * t, atol=1e-10)
    assert np.allclose(v[:, 1], np.cos(t), atol=1e-4)
    assert np.allclose(derivative(v, RATE)[:, 0], 2.0, atol=1e-8)
