"""read_osim on the Hamner 2010 model (values checked by hand against the XML) and on small mutated
copies of it, each of which must be refused with the file, line, element and name in the message."""

import re
from collections import Counter
from pathlib import Path

import pytest

from gaitstudy.model.osim.elements import (
    ConditionalPathPoint, LinearFunction, MovingPathPoint, PathPoint, SimmSpline,
)
from gaitstudy.model.osim.reader import OsimFileError, read_osim
from gaitstudy.model.osim.gait3d import HAMNER_PATH

HAMNER = Path(HAMNER_PATH)
GAIT2392 = Path(__file__).parent / "fixtures" / "gait2392_subject01.osim"

pytestmark = pytest.mark.skipif(not HAMNER.exists(), reason="shared Hamner model not present")


@pytest.fixture(scope="module")
def text():
    return HAMNER.read_text()


@pytest.fixture(scope="module")
def model():
    return read_osim(HAMNER)


def by_name(items, name):
    (item,) = [i for i in items if i.name == name]
    return item


# --------------------------------------------------------------------------------------------------
# The Hamner model as read
# --------------------------------------------------------------------------------------------------

def test_counts(model):
    assert (len(model.bodies), len(model.joints), len(model.coordinates())) == (20, 20, 37)
    assert (len(model.muscles), len(model.markers)) == (92, 83)
    kinds = Counter(type(p) for m in model.muscles for p in m.path)
    assert kinds == {PathPoint: 288, ConditionalPathPoint: 26, MovingPathPoint: 8}
    assert {j.kind for j in model.joints} == {"CustomJoint"}
    assert model.name == "3DGaitModelwithSimpleArms"


def test_body_and_gravity(model):
    tibia = by_name(model.bodies, "tibia_r")
    assert tibia.mass_kg == 3.7075
    assert tibia.mass_center_m == (0.0, -0.1867, 0.0)
    assert tibia.inertia_kg_m2 == (0.0504, 0.0051, 0.0511, 0.0, 0.0, 0.0)
    assert tibia.source.line == 231 and tibia.source.path == str(HAMNER)
    assert model.gravity_m_s2 == (0.0, -9.80665, 0.0)
    assert "ground" not in {b.name for b in model.bodies}


def test_joint_frames_and_axes(model):
    hip = by_name(model.joints, "hip_r")
    assert (hip.parent.name, hip.parent.body) == ("pelvis_offset", "pelvis")
    assert hip.parent.translation_m == (-0.0707, -0.0661, 0.0835)
    assert (hip.child.name, hip.child.body) == ("femur_r_offset", "femur_r")
    assert by_name(model.joints, "ground_pelvis").parent.body == "ground"
    knee = by_name(model.joints, "knee_r")
    assert [a.name for a in knee.axes] == ["rotation1", "rotation2", "rotation3",
                                          "translation1", "translation2", "translation3"]
    t2 = knee.axes[4]
    assert t2.axis == (0.0, 1.0, 0.0) and t2.coordinates == ("knee_angle_r",)
    assert t2.function == SimmSpline(
        x=(-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944),
        y=(-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396))
    assert knee.axes[0].function == LinearFunction(slope=1.0, intercept=0.0)
    assert knee.axes[1].coordinates == () and knee.axes[1].function.value == 0.0
    assert [c.name for c in knee.coordinates] == ["knee_angle_r"]
    assert knee.coordinates[0].range == (-2.0943951, 0.17453293)


def file_joint_order(text):
    return re.findall(r'<CustomJoint name="([^"]+)">', text)


def test_tree_order(model, text):
    assert [j.name for j in model.joints] == file_joint_order(text)  # already a tree order: kept
    placed = {"ground"}
    for joint in model.joints:
        assert joint.parent.body in placed, joint.name
        placed.add(joint.child.body)
    assert placed == {"ground"} | {b.name for b in model.bodies}
    assert model.joints[0].name == "ground_pelvis"


