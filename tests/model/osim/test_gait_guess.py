"""Initial guesses of the 3D model from joint angles (model/osim/gait_guess): the body is lowered
until the vertical ground reaction at rest is the target, pelvis_tx advances at the walking speed, the
velocities are the periodic central differences of the positions, and the fibres are in equilibrium."""

import numpy as np
import pytest

from gaitstudy.model.osim.gait3d import Gait3D
from gaitstudy.model.osim.gait_guess import gait_guess, loaded, muscle_states, on_ground
from gaitstudy.model.osim.reference_gait3d import load_gait3d_reference

NODES = 10
SPEED = 1.1


@pytest.fixture(scope="module")
def model():
    return Gait3D()


@pytest.fixture(scope="module")
def guess(model):
    ref = load_gait3d_reference().at(np.arange(NODES) / NODES)
    target = ref.grf_mean_bw[1] + ref.grf_mean_bw[4]
    X, U = gait_guess(model, model.p0, dict(zip(ref.angle_names, ref.angles_mean_rad)), ref.duration_s,
                      SPEED, activation=0.04, vertical_bw=target)
    return ref, target, X, U


def _vertical_at_rest(model, x):
    x = x.copy()
    x[model.V] = 0.0
    grf = model.evaluate(x, np.zeros(model.nx), np.zeros(model.nu), model.p0)["grf_bw"]
    return grf[1] + grf[4]


def test_the_body_carries_the_target_vertical_force(model, guess):
    _, target, X, _ = guess
    for k in range(NODES):
        assert _vertical_at_rest(model, X[:, k]) == pytest.approx(target[k], abs=1e-5)


@pytest.mark.parametrize("target", [0.5, 1.0, 2.0])
def test_loaded_moves_the_standing_posture_to_the_target(model, target):
    """On both soles, 0.5 mm deep, the body carries 1.29 BW: 1 BW and less raise it, 2 BW lower it."""
    x0 = on_ground(model, np.zeros(model.nx), model.p0)
    assert _vertical_at_rest(model, x0) == pytest.approx(1.294, abs=1e-3)
    x = loaded(model, np.zeros(model.nx), model.p0, target)
    assert _vertical_at_rest(model, x) == pytest.approx(target, abs=1e-5)
    iy = model.coordinates.index("pelvis_ty")
    assert (x[iy] > x0[iy]) == (target < 1.294)


def test_angles_positions_and_velocities(model, guess):
    ref, _, X, U = guess
    for i, name in enumerate(ref.angle_names):
        lo, hi = model.state_bounds()
        k = model.coordinates.index(name)
        np.testing.assert_allclose(X[k], np.clip(ref.angles_mean_rad[i], lo[k], hi[k]))
    ix = model.coordinates.index("pelvis_tx")
    h = ref.duration_s / NODES
    np.testing.assert_allclose(np.diff(X[ix]), SPEED * h, rtol=1e-12)
    np.testing.assert_allclose(X[model.nq + ix], SPEED, rtol=1e-12)
    knee = model.coordinates.index("knee_angle_r")
    central = (np.roll(X[knee], -1) - np.roll(X[knee], 1)) / (2 * h)
    np.testing.assert_allclose(X[model.nq + knee], central, rtol=1e-12)
    assert np.all(X[model.A] == 0.04) and np.all(U[:model.nm] == 0.04) and np.all(U[model.nm:] == 0.0)


def test_fibres_are_in_equilibrium_where_the_tendon_is_taut(model, guess):
    """eq 4.6 rows of the residual (x̄dot = 0) vanish for muscles longer than their tendon slack."""
    _, _, X, U = guess
    x = X[:, 3].copy()
    P = model.param_layout.unpack(model.p0)
    taut = model.muscle_lengths(x[model.Q], model.p0) > 1.001 * P["see_slack_m"]
    assert taut.sum() > 40
    np.testing.assert_allclose(x[model.S], muscle_states(model, x[model.Q], model.p0, 0.04))
    f = model.residual(x, np.zeros(model.nx), U[:, 3])
    assert np.max(np.abs(f[model.S][taut])) < 1e-8


def test_pelvis_height_is_not_taken_from_the_angles(model):
    with pytest.raises(ValueError, match="pelvis_ty"):
        gait_guess(model, model.p0, {"pelvis_ty": np.zeros(4)}, 1.0, 1.0)
