"""Heel strikes and toe-offs from the vertical force, with noise rejected by duration."""

import numpy as np
import pytest

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.events import foot_events

RATE = 1000.0


def _force(n=3000, period=1.0, stance=0.6, offset=0.2):
    """Half-sine stance bumps of 700 N: contact from offset + k period for ``stance`` s."""
    t = np.arange(n) / RATE
    phase = (t - offset) % period
    return t, np.where(phase < stance, 700.0 * np.sin(np.pi * phase / stance), 0.0)


def test_events_at_threshold_crossings():
    t, f = _force()
    ev = foot_events(f, RATE, threshold_n=20.0)
    # crossing of 20 N by 700 sin(pi tau / 0.6) at tau = 0.6 asin(20/700) / pi after contact start
    tau = 0.6 * np.arcsin(20.0 / 700.0) / np.pi
    assert ev.heel_strike_s == pytest.approx([0.2 + tau, 1.2 + tau, 2.2 + tau], abs=1e-5)
    assert ev.toe_off_s == pytest.approx([0.8 - tau, 1.8 - tau, 2.8 - tau], abs=1e-5)
    assert ev.heel_strike_index.tolist() == [int(np.ceil((k + 0.2 + tau) * RATE)) for k in range(3)]
    assert np.all(f[ev.heel_strike_index] > 20.0) and np.all(f[ev.heel_strike_index - 1] <= 20.0)
    assert np.all(f[ev.toe_off_index] <= 20.0) and np.all(f[ev.toe_off_index - 1] > 20.0)


def test_start_time_offsets_the_times():
    _, f = _force()
    assert foot_events(f, RATE, 20.0, start_s=10.0).heel_strike_s == pytest.approx(
        foot_events(f, RATE, 20.0).heel_strike_s + 10.0)


def test_short_spikes_and_dropouts_are_rejected():
    _, f = _force()
    noisy = f.copy()
    noisy[1000:1004] = 100.0   # 4 ms spike in swing
    noisy[1500:1503] = 0.0     # 3 ms dropout in stance
    clean = foot_events(f, RATE, 20.0)
    ev = foot_events(noisy, RATE, 20.0, min_contact_s=0.05, min_swing_s=0.05)
    assert ev.heel_strike_s == pytest.approx(clean.heel_strike_s)
    assert ev.toe_off_s == pytest.approx(clean.toe_off_s)
    raw = foot_events(noisy, RATE, 20.0, min_contact_s=0.0, min_swing_s=0.0)
    assert len(raw.heel_strike_s) == len(clean.heel_strike_s) + 2


def test_refuses_nan_force():
    _, f = _force()
    f[100] = np.nan
    with pytest.raises(LabDataError) as err:
        foot_events(f, RATE, 20.0, name="right Fy")
    assert err.value.field == "signal right Fy"
