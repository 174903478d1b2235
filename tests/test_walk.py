"""Walk measures (gaitstudy.walk) on constructed cycles: swing clearance against a hand computation,
a scuff, the mirroring of odd half cycles, and the curves' layout."""

import math
from dataclasses import replace

import numpy as np
import pytest

from gaitstudy import walk
from gaitstudy.model import layout
from gaitstudy.outcomes import Cycle
from gaitstudy.ocp.solution import Solution

T = 1.0
N = 100


def _cycle(right_height, grf_right):
    """A full cycle with the right foot's heel and toe at the given heights and vertical GRF."""
    phases = np.arange(N) / N
    positions = np.zeros((8, N))
    positions[1], positions[3] = right_height, right_height + 0.01
    grf = np.zeros((4, N))
    grf[1] = grf_right
    return Cycle(phases, T, {"contact_positions": positions, "grf_bw": grf})


def test_swing_clearance_is_the_lowest_point_of_the_middle_half_of_swing():
    """Stance over [0, 0.6), swing [0.6, 1) at 5 cm with ramps at its ends: the middle half is
    [0.7, 0.9]; a dip to 4 mm at 0.8 counts, one to 1 mm at 0.66 (lift-off) does not."""
    t = np.arange(N) / N
    swing = t >= 0.6
    height = np.where(swing, np.minimum(0.05, 0.05 * np.minimum(t - 0.6, 1.0 - t) / 0.05), -0.002)
    height[66] = 0.001
    grf = np.where(swing, 0.0, 1.0)
    assert walk.swing_clearance(_cycle(height, grf), "right") == pytest.approx(0.05)
    height[80] = 0.004
    assert walk.swing_clearance(_cycle(height, grf), "right") == pytest.approx(0.004)


def test_a_foot_that_never_leaves_the_ground_has_no_clearance():
    cyc = _cycle(np.zeros(N), np.ones(N))
    assert math.isnan(walk.swing_clearance(cyc, "right"))


def _template():
    return Solution(X=np.zeros((0, 0)), U=np.zeros((0, 0)), T=math.nan, status="ok", success=True, iterations=0,
                    wall_time_s=0.0, objective=0.0, terms={}, weights={},
                    problem={"cycle": "half", "scheme": "backward_euler"},
                    model={"mass_kg": 75.0, "height_m": 1.8, "prosthesis_side": None},
                    model_p=np.zeros(0), speed_m_per_s=1.3)


def test_odd_half_cycles_are_mirrored_back_to_right_first_form():
    n = 4
    X = np.arange(18 * 2 * n, dtype=float).reshape(18, 2 * n)
    U = np.arange(6 * 2 * n, dtype=float).reshape(6, 2 * n)
    angles = np.vstack([np.full(2 * n, float(j)) for j in range(6)])
    sols = walk.interval_solutions(_template(), 2, X, U, [1.1, 1.2], {"joint_angles": angles})
    perm = layout.mirror_permutation(False)
    assert sols[0].X[3:] == pytest.approx(X[3:, :n])
    assert sols[1].X[3:] == pytest.approx(X[perm["x"], n:][3:])
    assert sols[1].U == pytest.approx(U[perm["u"], n:])
    assert sols[1].signals["joint_angles"][:, 0] == pytest.approx([3, 4, 5, 0, 1, 2])
    assert [s.T for s in sols] == [1.1, 1.2]
    assert sols[1].X[0, 0] == 0.0  # each interval starts at hip x = 0


def test_walk_outcomes_pool_the_swings_and_flag_scuffs():
    """Two half cycles (right-first form): the left foot, in swing from phase 0.1 to its heel strike
    at 0.5, is the unfolded cycle's swing [0.6, 1); it dips 5 mm into the ground at phase 0.3 in the
    second half cycle only, inside the middle half of the swing."""
    n = 50
    t = np.arange(n) / n * 0.5
    swing = t > 0.1
    sols = []
    for dip in (None, -0.005):
        left = np.where(swing, np.minimum(0.03, 0.03 * np.minimum(t - 0.1, 0.5 - t) / 0.05), -0.001)
        if dip is not None:
            left[np.argmin(np.abs(t - 0.3))] = dip
        positions = np.zeros((8, n))
        positions[1], positions[3] = -0.001, 0.009
        positions[5], positions[7] = left, left + 0.01
        grf = np.zeros((4, n))
        grf[1], grf[3] = 1.0, np.where(swing, 0.0, 1.0)
        sols.append(replace(_template(), X=np.zeros((18, n)), U=np.zeros((6, n)), T=1.0,
                            signals={"contact_positions": positions, "grf_bw": grf}))
    out = walk.walk_outcomes(sols)
    assert out["swing_clearance_m_min"] == pytest.approx(-0.005)
    assert out["swing_clearance_m_max"] == pytest.approx(0.03)
    assert out["scuff_fraction"] == pytest.approx(0.5)
    assert out["missing_contact_fraction"] == 0.0
    assert out["cycle_duration_s_mean"] == pytest.approx(1.0)


def test_cocontraction_is_averaged_over_the_cycles():
    """Two full cycles whose right hamstrings stimulation is 0.2 and 0.4 (vasti 0.6): eq 6.34 gives
    2 u_HAM / (u_HAM + u_VAS) = 50 % and 80 % per cycle, so mean 65 %, SD 21.2 %."""
    from test_outcomes import cycle_solution

    sols = []
    for ham in (0.2, 0.4):
        sol = cycle_solution()
        sol.signals["controls"][2] = ham
        sols.append(sol)
    out = walk.walk_outcomes(sols)
    assert out["cocontraction_vas_ham_r_pct_mean"] == pytest.approx(65.0)
    assert out["cocontraction_vas_ham_r_pct_sd"] == pytest.approx(np.std([50.0, 80.0], ddof=1))
    assert out["cocontraction_vas_ham_l_pct_mean"] == pytest.approx(100 * 2 * 0.1 / 0.8)
    assert "swing_clearance_r_m_mean" in out and "swing_clearance_l_m_mean" in out
