import numpy as np
import pytest

from gaitstudy.ocp.guess import Trajectory, resample


def test_resample_keeps_smooth_periodic_signals_and_forward_motion():
    n, T, speed = 20, 1.2, 1.3
    t = np.arange(n) / n
    X = np.zeros((18, n))
    X[0], X[1], X[9] = speed * T * t, np.sin(2 * np.pi * t), speed
    U = np.vstack([np.cos(2 * np.pi * t)])
    traj = Trajectory(X, U, T, speed)
    out = resample(traj, 40, speed)
    t2 = np.arange(40) / 40
    assert out.X[0] == pytest.approx(speed * T * t2)
    assert out.X[1] == pytest.approx(np.sin(2 * np.pi * t2), abs=1e-3)
    assert out.U[0] == pytest.approx(np.cos(2 * np.pi * t2), abs=1e-3)
    assert out.X[9] == pytest.approx(np.full(40, speed))


def test_resample_changes_speed():
    n, T = 10, 1.0
    t = np.arange(n) / n
    X = np.zeros((18, n))
    X[0] = 0.5 * T * t
    X[9] = 0.5
    out = resample(Trajectory(X, np.zeros((6, n)), T, 0.5), n, 1.3)
    assert out.X[0] == pytest.approx(1.3 * T * t)
    assert out.X[9] == pytest.approx(np.full(n, 1.3))
    assert out.speed == 1.3


def test_resample_of_a_half_cycle_unfolds_it_with_the_mirrored_legs():
    """A half cycle whose left leg is the right one half a cycle later, resampled from 10 to 20
    points: the spline runs over the whole cycle (eq 6.31), so both legs follow the analytic signal."""
    n, T, speed = 10, 1.2, 1.3
    phase = np.arange(n) / (2 * n)  # cycle phase of the half-cycle points
    X = np.zeros((18, n))
    X[0] = speed * T * phase
    X[3], X[6] = np.sin(2 * np.pi * phase), np.sin(2 * np.pi * (phase + 0.5))  # hip angles R, L
    U = np.zeros((6, n))
    U[0], U[3] = np.cos(2 * np.pi * phase), np.cos(2 * np.pi * (phase + 0.5))  # hip torques R, L
    out = resample(Trajectory(X, U, T, speed), 20, speed, half_cycle=True)
    new = np.arange(20) / 40
    assert out.X[0] == pytest.approx(speed * T * new)
    assert out.X[3] == pytest.approx(np.sin(2 * np.pi * new), abs=2e-3)
    assert out.X[6] == pytest.approx(np.sin(2 * np.pi * (new + 0.5)), abs=2e-3)
    assert out.U[3] == pytest.approx(np.cos(2 * np.pi * (new + 0.5)), abs=2e-3)
