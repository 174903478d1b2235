"""Winter's inverse dynamics of the Gait2392 walking trial (OpenSim IK, its model and the GRF .mot)
against OpenSim's own inverse dynamics of the same trial (subject01_walk1_id_opensim.sto): the
sagittal hip, knee and ankle moments of the right leg over its stance, and the heel strikes."""

from pathlib import Path

import numpy as np
import pytest

from gaitstudy.lab.sto import read_sto
from gaitstudy.lab.trial import TrialSource, trial_dynamics

EXAMPLES = Path("/work/shared/models/gait2392_walk")
MASS_KG = 72.6  # the sum of the model's body masses
HEIGHT_M = 1.80  # not stated with the data; Winter's segments (the default) do not use it
OPENSIM_COLUMNS = {"hip": "hip_flexion_r_moment", "knee": "knee_angle_r_moment",
                   "ankle": "ankle_angle_r_moment"}
MAX_RMS_NM_PER_KG = 0.1
# Measured here (RMS over right stance, N m/kg): filtered forces hip 0.0566, knee 0.0453,
# ankle 0.0228; unfiltered hip 0.0369, knee 0.0376, ankle 0.0182.
# Heel strikes found: filtered r 0.607, 1.843 s, l 1.235, 2.443 s;
# unfiltered r 0.618, 1.852 s, l 1.245, 2.459 s.
HEEL_STRIKES_S = {"r": (0.61, 1.84), "l": (1.24, 2.44)}


def _example(name):
    path = EXAMPLES / name
    if not path.exists():
        pytest.skip(f"{path} not present")
    return path


@pytest.fixture(scope="module", params=[True, False], ids=["filtered_forces", "raw_forces"])
def dynamics(request):
    source = TrialSource(name="subject01_walk1", mass_kg=MASS_KG, height_m=HEIGHT_M, plates={"r": "ground", "l": "1_ground"},
                         kinematics=_example("subject01_walk1_ik.mot"), model=_example("subject01.osim"),
                         forces=_example("subject01_walk1_grf.mot"), forward="+X", up="+Y",
                         filter_forces=request.param)
    return trial_dynamics(source)


@pytest.fixture(scope="module")
def opensim_stance():
    """OpenSim's inverse dynamics at its own samples where the right vertical GRF exceeds 20 N."""
    reference = read_sto(_example("subject01_walk1_id_opensim.sto"))
    grf = read_sto(_example("subject01_walk1_grf.mot"))
    time = reference["time"].to_numpy(dtype=float)
    vertical = np.interp(time, grf["time"].to_numpy(dtype=float), grf["ground_force_vy"].to_numpy(dtype=float))
    stance = vertical > 20.0
    return reference[stance].reset_index(drop=True)


def test_opensim_stance_is_the_first_right_stance(opensim_stance, dynamics):
    time = opensim_stance["time"].to_numpy()
    assert len(time) > 40 and np.all(np.diff(time) < 0.02)  # one contiguous stance
    assert time[0] == pytest.approx(0.63, abs=0.02) and time[-1] == pytest.approx(1.40, abs=0.02)
    assert dynamics.time_s[0] <= time[0] and time[-1] <= dynamics.time_s[-1]  # no extrapolation


@pytest.mark.parametrize("joint", ["hip", "knee", "ankle"])
def test_right_moments_agree_with_opensim(dynamics, opensim_stance, joint):
    time = opensim_stance["time"].to_numpy(dtype=float)
    ours = np.interp(time, dynamics.time_s, dynamics.sides["r"].moments[joint])
    theirs = opensim_stance[OPENSIM_COLUMNS[joint]].to_numpy(dtype=float)
    rms = float(np.sqrt(np.mean((ours - theirs) ** 2))) / MASS_KG
    assert rms < MAX_RMS_NM_PER_KG, f"{joint}: RMS {rms:.3f} N m/kg"
    # and the same shape: the stance moment is large compared with the disagreement
    assert np.sqrt(np.mean(theirs ** 2)) / MASS_KG > 3 * rms


@pytest.mark.parametrize("side", ["r", "l"])
def test_heel_strikes(dynamics, side):
    np.testing.assert_allclose(dynamics.heel_strikes_s[side], HEEL_STRIKES_S[side], rtol=0, atol=0.02)
