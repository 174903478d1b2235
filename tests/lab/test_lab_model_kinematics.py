"""Joint centres of the Gait2392 subject posed by its inverse kinematics, against OpenSim 4.6
(tests/lab/fixtures/gait2392_joint_centres.npz, written by
tools/opensim_reference/make_gait2392_fixture.py), a missing body and a missing coordinate."""

import re
from pathlib import Path

import numpy as np
import pytest

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.model_kinematics import JOINT_BODIES, joint_centres
from gaitstudy.lab.sto import read_sto
from gaitstudy.model.osim.reader import read_osim

EXAMPLES = Path("/work/shared/models/gait2392_walk")
FIXTURE = Path(__file__).parent / "fixtures" / "gait2392_joint_centres.npz"


def _example(name):
    path = EXAMPLES / name
    if not path.exists():
        pytest.skip(f"{path} not present")
    return path


@pytest.fixture(scope="module")
def model_path():
    return _example("subject01.osim")


@pytest.fixture(scope="module")
def ik():
    return read_sto(_example("subject01_walk1_ik.mot"))


@pytest.fixture(scope="module")
def reference():
    with np.load(FIXTURE, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def test_fixture_is_small_and_from_opensim(reference):
    assert FIXTURE.stat().st_size < 50_000
    assert str(reference["opensim_version"]).startswith("4.")
    assert reference["positions"].shape == (len(reference["times"]), 8, 3)


@pytest.mark.parametrize("side", ["r", "l"])
def test_joint_centres_equal_opensim(model_path, ik, reference, side):
    frames = reference["frame_index"]
    np.testing.assert_array_equal(ik["time"].to_numpy()[frames], reference["times"])
    assert frames[0] == 0 and frames[-1] == len(ik) - 1
    centres = joint_centres(model_path, ik, side)
    names = list(reference["body_names"])
    for landmark, body in JOINT_BODIES.items():
        got = centres[landmark]
        assert got.shape == (len(ik), 3)
        want = reference["positions"][:, names.index(body.format(s=side))]
        np.testing.assert_allclose(got[frames], want, rtol=0, atol=1e-9, err_msg=f"{landmark} {side}")


def test_unknown_side_names_the_missing_body(model_path, ik):
    with pytest.raises(LabDataError, match="no body 'femur_x'") as info:
        joint_centres(model_path, ik.iloc[:3], "x")
    assert info.value.field == "model" and info.value.file == str(model_path)


def test_model_without_the_left_talus_names_it(model_path, ik, tmp_path):
    """The left talus renamed throughout the file: a valid model that has no body talus_l."""
    text = model_path.read_text()
    assert '<Body name="talus_l">' in text
    renamed = tmp_path / "no_talus_l.osim"
    renamed.write_text(re.sub(r"\btalus_l\b", "astragalus_l", text))
    assert {b.name for b in read_osim(renamed, forces=False).bodies} >= {"astragalus_l", "tibia_l"}
    with pytest.raises(LabDataError, match=r"no body 'talus_l' \(the ankle centre of side 'l'\)"):
        joint_centres(renamed, ik.iloc[:3], "l")
    joint_centres(renamed, ik.iloc[:3], "r")  # the right leg is untouched


def test_missing_coordinate_keeps_its_default(model_path, ik):
    table = ik.iloc[::20].reset_index(drop=True)
    table.attrs = dict(ik.attrs)
    assert table.attrs["in_degrees"] is True
    default = next(c.default for c in read_osim(model_path, forces=False).coordinates()
                   if c.name == "knee_angle_r")
    dropped = table.drop(columns=["knee_angle_r"])
    dropped.attrs = dict(table.attrs)
    at_default = table.copy()
    at_default["knee_angle_r"] = np.degrees(default)  # the file is in degrees
    at_default.attrs = dict(table.attrs)

    got = joint_centres(model_path, dropped, "r")
    want = joint_centres(model_path, at_default, "r")
    measured = joint_centres(model_path, table, "r")
    for landmark in JOINT_BODIES:
        np.testing.assert_allclose(got[landmark], want[landmark], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(got["hip"], measured["hip"])  # above the knee: unaffected
    # the walk's knee flexes far from the default, so the shank and foot really moved
    assert np.abs(got["ankle"] - measured["ankle"]).max() > 0.05