def test_coordinates(model):
    coords = {c.name: c for c in model.coordinates()}
    assert coords["knee_angle_r"].motion == "rotational"  # rotation1 slope 1, translations splines
    assert coords["pelvis_tx"].motion == "translational"
    assert Counter(c.motion for c in coords.values()) == {"rotational": 34, "translational": 3}
    assert {n for n, c in coords.items() if c.locked} == {
        "subtalar_angle_r", "mtp_angle_r", "subtalar_angle_l", "mtp_angle_l",
        "wrist_flex_r", "wrist_dev_r", "wrist_flex_l", "wrist_dev_l"}
    assert all(c.clamped for c in coords.values())
    assert coords["pelvis_ty"].range == (-1.0, 2.0) and coords["pelvis_ty"].default == 0.0
    assert list(coords)[:6] == ["pelvis_tilt", "pelvis_list", "pelvis_rotation",
                                "pelvis_tx", "pelvis_ty", "pelvis_tz"]


def test_muscles(model):
    semimem = by_name(model.muscles, "semimem_r")
    assert semimem.max_isometric_force_N == 1288.0
    assert semimem.optimal_fiber_length_m == 0.08
    assert semimem.tendon_slack_length_m == 0.359
    assert semimem.pennation_angle_at_optimal_rad == 0.26179939
    assert semimem.activation_time_constant_s == 0.01
    assert semimem.deactivation_time_constant_s == 0.04
    assert semimem.max_contraction_velocity == 10.0  # absent in the file: OpenSim's default
    # Thelen curve parameters as in the file (OpenSim's defaults would be 0.04, 0.45, 5, 0.25, 1.4)
    assert (semimem.fmax_tendon_strain, semimem.fmax_muscle_strain, semimem.kshape_active,
            semimem.kshape_passive, semimem.af, semimem.flen) == (0.033, 0.6, 0.5, 4.0, 0.3, 1.8)
    assert [type(p) for p in semimem.path] == [PathPoint, ConditionalPathPoint, PathPoint]
    assert semimem.path[0] == PathPoint("semimem_r-P1", "pelvis", (-0.1192, -0.09747, 0.07151))
    assert semimem.path[1] == ConditionalPathPoint(
        "semimem_r-P2", "tibia_r", (-0.0348, -0.03519, -0.01891), "knee_angle_r",
        (-0.55850536, 0.17453293))
    moving = by_name(by_name(model.muscles, "rect_fem_r").path, "rect_fem_r-P3")
    assert moving.body == "tibia_r"
    assert (moving.x_coordinate, moving.y_coordinate, moving.z_coordinate) == ("knee_angle_r",) * 3
    assert moving.z == SimmSpline(x=(-2.0944, 0.1745), y=(0.0014, 0.0014))
    assert len(moving.x.x) == 17 and moving.x.y[-1] == 0.0573481


def test_markers(model):
    sternum = by_name(model.markers, "Sternum")
    assert (sternum.body, sternum.location_m) == ("torso", (0.1, 0.24, 0.0))
    knee = by_name(model.markers, "R.Knee.Lat")
    assert (knee.body, knee.location_m) == ("femur_r", (0.0, -0.404, 0.05))
    assert knee.source.line == 10801


# --------------------------------------------------------------------------------------------------
# Mutated copies that still read
# --------------------------------------------------------------------------------------------------

def joint_block(text, name):
    """(start, end) of the <CustomJoint name=...> ... </CustomJoint> block."""
    start = text.index(f'<CustomJoint name="{name}">')
    return start, text.index("</CustomJoint>", start) + len("</CustomJoint>")


