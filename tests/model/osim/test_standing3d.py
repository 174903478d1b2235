"""Static standing of the 3D model with IPOPT (gaitstudy.model.osim.standing): equilibrium residual
~0 (raw rows, < 1e-8) and total vertical GRF = body weight within 0.1 %, for the able-bodied model
(reference body and two virtual subjects) and the TTA model with a 10 deg abduction alignment."""

import math

import numpy as np
import pytest

from gaitstudy.model.osim.gait3d import Gait3D
from gaitstudy.model.osim.standing import DEGENERATE_ROWS, solve_standing


@pytest.fixture(scope="module")
def able():
    return Gait3D()


def check(result):
    assert result.success, result.status
    assert result.max_residual < 1e-8
    assert abs(result.vertical_grf_bw - 1.0) < 1e-3
    posture = result.posture_deg()
    assert 0.8 < posture["pelvis_ty"] < 1.1


def test_standing_tta_with_10_deg_abduction():
    model = Gait3D("r")
    p = model.subject_parameters(model.model_mass_kg, model.model_mass_kg / model.reference_height_m ** 2,
                                 alignment={"alignment_abduction": math.radians(10.0)})
    result = solve_standing(model, p)
    check(result)
    removed = [model.muscles.index(m) for m in model.removed]
    assert np.all(result.x[model.A][removed] == 0.0)


def test_standing_able(able):
    result = solve_standing(able)
    check(result)
    assert result.iterations < 200
    posture = result.posture_deg()
    # symmetric upright stance, both feet loaded, MTP and subtalar free (not at 0)
    assert abs(result.grf_bw[1] - result.grf_bw[4]) < 0.05
    assert abs(posture["mtp_angle_r"]) > 0.1 and abs(posture["subtalar_angle_r"]) > 0.1


@pytest.mark.parametrize("mass_kg, bmi", [(60.0, 21.0), (90.0, 26.0)])
def test_standing_able_virtual_subjects(able, mass_kg, bmi):
    check(solve_standing(able, able.subject_parameters(mass_kg, bmi)))


def test_standing_able_continuation(able):
    """The fallback (MTP and subtalar held at 0, then released) reaches the same kind of solution."""
    result = solve_standing(able, continuation=True)
    check(result)


def test_dropped_rows_vanish_at_rest(able):
    """The eq 4.1 rows left out of the NLP are identically zero at v = 0 (vertical contact forces):
    zero at the guess and at a perturbed posture, with zero Jacobian rows for the translations."""
    from gaitstudy.model.osim.standing import initial_guess
    x, u = initial_guess(able, able.p0)
    rng = np.random.default_rng(0)
    rows = [able.nq + able.coordinates.index(c) for c in DEGENERATE_ROWS]
    for _ in range(2):
        f, dfdx, _, _ = able.jacobians(x, np.zeros(able.nx), u, able.p0)
        f = np.asarray(f).ravel()
        assert np.all(np.abs(f[rows[:2]]) < 1e-9)
        assert np.max(np.abs(np.asarray(dfdx)[rows[:2]][:, able.Q])) < 1e-9
        x = x.copy()
        x[able.Q] += rng.normal(scale=0.05, size=able.nq) * (np.arange(able.nq) != able.coordinates.index("pelvis_rotation"))
