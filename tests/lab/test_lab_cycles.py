"""Cutting at heel strikes, resampling to 100 points, refusals and left/right averaging."""

import numpy as np
import pytest

from gaitstudy.lab.cycles import Cycle, average_sides, cut_cycles
from gaitstudy.lab.errors import LabDataError

RATE = 200.0
PERIOD = 1.1


def _record(strike0, duration=6.0):
    """A signal periodic in the gait cycle starting at strike0: sin(2 pi phase) + a 2-D signal."""
    t = np.arange(int(duration * RATE)) / RATE
    phase = (t - strike0) / PERIOD
    return t, {"angle": np.sin(2 * np.pi * phase),
               "grf": np.column_stack([np.cos(2 * np.pi * phase), 2 + np.sin(4 * np.pi * phase)])}


def test_cycles_start_at_heel_strike_with_100_points_excluding_the_next():
    t, signals = _record(0.3)
    strikes = 0.3 + PERIOD * np.arange(5)
    out = cut_cycles(t, strikes, signals)
    assert len(out.cycles) == 4 and out.skipped == []
    phase = np.arange(100) / 100
    for c in out.cycles:
        assert c.duration_s == pytest.approx(PERIOD)
        assert c.signals["angle"].shape == (100,) and c.signals["grf"].shape == (100, 2)
        # linear interpolation of a 200 Hz sampling: error below (h w)^2 / 8
        assert np.allclose(c.signals["angle"], np.sin(2 * np.pi * phase), atol=2e-3)
        assert np.allclose(c.signals["grf"][:, 1], 2 + np.sin(4 * np.pi * phase), atol=7e-3)


def test_cycles_overlapping_a_long_gap_are_refused_by_marker_name():
    t, signals = _record(0.3)
    strikes = 0.3 + PERIOD * np.arange(5)
    out = cut_cycles(t, strikes, signals, long_gaps={"RKNE": [(1.5, 1.7)]})
    assert [c.start_s for c in out.cycles] == pytest.approx(strikes[[0, 2, 3]])
    assert len(out.skipped) == 1 and "marker RKNE" in out.skipped[0].reason
    assert out.skipped[0].start_s == pytest.approx(strikes[1])


def test_nan_samples_and_cycles_beyond_the_record_are_refused():
    t, signals = _record(0.3)
    signals["angle"][int(3.0 * RATE)] = np.nan
    strikes = 0.3 + PERIOD * np.arange(6)  # the last cycle ends at 5.8 s, the record at 5.995 s
    strikes = np.append(strikes, 6.9)
    out = cut_cycles(t, strikes, signals)
    reasons = [s.reason for s in out.skipped]
    assert len(out.cycles) == 4
    assert any("signal angle has NaN" in r for r in reasons)
    assert any("beyond the record" in r for r in reasons)


def test_refuses_bad_inputs():
    t, signals = _record(0.3)
    with pytest.raises(LabDataError) as err:
        cut_cycles(t, [1.0, 0.5], signals)
    assert err.value.field == "cycle"
    with pytest.raises(LabDataError) as err:
        cut_cycles(t, [0.3, 1.4], {"angle": signals["angle"][:-1]})
    assert err.value.field == "signal angle"


def test_left_and_right_are_averaged_each_from_its_own_heel_strike():
    # The left leg lags half a cycle: its signals, cut at left heel strikes, are in the same phase;
    # its amplitude differs, and its cycles are longer.
    t, right = _record(0.3)
    t, left = _record(0.3 + PERIOD / 2)
    left = {k: 1.5 * v for k, v in left.items()}
    right_cycles = cut_cycles(t, 0.3 + PERIOD * np.arange(5), right).cycles
    left_cycles = cut_cycles(t, 0.3 + PERIOD / 2 + PERIOD * np.arange(4), left).cycles
    avg = average_sides(right_cycles, left_cycles)
    assert avg.n_cycles == 7
    phase = np.arange(100) / 100
    expected = (4 * 1.0 + 3 * 1.5) / 7 * np.sin(2 * np.pi * phase)
    assert np.allclose(avg.mean["angle"], expected, atol=3e-3)
    spread = np.std([1.0] * 4 + [1.5] * 3, ddof=1)
    assert np.allclose(avg.sd["angle"], spread * np.abs(np.sin(2 * np.pi * phase)), atol=3e-3)
    assert avg.mean["grf"].shape == (100, 2)
    assert avg.duration_s == pytest.approx(PERIOD) and avg.duration_sd_s == pytest.approx(0.0, abs=1e-12)


def test_average_of_durations_and_single_cycle_sd():
    a = Cycle(0.0, 1.0, {"x": np.zeros(100)})
    b = Cycle(1.0, 1.2, {"x": np.ones(100)})
    avg = average_sides([a], [b])
    assert avg.duration_s == pytest.approx(1.1)
    assert np.allclose(avg.mean["x"], 0.5) and np.allclose(avg.sd["x"], np.sqrt(0.5))
    assert np.all(np.isnan(average_sides([a], []).sd["x"]))
    with pytest.raises(LabDataError, match="no cycles"):
        average_sides([], [])
    with pytest.raises(LabDataError) as err:
        average_sides([a], [Cycle(1.0, 1.2, {"y": np.ones(100)})])
    assert err.value.field == "cycle"
