"""Indirect calorimetry (eq 5.11, 5.12) against hand-computed values."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from gaitstudy.lab.calorimetry import measured_cost, metabolic_rate_w_per_kg, steady_state
from gaitstudy.lab.errors import LabDataError

# 4.184/60 (3.941 + 1.106 * 0.85) * 12 = 4.184/60 * 4.8811 * 12 = 4.184/60 * 58.5732 = 245.0702688/60
W_WALK = 4.08450448
# 4.184/60 (3.941 + 1.106 * 0.8) * 3.5 = 4.184/60 * 4.8258 * 3.5 = 4.184/60 * 16.8903 = 70.6690152/60
W_REST = 1.17781692
# (4.08450448 - 1.17781692) / 1.3 = 2.90668756 / 1.3
COST = 2.2359135076923


@dataclass
class Gas:
    time_s: np.ndarray
    vo2_ml_per_min_per_kg: np.ndarray
    rer: np.ndarray
    file: str = "gas.csv"


def constant(duration_s: float, vo2: float, rer: float, *, file: str = "gas.csv") -> Gas:
    t = np.linspace(0.0, duration_s, int(duration_s // 3) + 1)  # a breath about every 3 s
    return Gas(t, np.full(len(t), vo2), np.full(len(t), rer), file)


def test_eq_5_11_hand_values():
    assert metabolic_rate_w_per_kg(12.0, 0.85) == pytest.approx(W_WALK, rel=1e-12)
    assert metabolic_rate_w_per_kg(3.5, 0.8) == pytest.approx(W_REST, rel=1e-12)
    rates = metabolic_rate_w_per_kg(np.array([12.0, 3.5]), np.array([0.85, 0.8]))
    np.testing.assert_allclose(rates, [W_WALK, W_REST], rtol=1e-12)


def test_eq_5_12_hand_value():
    res = measured_cost(constant(360, 12.0, 0.85), constant(180, 3.5, 0.8), 1.3)
    assert res.w_walk == pytest.approx(W_WALK, rel=1e-12)
    assert res.w_rest == pytest.approx(W_REST, rel=1e-12)
    assert res.cost_j_per_kg_m == pytest.approx(COST, rel=1e-12)
    assert (res.vo2_walk, res.rer_walk, res.vo2_rest, res.rer_rest) == pytest.approx((12.0, 0.85, 3.5, 0.8))


def test_discarded_windows_have_no_effect():
    walk, rest = constant(360, 12.0, 0.85), constant(180, 3.5, 0.8)
    walk.vo2_ml_per_min_per_kg[walk.time_s < 180] = 500.0  # first three minutes of walking
    walk.rer[walk.time_s < 180] = 3.0
    rest.vo2_ml_per_min_per_kg[rest.time_s < 30] = -100.0  # first 30 s of rest
    rest.rer[rest.time_s < 30] = 0.1
    res = measured_cost(walk, rest, 1.3)
    assert res.cost_j_per_kg_m == pytest.approx(COST, rel=1e-12)
    # ... and the time origin is the file's first sample, not t = 0.
    shifted = Gas(walk.time_s + 1000.0, walk.vo2_ml_per_min_per_kg, walk.rer)
    assert measured_cost(shifted, rest, 1.3).cost_j_per_kg_m == pytest.approx(COST, rel=1e-12)
    # A shorter discard takes the 500 mL/min/kg in.
    assert measured_cost(walk, rest, 1.3, walk_discard_s=120).cost_j_per_kg_m > 10 * COST


def test_time_weighted_trapezoid_mean_with_irregular_breaths():
    # Breaths at 0, 10, 12, 22 s after a 0 s discard: trapezoid areas
    # VO2: (10+10)/2*10 + (10+20)/2*2 + (20+20)/2*10 = 100 + 30 + 200 = 330 over 22 s = 15
    # R:   (0.8+0.8)/2*10 + (0.8+1.0)/2*2 + (1.0+1.0)/2*10 = 8 + 1.8 + 10 = 19.8 over 22 s = 0.9
    t = [0.0, 10.0, 12.0, 22.0]
    vo2, rer = steady_state(t, [10.0, 10.0, 20.0, 20.0], [0.8, 0.8, 1.0, 1.0], 0.0, min_window_s=20.0)
    assert vo2 == pytest.approx(15.0, rel=1e-12) and rer == pytest.approx(0.9, rel=1e-12)
    # The plain sample mean would be 15 only by coincidence; make the spacing lopsided:
    # breaths at 0, 2, 22 s, VO2 10, 30, 30: (10+30)/2*2 + 30*20 = 40 + 600 = 640 / 22
    vo2, _ = steady_state([0.0, 2.0, 22.0], [10.0, 30.0, 30.0], [0.8] * 3, 0.0, min_window_s=20.0)
    assert vo2 == pytest.approx(640.0 / 22.0, rel=1e-12)  # not (10+30+30)/3 = 23.3


def test_window_start_is_interpolated_between_breaths():
    # Discard 5 s of breaths at 0, 10, 20 s with VO2 0, 10, 10: value at 5 s interpolated = 5;
    # area (5+10)/2*5 + 10*10 = 37.5 + 100 = 137.5 over 15 s
    vo2, _ = steady_state([0.0, 10.0, 20.0], [0.0, 10.0, 10.0], [0.8] * 3, 5.0, min_window_s=15.0)
    assert vo2 == pytest.approx(137.5 / 15.0, rel=1e-12)


def test_too_short_files_name_file_trial_and_time():
    with pytest.raises(LabDataError, match=r"walk1\.csv, trial T3, time: the file lasts 170 s") as err:
        measured_cost(constant(170, 12.0, 0.85, file="walk1.csv"), constant(180, 3.5, 0.8), 1.3, trial="T3")
    assert (err.value.field, err.value.trial) == ("time", "T3")
    # 200 s of walking leaves 20 s after the discard: less than the 60 s window.
    with pytest.raises(LabDataError, match="20 s, less than the 60 s"):
        measured_cost(constant(200, 12.0, 0.85), constant(180, 3.5, 0.8), 1.3)
    assert measured_cost(constant(200, 12.0, 0.85), constant(180, 3.5, 0.8), 1.3,
                         min_window_s=20.0).cost_j_per_kg_m == pytest.approx(COST, rel=1e-12)
    with pytest.raises(LabDataError, match=r"rest\.csv, trial rest, time") as err:
        measured_cost(constant(360, 12.0, 0.85), constant(60, 3.5, 0.8, file="rest.csv"), 1.3)
    assert err.value.file.endswith("rest.csv")


@pytest.mark.parametrize("speed", [0.0, -1.3, float("nan")])
def test_speed_must_be_positive(speed):
    with pytest.raises(LabDataError, match="speed") as err:
        measured_cost(constant(360, 12.0, 0.85), constant(180, 3.5, 0.8), speed, trial="T1")
    assert err.value.field == "speed"


def test_bad_series():
    with pytest.raises(LabDataError, match="time: times must increase"):
        steady_state([0.0, 5.0, 5.0, 100.0], [1.0] * 4, [0.8] * 4, 0.0)
    with pytest.raises(LabDataError, match="rer: 3 values for 4 time samples"):
        steady_state([0.0, 5.0, 10.0, 100.0], [1.0] * 4, [0.8] * 3, 0.0)
    with pytest.raises(LabDataError, match="vo2_ml_per_min_per_kg: 1 missing"):
        steady_state([0.0, 5.0, 10.0, 100.0], [1.0, np.nan, 1.0, 1.0], [0.8] * 4, 0.0)