def write(tmp_path, text, name="model.osim"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_tree_order_whatever_the_file_order(tmp_path, text):
    start, end = joint_block(text, "ground_pelvis")
    moved = text[:start] + text[end:]
    closing = moved.index("</objects>", moved.index("<JointSet"))
    moved = moved[:closing] + text[start:end] + moved[closing:]
    assert file_joint_order(moved)[-1] == "ground_pelvis"
    joints = read_osim(write(tmp_path, moved)).joints
    assert [j.name for j in joints] == file_joint_order(text)


@pytest.mark.parametrize("coefficients, motion", [
    (" 2 0", "coupled"), (" -1 0.5", "rotational"), (" 0.999 0", "coupled")])
def test_motion_follows_the_slope(tmp_path, text, coefficients, motion):
    start, end = joint_block(text, "knee_r")
    block = text[start:end].replace("<coefficients> 1 0</coefficients>",
                                    f"<coefficients>{coefficients}</coefficients>", 1)
    model = read_osim(write(tmp_path, text[:start] + block + text[end:]))
    assert {c.name: c.motion for c in model.coordinates()}["knee_angle_r"] == motion


def without_semimem_activation(text):
    """The file with semimem_r's activation_time_constant removed."""
    return replace_once(text, "<activation_time_constant>0.01</activation_time_constant>", "",
                        after='<Thelen2003Muscle name="semimem_r">')


def test_defaults_block_fills_absent_properties(tmp_path, text):
    """OpenSim takes an absent property from the <defaults> entry of the type, if it has it."""
    in_defaults = "<activation_time_constant>0.01</activation_time_constant>"
    assert text.index(in_defaults) < text.index("</defaults>")
    bad = replace_once(without_semimem_activation(text), in_defaults,
                       "<activation_time_constant>0.02</activation_time_constant>")
    muscles = read_osim(write(tmp_path, bad)).muscles
    assert by_name(muscles, "semimem_r").activation_time_constant_s == 0.02
    assert {m.activation_time_constant_s for m in muscles if m.name != "semimem_r"} == {0.01}
    bad = replace_once(without_semimem_activation(text), in_defaults, "")
    muscles = read_osim(write(tmp_path, bad)).muscles
    assert by_name(muscles, "semimem_r").activation_time_constant_s == 0.015  # OpenSim's own
    bad = replace_once(text, "<Flen>1.8</Flen>",
                       "<Flen>1.8</Flen><max_contraction_velocity>8</max_contraction_velocity>")
    assert {m.max_contraction_velocity for m in read_osim(write(tmp_path, bad)).muscles} == {8.0}


def test_defaults_entry_for_a_read_type(tmp_path, text):
    entry = '<Coordinate name="default"><range>-1 1</range></Coordinate>'
    bad = replace_once(text, "<defaults>", f"<defaults>{entry}")
    refused(tmp_path, bad, entry, "<Coordinate>",
            r"a <defaults> entry for this type is not supported")


# --------------------------------------------------------------------------------------------------
# Bad files
# --------------------------------------------------------------------------------------------------

def replace_once(text, old, new, after=None):
    """Replace the first `old` (after the first `after`, if given)."""
    start = text.index(after) if after else 0
    at = text.index(old, start)
    return text[:at] + new + text[at + len(old):]


def line_of(text, needle):
    return text[:text.index(needle)].count("\n") + 1


def refused(tmp_path, mutated, needle, head, what):
    """read_osim must raise naming the file, the line of `needle`, `head` and `what`."""
    path = write(tmp_path, mutated)
    expected = f"{path} line {line_of(mutated, needle)}: {head}: "
    with pytest.raises(OsimFileError) as info:
        read_osim(path)
    message = str(info.value)
    assert message.startswith(expected), message
    assert re.search(what, message), message


def test_missing_body(tmp_path, text):
    bad = replace_once(text, "<socket_parent>/bodyset/femur_r<", "<socket_parent>/bodyset/femur_x<")
    refused(tmp_path, bad, "/bodyset/femur_x",
            "<socket_parent> in PhysicalOffsetFrame 'femur_r_offset' of CustomJoint 'hip_r'",
            "no body 'femur_x' in the BodySet")


def test_unknown_function(tmp_path, text):
    start = text.index('<SimmSpline name="function">')  # knee_r translation1
    end = text.index("</SimmSpline>", start)
    bad = (text[:start] + '<PiecewiseLinearFunction name="function">' + text[start + 28:end]
           + "</PiecewiseLinearFunction>" + text[end + 13:])
    refused(tmp_path, bad, "<PiecewiseLinearFunction",
            "<PiecewiseLinearFunction> in TransformAxis 'translation1' of CustomJoint 'knee_r'",
            r"function type not supported \(supported: Constant, LinearFunction, SimmSpline, "
            r"MultiplierFunction\)")


def test_multiplier_function_is_its_scaled_inner_function(tmp_path, text, model):
    """OpenSim's scale tool wraps joint functions in MultiplierFunction: the knee_r translation1
    spline wrapped with scale 2 reads as the spline with doubled values (and nothing else changes)."""
    start = text.index('<SimmSpline name="function">')  # knee_r translation1
    end = text.index("</SimmSpline>", start) + len("</SimmSpline>")
    spline = text[start:end].replace(' name="function"', "")
    wrapped = (text[:start] + '<MultiplierFunction name="function"><function>' + spline
               + "</function><scale>2</scale></MultiplierFunction>" + text[end:])
    plain = {j.name: j for j in model.joints}
    scaled = {j.name: j for j in read_osim(write(tmp_path, wrapped)).joints}
    before = next(a for a in plain["knee_r"].axes if a.name == "translation1").function
    after = next(a for a in scaled["knee_r"].axes if a.name == "translation1").function
    assert after.x == before.x
    assert after.y == tuple(2 * v for v in before.y) and any(v != 0 for v in before.y)
    assert {n: j.axes for n, j in scaled.items() if n != "knee_r"} == {n: j.axes for n, j in plain.items()
                                                                      if n != "knee_r"}


@pytest.mark.parametrize("value, what", [
    ("3.70.75", "malformed number '3.70.75'"), ("nan", "malformed number 'nan'"),
    ("inf", "malformed number 'inf'"), ("1e999", "number out of range '1e999'"),
    ("3_7", "malformed number '3_7'"), ("", "expected 1 number, found 0")])
def test_malformed_number(tmp_path, text, value, what):
    bad = text.replace("<mass>3.7075</mass>", f"<mass>{value}</mass>")
    refused(tmp_path, bad, f"<mass>{value}</mass>", "<mass> in Body 'tibia_r'", re.escape(what))


@pytest.mark.parametrize("old, new, head, what", [
    ("<mass_center>0 -0.1867 0<", "<mass_center>0 -0.1867<", "<mass_center> in Body 'tibia_r'",
     "expected 3 numbers, found 2"),
    ("<inertia>0.0504 0.0051000000000000004 0.0511 0 0 0<", "<inertia>0.0504 0.0051 0.0511 0 0<",
     "<inertia> in Body 'tibia_r'", "expected 6 numbers, found 5"),
    ("<coefficients> 1 0</coefficients>", "<coefficients> 1</coefficients>",
     "<coefficients> in TransformAxis 'rotation1' of CustomJoint 'ground_pelvis'",
     "expected 2 numbers, found 1"),
    ("<y> -0.4226 -0.4082 -0.399 ", "<y> -0.4082 -0.399 ",
     "<y> in TransformAxis 'translation2' of CustomJoint 'knee_r'",
     r"expected 7 numbers \(as in <x>\), found 6"),
])
def test_wrong_component_count(tmp_path, text, old, new, head, what):
    refused(tmp_path, replace_once(text, old, new), new, head, what)


def test_wrap_object(tmp_path, text):
    cylinder = '<WrapCylinder name="femur_cyl"><radius>0.02</radius></WrapCylinder>'
    bad = replace_once(text, "<objects />", f"<objects>{cylinder}</objects>",
                       after='<Body name="femur_r">')
    refused(tmp_path, bad, cylinder, "<WrapCylinder> 'femur_cyl' in Body 'femur_r'",
            "wrap objects are not supported yet")


def test_path_wrap(tmp_path, text):
    wrap = '<PathWrap name="semimem_wrap"><wrap_object>cyl</wrap_object></PathWrap>'
    bad = replace_once(text, "<PathWrapSet>\n\t\t\t\t\t\t\t<objects />",
                       f"<PathWrapSet><objects>{wrap}</objects>", after='"semimem_r"')
    refused(tmp_path, bad, wrap, "<PathWrap> 'semimem_wrap' in Thelen2003Muscle 'semimem_r'",
            "path wrapping is not supported yet")


def test_unsupported_joint(tmp_path, text):
    start, end = joint_block(text, "knee_r")
    block = text[start:end].replace("CustomJoint", "PinJoint")
    bad = text[:start] + block + text[end:]
    refused(tmp_path, bad, '<PinJoint name="knee_r">', "<PinJoint> 'knee_r'",
            r"joint type not supported \(supported: CustomJoint, WeldJoint\)")


def test_unsupported_force(tmp_path, text):
    actuator = ('<CoordinateActuator name="elbow_r_torque"><coordinate>elbow_flex_r</coordinate>'
                '<optimal_force>100</optimal_force></CoordinateActuator>')
    bad = replace_once(text, "<objects>", f"<objects>{actuator}", after="<ForceSet")
    refused(tmp_path, bad, actuator, "<CoordinateActuator> 'elbow_r_torque'",
            r"force type not supported \(supported: Thelen2003Muscle\)")


def test_constraint(tmp_path, text):
    constraint = '<CoordinateCouplerConstraint name="couple"></CoordinateCouplerConstraint>'
    bad = replace_once(text, "<objects />", f"<objects>{constraint}</objects>",
                       after="<ConstraintSet")
    refused(tmp_path, bad, constraint, "<CoordinateCouplerConstraint> 'couple'",
            "constraints are not supported")


def test_two_coordinates_on_one_axis(tmp_path, text):
    old = "<coordinates>knee_angle_r</coordinates>"  # first: knee_r rotation1
    new = "<coordinates>knee_angle_r ankle_angle_r</coordinates>"
    refused(tmp_path, replace_once(text, old, new), new,
            "<coordinates> in TransformAxis 'rotation1' of CustomJoint 'knee_r'",
            "more than one is not supported")


def test_prescribed_coordinate(tmp_path, text):
    new = "<prescribed_function /><prescribed>true</prescribed>"
    knee = '<Coordinate name="knee_angle_r">'
    bad = replace_once(text, "<prescribed_function />", new, after=knee)
    refused(tmp_path, bad, new, "<prescribed> in Coordinate 'knee_angle_r' of CustomJoint 'knee_r'",
            "prescribed coordinates are not supported")


def test_spline_knots_not_increasing(tmp_path, text):
    new = "<x> -1.22173 -2.0944 -0.523599"
    bad = replace_once(text, "<x> -2.0944 -1.22173 -0.523599", new)
    refused(tmp_path, bad, new, "<x> in TransformAxis 'translation2' of CustomJoint 'knee_r'",
            "knots not strictly increasing")


def test_coordinate_order_differs_from_transform(tmp_path, text):
    start, end = joint_block(text, "ground_pelvis")
    block = (text[start:end].replace("<coordinates>pelvis_tilt<", "<coordinates>@<")
             .replace("<coordinates>pelvis_list<", "<coordinates>pelvis_tilt<")
             .replace("<coordinates>@<", "<coordinates>pelvis_list<"))
    bad = text[:start] + block + text[end:]
    refused(tmp_path, bad, "<coordinates>\n", "<coordinates> in CustomJoint 'ground_pelvis'",
            "coordinates listed as pelvis_tilt, pelvis_list, .* but used by the SpatialTransform in"
            " the order pelvis_list, pelvis_tilt, ")


def test_parent_and_child_on_one_body(tmp_path, text):
    start, end = joint_block(text, "hip_r")
    block = text[start:end].replace("/bodyset/femur_r", "/bodyset/pelvis")
    refused(tmp_path, text[:start] + block + text[end:], '<CustomJoint name="hip_r">',
            "<CustomJoint> 'hip_r'", "parent and child frames both on 'pelvis'")


def test_unresolvable_coordinate(tmp_path, text):
    old = "<socket_coordinate>/jointset/knee_r/knee_angle_r<"
    new = "<socket_coordinate>/jointset/knee_r/knee_angle_x<"
    refused(tmp_path, replace_once(text, old, new, after='"semimem_r-P2"'), new,
            "<socket_coordinate> in ConditionalPathPoint 'semimem_r-P2' of Thelen2003Muscle"
            " 'semimem_r'", "cannot resolve coordinate '/jointset/knee_r/knee_angle_x'")


def test_unknown_frame(tmp_path, text):
    new = "<socket_child_frame>tibia_offset</socket_child_frame>"
    bad = replace_once(text, "<socket_child_frame>tibia_r_offset</socket_child_frame>", new)
    refused(tmp_path, bad, new, "<socket_child_frame> in CustomJoint 'knee_r'",
            "no frame 'tibia_offset' in this joint's <frames>")


def test_two_joints_on_one_child(tmp_path, text):
    start, end = joint_block(text, "knee_l")
    block = text[start:end].replace("/bodyset/tibia_l", "/bodyset/tibia_r")
    refused(tmp_path, text[:start] + block + text[end:], '<CustomJoint name="knee_l">',
            "<CustomJoint> 'knee_l'", "body 'tibia_r' is already the child of joint 'knee_r'")


def test_loop(tmp_path, text):
    start, end = joint_block(text, "ground_pelvis")
    block = text[start:end].replace("<socket_parent>/ground<", "<socket_parent>/bodyset/femur_r<")
    refused(tmp_path, text[:start] + block + text[end:], '<CustomJoint name="ground_pelvis">',
            "<CustomJoint> 'ground_pelvis'", "not connected to ground.*loop")


def test_body_without_joint(tmp_path, text):
    body = '<Body name="extra"><mass>1</mass></Body>'
    bad = replace_once(text, "<objects>", f"<objects>{body}", after="<BodySet")
    refused(tmp_path, bad, body, "<Body> 'extra'", "no joint connects this body")


def test_unknown_element(tmp_path, text):
    bad = text.replace("<mass>3.7075</mass>", "<mass>3.7075</mass><density>1000</density>")
    refused(tmp_path, bad, "<density>", "<density> in Body 'tibia_r'", "element not supported")


def test_opensim3_version(tmp_path, text):
    bad = text.replace('<OpenSimDocument Version="40000">', '<OpenSimDocument Version="30000">')
    refused(tmp_path, bad, "<OpenSimDocument", "<OpenSimDocument>",
            "Version 30000 is an OpenSim 3 .*Version 40000 or later")


def test_opensim3_joint_in_body(tmp_path, text):
    bad = text.replace("<mass>3.7075</mass>", "<mass>3.7075</mass><Joint />")
    refused(tmp_path, bad, "<Joint />", "<Joint> in Body 'tibia_r'", "OpenSim 3 layout")


def test_no_model(tmp_path):
    document = '<?xml version="1.0"?>\n<OpenSimDocument Version="40000">\n</OpenSimDocument>'
    refused(tmp_path, document,
            "<OpenSimDocument", "<OpenSimDocument>", r"expected one <Model>, found 0")


def test_two_models(tmp_path, text):
    start, end = text.index("<Model "), text.index("</Model>") + len("</Model>")
    bad = text[:end] + text[start:end] + text[end:]
    refused(tmp_path, bad, "<OpenSimDocument", "<OpenSimDocument>",
            r"expected one <Model>, found 2")


@pytest.mark.parametrize("content, what", [
    ("this is not an osim file\n", "line 1: not a well-formed XML file"),
    ("", "empty file"),
    ("  \n\n", "empty file"),
])
def test_not_xml(tmp_path, content, what):
    path = write(tmp_path, content)
    with pytest.raises(OsimFileError, match=f"^{re.escape(str(path))}.*{what}"):
        read_osim(path)


def test_truncated(tmp_path, text):
    path = write(tmp_path, text[:len(text) // 2])
    pattern = rf"^{re.escape(str(path))} line \d+: not a well-formed"
    with pytest.raises(OsimFileError, match=pattern):
        read_osim(path)


def test_missing_file(tmp_path):
    with pytest.raises(OsimFileError, match="nothing.osim: cannot read the file"):
        read_osim(tmp_path / "nothing.osim")


@pytest.mark.skipif(not GAIT2392.exists(), reason="shared Gait2392 model not present")
def test_gait2392_muscles_are_refused_and_its_skeleton_is_read():
    """Gait2392 as scaled for subject01: its muscles are Millard2012EquilibriumMuscle (refused); without
    the ForceSet its 12 joints (scaled with MultiplierFunction) and 39 markers are read."""
    with pytest.raises(OsimFileError, match=(
            r"subject01.osim line 2453: <Millard2012EquilibriumMuscle> 'glut_med1_r': force type not"
            r" supported")):
        read_osim(GAIT2392)
    skeleton = read_osim(GAIT2392, forces=False)
    assert skeleton.muscles == () and len(skeleton.markers) == 39
    assert [j.name for j in skeleton.joints][:4] == ["ground_pelvis", "hip_r", "knee_r", "ankle_r"]
