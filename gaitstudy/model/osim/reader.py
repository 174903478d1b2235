"""Read an OpenSim 4 model file (.osim) into the frozen dataclasses of `elements.py`.

`read_osim(path)` returns an `OsimModel` or raises `OsimFileError`, whose message names the file,
the line, the element (tag and name, and the named elements it sits in) and what is wrong.
`read_osim(path, forces=False)` reads the skeleton and markers only: the ForceSet is not read (the
model comes back without muscles), for kinematics of a model whose muscles this reader does not
know (e.g. the joint centres of an inverse-kinematics result).

What is read (units SI, as in the file):
- Ground, gravity (m/s², OpenSim's default (0, -9.80665, 0) if absent);
- BodySet: Body mass (kg, required: OpenSim's default is NaN), mass_center (m), inertia (kg m²,
  Ixx Iyy Izz Ixy Ixz Iyz about the mass centre); the last two default to zero as in OpenSim;
- JointSet: CustomJoint and WeldJoint, their PhysicalOffsetFrames (`<frames>`), coordinates and the
  six TransformAxis of a CustomJoint; joints come out in tree order (see `_tree_order`);
- ForceSet: Thelen2003Muscle with a GeometryPath of PathPoint, ConditionalPathPoint and
  MovingPathPoint;
- MarkerSet: Marker.

Defaults for absent optional properties are OpenSim 4's (the constructProperties of each class,
unchanged from 4.0 to 4.5): Coordinate default_value 0, range (-10, 10), clamped and locked false;
offset frame translation and orientation 0; station and path point location 0; MovingPathPoint
x/y/z_location Constant(0); TransformAxis function Constant(0); Thelen2003Muscle see `_THELEN`.
The model's <defaults> block replaces these defaults for its types, as in OpenSim; it is honoured
for Thelen2003Muscle and refused for the other types read here (see `_read_defaults`).

Coordinate motion, as OpenSim 4 decides it (CustomJoint::constructCoordinates): the six axes are
visited in the order rotation1-3, translation1-3; each axis that lists the coordinate and whose
function is a LinearFunction of slope exactly 1 or -1 sets the motion to rotational (rotation axis)
or translational (translation axis), the last such axis winning; an axis with any other function
makes the motion coupled only if no such axis came before it. So a coordinate is coupled only when
it drives no axis directly: knee_angle_r (rotation1 with slope 1, knee translations as SimmSplines
of it) is rotational.

MultiplierFunction (scale x function, as OpenSim's scale tool writes) is read as its inner function
with scaled values (exact: Constant, LinearFunction and SimmSpline are linear in their values).

Refused with an error, because reading past them would change the model: other joint types, other
functions (e.g. PiecewiseLinearFunction), every force other than
Thelen2003Muscle (CoordinateActuator included: the study adds its own actuators), wrap objects and
path wraps (not supported yet), constraints, contact geometry, components, prescribed coordinates,
TransformAxis with more than one coordinate, Thelen2003Muscle settings other than OpenSim's
defaults for ignore_tendon_compliance, ignore_activation_dynamics, appliesForce,
fv_linear_extrap_threshold, maximum_pennation_angle and minimum_activation, and any element this
reader does not know. Also refused: OpenSim 3 files (Version before 40000), a missing, empty or
non-XML file and a file without <Model>.

Ignored: geometry and appearance (FrameGeometry, attached_geometry, Appearance), <defaults> entries
for types not read, credits, publications, ControllerSet and ProbeSet (controls and outputs are the
study's), marker `fixed` (scaling only), coordinate default_speed_value and muscle
default_activation / default_fiber_length (initial states), muscle min_control / max_control and
optimal_force (unused by muscles), object groups.
"""
from __future__ import annotations

import heapq
import math
import re
from collections.abc import Callable, Collection
from pathlib import Path

from lxml import etree

from gaitstudy.model.osim.elements import (
    AnyPathPoint,
    Body,
    ConditionalPathPoint,
    Constant,
    Coordinate,
    Frame,
    Function,
    Joint,
    LinearFunction,
    Marker,
    MovingPathPoint,
    Muscle,
    OsimModel,
    PathPoint,
    SimmSpline,
    Source,
    TransformAxis,
    Vec3,
)

__all__ = ["OsimFileError", "read_osim"]

Element = etree._Element

MIN_VERSION = 40000  # OpenSim 4.0; earlier documents are OpenSim 3 (or older) files
AXIS_NAMES = ("rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3")
FUNCTIONS = ("Constant", "LinearFunction", "SimmSpline", "MultiplierFunction")
JOINTS = ("CustomJoint", "WeldJoint")
FORCES = ("Thelen2003Muscle",)
PATH_POINTS = ("PathPoint", "ConditionalPathPoint", "MovingPathPoint")

# Elements that only draw the model; skipped wherever they occur.
_VISUAL = frozenset({"FrameGeometry", "attached_geometry", "Appearance"})
# Name attributes that repeat the property's name (OpenSim writes <SimmSpline name="function">,
# <GeometryPath name="geometrypath">): left out of error messages.
_PROPERTY_NAMES = frozenset({"function", "path", "frame_geometry", "default"})
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_ZERO: Vec3 = (0.0, 0.0, 0.0)
_COLLINEAR_TOL = 1e-5  # OpenSim's CustomJoint test for collinear axes (norm of the cross product)

# Thelen2003Muscle property -> (Muscle field, OpenSim 4 default used when the property is absent:
# Muscle::constructProperties for the first five, Thelen2003Muscle::constructProperties for the
# rest).
_THELEN = {
    "max_isometric_force": ("max_isometric_force_N", 1000.0),
    "optimal_fiber_length": ("optimal_fiber_length_m", 0.1),
    "tendon_slack_length": ("tendon_slack_length_m", 0.2),
    "pennation_angle_at_optimal": ("pennation_angle_at_optimal_rad", 0.0),
    "max_contraction_velocity": ("max_contraction_velocity", 10.0),
    "activation_time_constant": ("activation_time_constant_s", 0.015),
    "deactivation_time_constant": ("deactivation_time_constant_s", 0.050),
    "FmaxTendonStrain": ("fmax_tendon_strain", 0.04),
    "FmaxMuscleStrain": ("fmax_muscle_strain", 0.6),
    "KshapeActive": ("kshape_active", 0.45),
    "KshapePassive": ("kshape_passive", 5.0),
    "Af": ("af", 0.25),
    "Flen": ("flen", 1.4),
}
# Thelen2003Muscle settings accepted only at OpenSim's default value (the dataclass has no field).
_THELEN_FIXED_NUMBERS = {
    "fv_linear_extrap_threshold": 0.95,
    "maximum_pennation_angle": math.acos(0.1),
    "minimum_activation": 0.01,
}
_THELEN_FIXED_FLAGS = {"ignore_tendon_compliance": False, "ignore_activation_dynamics": False,
                       "appliesForce": True}
# Types read here whose <defaults> entry (see `_read_defaults`) is refused.
_DEFAULTS_REFUSED = frozenset({
    "Body", "Ground", "PhysicalOffsetFrame", *JOINTS, "Coordinate", "SpatialTransform",
    "TransformAxis", *FUNCTIONS, "GeometryPath", *PATH_POINTS, "Marker"})
_THELEN_IGNORED = ("min_control", "max_control", "optimal_force", "default_activation",
                   "default_fiber_length")


class OsimFileError(ValueError):
    """A model file that cannot be read, or holds something this reader does not support."""


# --------------------------------------------------------------------------------------------------
# Errors and plain values
# --------------------------------------------------------------------------------------------------

def _label(el: Element) -> str:
    """`Tag 'name'`, or `Tag` when the element has no meaningful name."""
    name = el.get("name")
    if name and name.lower() != str(el.tag).lower() and name not in _PROPERTY_NAMES:
        return f"{el.tag} '{name}'"
    return str(el.tag)


def _describe(el: Element) -> str:
    """`<Tag> 'name' in Owner 'a' of Owner 'b'`: the element and its two nearest named owners."""
    label = _label(el)
    text = f"<{el.tag}>" + label[len(str(el.tag)):]
    owners = []
    for ancestor in el.iterancestors():
        if ancestor.tag in ("Model", "OpenSimDocument") or len(owners) == 2:
            break
        if _label(ancestor) != ancestor.tag:
            owners.append(_label(ancestor))
    return text + (" in " + " of ".join(owners) if owners else "")


def _error(path: str, el: Element, what: str) -> OsimFileError:
    return OsimFileError(f"{path} line {el.sourceline}: {_describe(el)}: {what}")


def _children(el: Element) -> list[Element]:
    """Element children only (comments and processing instructions are dropped)."""
    return [child for child in el if isinstance(child.tag, str)]


def _text(path: str, el: Element) -> str:
    if _children(el):
        raise _error(path, el, "expected a value, found elements inside")
    return (el.text or "").strip()


def _numbers(path: str, el: Element, count: int | None = None) -> tuple[float, ...]:
    """Whitespace-separated decimal numbers, all finite; exactly `count` of them if given."""
    tokens = _text(path, el).split()
    if count is not None and len(tokens) != count:
        raise _error(path, el, f"expected {count} number{'s' * (count > 1)}, found {len(tokens)}")
    values = []
    for token in tokens:
        if not _NUMBER.fullmatch(token):
            raise _error(path, el, f"malformed number {token!r}")
        value = float(token)
        if not math.isfinite(value):
            raise _error(path, el, f"number out of range {token!r}")
        values.append(value)
    return tuple(values)


def _number(path: str, el: Element) -> float:
    return _numbers(path, el, 1)[0]


def _vec3(path: str, el: Element) -> Vec3:
    x, y, z = _numbers(path, el, 3)
    return (x, y, z)


def _flag(path: str, el: Element) -> bool:
    text = _text(path, el).lower()
    if text not in ("true", "false"):
        raise _error(path, el, f"expected true or false, found {text!r}")
    return text == "true"


def _string(path: str, el: Element) -> str:
    text = _text(path, el)
    if not text:
        raise _error(path, el, "empty")
    return text


def _source(path: str, el: Element) -> Source:
    return Source(path=path, line=el.sourceline)


# --------------------------------------------------------------------------------------------------
# Properties and sets
# --------------------------------------------------------------------------------------------------

def _properties(path: str, el: Element, known: Collection[str],
                ignored: Collection[str] = ()) -> dict[str, Element]:
    """The children of `el` by property name. An object property may be written as
    `<Type name="property">`; it is then filed under its name. Visual elements and `ignored` tags
    are skipped; a duplicate or an element outside `known` is an error."""
    props: dict[str, Element] = {}
    for child in _children(el):
        tag = child.tag
        key = tag if tag in known or tag in ignored else child.get("name")
        if tag in _VISUAL or key in ignored:
            continue
        if key not in known:
            expected = ", ".join(sorted(known)) or "nothing"
            raise _error(path, child, f"element not supported here (this reader reads: {expected})")
        if key in props:
            raise _error(path, child, f"<{key}> given twice")
        props[key] = child
    return props


def _required(path: str, owner: Element, props: dict[str, Element], key: str) -> Element:
    if key not in props:
        raise _error(path, owner, f"<{key}> missing")
    return props[key]


def _members(path: str, set_el: Element) -> list[Element]:
    """The objects of an OpenSim Set (`<objects>`; `<groups>` only name subsets and are ignored)."""
    props = _properties(path, set_el, ("objects", "groups"))
    return _children(props["objects"]) if "objects" in props else []


def _require_empty(path: str, props: dict[str, Element], key: str, what: str) -> None:
    """A Set (`<objects>`) or list property (children directly) that must be empty."""
    if key not in props:
        return
    el = props[key]
    members = _members(path, el) if key[:1].isupper() else _children(el)
    if members:
        raise _error(path, members[0], what)


def _no_wrap_objects(path: str, props: dict[str, Element]) -> None:
    _require_empty(path, props, "WrapObjectSet", "wrap objects are not supported yet")


def _no_components(path: str, props: dict[str, Element]) -> None:
    _require_empty(path, props, "components", "sub-components are not supported")


def _vec3_or_zero(path: str, props: dict[str, Element], key: str) -> Vec3:
    return _vec3(path, props[key]) if key in props else _ZERO


# --------------------------------------------------------------------------------------------------
# Socket paths
# --------------------------------------------------------------------------------------------------

def _resolve_body(path: str, el: Element, bodies: Collection[str]) -> str:
    """A socket naming a body frame: `/bodyset/NAME` -> NAME, `/ground` -> "ground"."""
    text = _string(path, el)
    if text == "/ground":
        return "ground"
    if text.startswith("/bodyset/") and text.count("/") == 2:
        name = text[len("/bodyset/"):]
        if name in bodies:
            return name
        raise _error(path, el, f"no body '{name}' in the BodySet")
    raise _error(path, el, f"cannot resolve frame {text!r} (supported: /bodyset/NAME, /ground)")


def _resolve_coordinate(path: str, el: Element, coordinates: dict[str, str]) -> str:
    """A socket naming a coordinate: `/jointset/JOINT/COORD` -> COORD."""
    text = _string(path, el)
    if text not in coordinates:
        raise _error(path, el, f"cannot resolve coordinate {text!r} (expected /jointset/JOINT/COORD"
                               " of a coordinate of that joint)")
    return coordinates[text]


# --------------------------------------------------------------------------------------------------
# Functions
# --------------------------------------------------------------------------------------------------

def _function_property(path: str, el: Element, key: str) -> Function:
    """An object property holding a function, written `<key><Type/></key>` or `<Type name=key>`."""
    if el.tag == key:
        inner = _children(el)
        if len(inner) != 1:
            raise _error(path, el, f"expected one function, found {len(inner)}")
        el = inner[0]
    return _read_function(path, el)


def _read_function(path: str, el: Element) -> Function:
    """Constant (value), LinearFunction (coefficients: slope intercept), SimmSpline (knots x, y;
    at least two, x strictly increasing) or MultiplierFunction (scale times one of these, which
    OpenSim's scaling writes): read as the inner function with its values scaled, which is exact
    because each of the three is linear in its values (a SimmSpline's coefficients are linear in y)."""
    if el.tag == "MultiplierFunction":
        props = _properties(path, el, ("function", "scale"))
        inner = _function_property(path, _required(path, el, props, "function"), "function")
        return _scaled(inner, _number(path, _required(path, el, props, "scale")))
    if el.tag == "Constant":
        props = _properties(path, el, ("value",))
        return Constant(_number(path, _required(path, el, props, "value")))
    if el.tag == "LinearFunction":
        props = _properties(path, el, ("coefficients",))
        slope, intercept = _numbers(path, _required(path, el, props, "coefficients"), 2)
        return LinearFunction(slope=slope, intercept=intercept)
    if el.tag == "SimmSpline":
        props = _properties(path, el, ("x", "y"))
        x = _numbers(path, _required(path, el, props, "x"))
        y = _numbers(path, _required(path, el, props, "y"))
        if len(x) < 2:
            raise _error(path, props["x"], f"a SimmSpline needs at least 2 knots, found {len(x)}")
        if len(y) != len(x):
            raise _error(path, props["y"], f"expected {len(x)} numbers (as in <x>), found {len(y)}")
        if any(b <= a for a, b in zip(x, x[1:])):
            raise _error(path, props["x"], "knots not strictly increasing")
        return SimmSpline(x=x, y=y)
    raise _error(path, el, f"function type not supported (supported: {', '.join(FUNCTIONS)})")


def _scaled(function: Function, scale: float) -> Function:
    """scale x function, of the same type."""
    if isinstance(function, Constant):
        return Constant(function.value * scale)
    if isinstance(function, LinearFunction):
        return LinearFunction(slope=function.slope * scale, intercept=function.intercept * scale)
    return SimmSpline(x=function.x, y=tuple(v * scale for v in function.y))


# --------------------------------------------------------------------------------------------------
# Bodies and ground
# --------------------------------------------------------------------------------------------------

def _read_ground(path: str, el: Element) -> None:
    """Ground carries nothing but visuals; wrap objects on it are refused."""
    props = _properties(path, el, ("WrapObjectSet", "components"))
    _no_wrap_objects(path, props)
    _no_components(path, props)


def _read_body(path: str, el: Element) -> Body:
    """Mass (kg), mass centre (m, body frame), inertia (kg m², about the mass centre)."""
    for child in _children(el):
        if child.tag == "Joint":
            raise _error(path, child, "a joint inside a body is the OpenSim 3 layout; open and save"
                                      " the model in OpenSim 4 to convert it")
    props = _properties(path, el, ("mass", "mass_center", "inertia", "WrapObjectSet", "components"))
    _no_wrap_objects(path, props)
    _no_components(path, props)
    mass = _number(path, _required(path, el, props, "mass"))
    if mass < 0:
        raise _error(path, props["mass"], f"negative mass {mass}")
    inertia = _numbers(path, props["inertia"], 6) if "inertia" in props else (0.0,) * 6
    return Body(name=_name(path, el), mass_kg=mass,
                mass_center_m=_vec3_or_zero(path, props, "mass_center"),
                inertia_kg_m2=inertia, source=_source(path, el))  # type: ignore[arg-type]


def _name(path: str, el: Element) -> str:
    name = (el.get("name") or "").strip()
    if not name:
        raise _error(path, el, "no name attribute")
    return name


# --------------------------------------------------------------------------------------------------
# Joints
# --------------------------------------------------------------------------------------------------

def _read_offset_frame(path: str, el: Element, bodies: Collection[str]) -> Frame:
    """A PhysicalOffsetFrame fixed on a body or ground: translation (m), orientation (rad)."""
    if el.tag != "PhysicalOffsetFrame":
        raise _error(path, el, "frame type not supported (supported: PhysicalOffsetFrame)")
    props = _properties(path, el, ("socket_parent", "translation", "orientation", "WrapObjectSet",
                                   "components"))
    _no_wrap_objects(path, props)
    _no_components(path, props)
    body = _resolve_body(path, _required(path, el, props, "socket_parent"), bodies)
    return Frame(name=_name(path, el), body=body,
                 translation_m=_vec3_or_zero(path, props, "translation"),
                 orientation_rad=_vec3_or_zero(path, props, "orientation"))


def _resolve_frame(path: str, el: Element, frames: dict[str, Frame],
                   bodies: Collection[str]) -> Frame:
    """A joint's socket_parent_frame / socket_child_frame: one of the joint's own frames (by name),
    or a body or ground directly (an offset frame with zero offset)."""
    text = _string(path, el)
    if text in frames:
        return frames[text]
    if text.startswith("/"):
        body = _resolve_body(path, el, bodies)
        return Frame(name=body, body=body, translation_m=_ZERO, orientation_rad=_ZERO)
    raise _error(path, el, f"no frame '{text}' in this joint's <frames>"
                           " (nor /bodyset/NAME, /ground)")


def _read_coordinate(path: str, el: Element, motion: str) -> Coordinate:
    """Default value, range (rad or m), clamped, locked; `motion` comes from the joint."""
    props = _properties(
        path, el,
        ("default_value", "range", "clamped", "locked", "prescribed"),
        # initial speed only; prescribed_function acts only when prescribed is true (refused);
        # is_free_to_satisfy_constraints matters only with constraints (refused).
        ignored=("default_speed_value", "prescribed_function", "is_free_to_satisfy_constraints"),
    )
    if "prescribed" in props and _flag(path, props["prescribed"]):
        raise _error(path, props["prescribed"], "prescribed coordinates are not supported")
    low, high = _numbers(path, props["range"], 2) if "range" in props else (-10.0, 10.0)
    if low > high:
        raise _error(path, props["range"], f"range minimum {low} above maximum {high}")
    return Coordinate(
        name=_name(path, el),
        default=_number(path, props["default_value"]) if "default_value" in props else 0.0,
        range=(low, high),
        locked=_flag(path, props["locked"]) if "locked" in props else False,
        clamped=_flag(path, props["clamped"]) if "clamped" in props else False,
        motion=motion,  # type: ignore[arg-type]
        source=_source(path, el),
    )


def _read_transform_axis(path: str, el: Element) -> TransformAxis:
    """Axis (normalised, as Simbody does), at most one coordinate, and its function."""
    props = _properties(path, el, ("coordinates", "axis", "function"))
    names = tuple(_text(path, props["coordinates"]).split()) if "coordinates" in props else ()
    if len(names) > 1:
        raise _error(path, props["coordinates"],
                     f"{len(names)} coordinates; a TransformAxis with more than one is not"
                     " supported")
    axis_el = _required(path, el, props, "axis")
    axis = _vec3(path, axis_el)
    norm = math.sqrt(sum(a * a for a in axis))
    if norm == 0.0:
        raise _error(path, axis_el, "zero axis")
    function = _function_property(path, props["function"], "function") \
        if "function" in props else Constant(0.0)
    unit = (axis[0] / norm, axis[1] / norm, axis[2] / norm)
    return TransformAxis(name=_name(path, el), axis=unit, coordinates=names, function=function)


def _read_spatial_transform(path: str, el: Element) -> tuple[TransformAxis, ...]:
    """Exactly the six TransformAxis rotation1-3, translation1-3, in that order; neither the three
    rotation axes nor the three translation axes may be collinear (as OpenSim checks)."""
    children = _children(el)
    for child in children:
        if child.tag != "TransformAxis":
            raise _error(path, child, "expected <TransformAxis>")
    names = tuple(child.get("name") for child in children)
    if names != AXIS_NAMES:
        raise _error(path, el, f"expected TransformAxis {', '.join(AXIS_NAMES)} in this order,"
                               f" found {', '.join(str(n) for n in names) or 'none'}")
    axes = tuple(_read_transform_axis(path, child) for child in children)
    for start in (0, 3):
        for i, j in ((0, 1), (0, 2), (1, 2)):
            a, b = axes[start + i].axis, axes[start + j].axis
            cross = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0])
            if math.sqrt(sum(c * c for c in cross)) < _COLLINEAR_TOL:
                raise _error(path, children[start + j],
                             f"axis collinear with {AXIS_NAMES[start + i]}")
    return axes


def _motion(name: str, axes: tuple[TransformAxis, ...]) -> str:
    """OpenSim 4's motion type of a coordinate of a CustomJoint (rule in the module docstring)."""
    motion = None
    for index, axis in enumerate(axes):
        if name not in axis.coordinates:
            continue
        f = axis.function
        if isinstance(f, LinearFunction) and f.slope in (1.0, -1.0):
            motion = "rotational" if index < 3 else "translational"
        elif motion is None:
            motion = "coupled"
    return motion or "coupled"


def _joint_coordinates(path: str, el: Element, props: dict[str, Element],
                       axes: tuple[TransformAxis, ...]) -> tuple[Coordinate, ...]:
    """The joint's coordinates, checked against the SpatialTransform: each declared once, each
    used by an axis and each used one declared, in the order of first use (OpenSim 4.4 and later
    reorder coordinates to that order, earlier versions keep the file's, so a file where they
    differ is ambiguous and refused)."""
    elements = _children(props["coordinates"]) if "coordinates" in props else []
    for coord_el in elements:
        if coord_el.tag != "Coordinate":
            raise _error(path, coord_el, "expected <Coordinate>")
    declared = [_name(path, c) for c in elements]
    used: list[str] = []
    for axis in axes:
        used.extend(n for n in axis.coordinates if n not in used)
    for coord_el, name in zip(elements, declared):
        if declared.count(name) > 1:
            raise _error(path, coord_el, "coordinate declared twice in this joint")
        if name not in used:
            raise _error(path, coord_el, "coordinate not used by any TransformAxis")
    for name in used:
        if name not in declared:
            raise _error(path, el, f"TransformAxis uses coordinate '{name}', not declared in"
                                   " <coordinates>")
    if declared != used:
        raise _error(path, props["coordinates"],
                     f"coordinates listed as {', '.join(declared)} but used by the SpatialTransform"
                     f" in the order {', '.join(used)}; list them in that order")
    return tuple(_read_coordinate(path, c, _motion(n, axes)) for c, n in zip(elements, declared))


def _read_joint(path: str, el: Element, bodies: Collection[str]) -> Joint:
    """CustomJoint (coordinates, six TransformAxis) or WeldJoint between two offset frames."""
    if el.tag not in JOINTS:
        raise _error(path, el, f"joint type not supported (supported: {', '.join(JOINTS)})")
    custom = el.tag == "CustomJoint"
    known = ["socket_parent_frame", "socket_child_frame", "frames", "coordinates", "components"]
    props = _properties(path, el, known + ["SpatialTransform"] if custom else known)
    _no_components(path, props)
    frames: dict[str, Frame] = {}
    for frame_el in _children(props["frames"]) if "frames" in props else []:
        frame = _read_offset_frame(path, frame_el, bodies)
        if frame.name in frames:
            raise _error(path, frame_el, "frame name used twice in this joint")
        frames[frame.name] = frame
    parent = _resolve_frame(path, _required(path, el, props, "socket_parent_frame"), frames, bodies)
    child = _resolve_frame(path, _required(path, el, props, "socket_child_frame"), frames, bodies)
    if parent.body == child.body:
        raise _error(path, el, f"parent and child frames both on '{parent.body}'")
    if custom:
        axes = _read_spatial_transform(path, _required(path, el, props, "SpatialTransform"))
        coordinates = _joint_coordinates(path, el, props, axes)
    else:
        axes = ()
        coordinates = ()
        if "coordinates" in props and _children(props["coordinates"]):
            raise _error(path, _children(props["coordinates"])[0], "a WeldJoint has no coordinates")
    return Joint(name=_name(path, el), kind=el.tag, parent=parent, child=child,  # type: ignore
                 coordinates=coordinates, axes=axes, source=_source(path, el))


def _tree_order(path: str, joints: list[tuple[Joint, Element]],
                bodies: list[tuple[Body, Element]]) -> tuple[Joint, ...]:
    """Joints ordered so that the joint of a parent body comes before the joints of its children;
    file order is kept wherever it already is a tree order. Every body must be the child of
    exactly one joint, and every joint must be reached from ground (no loops, no reversed
    joints)."""
    by_child: dict[str, int] = {}
    for index, (joint, el) in enumerate(joints):
        body = joint.child.body
        if body == "ground":
            raise _error(path, el, "child frame on ground (reversed joints are not supported)")
        if body in by_child:
            other = joints[by_child[body]][0].name
            raise _error(path, el, f"body '{body}' is already the child of joint '{other}'")
        by_child[body] = index
    for body, el in bodies:
        if body.name not in by_child:
            raise _error(path, el, "no joint connects this body to the model")
    children: dict[str, list[int]] = {}
    for index, (joint, _) in enumerate(joints):
        children.setdefault(joint.parent.body, []).append(index)
    ready = list(children.get("ground", []))
    heapq.heapify(ready)
    order: list[int] = []
    while ready:
        index = heapq.heappop(ready)
        order.append(index)
        for next_index in children.get(joints[index][0].child.body, []):
            heapq.heappush(ready, next_index)
    if len(order) < len(joints):
        joint, el = joints[min(set(range(len(joints))) - set(order))]
        raise _error(path, el, f"not connected to ground: its parent body '{joint.parent.body}'"
                               " is on, or hangs from, a loop of joints")
    return tuple(joints[i][0] for i in order)


# --------------------------------------------------------------------------------------------------
# Muscles and markers
# --------------------------------------------------------------------------------------------------

def _read_path_point(path: str, el: Element, bodies: Collection[str],
                     coordinates: dict[str, str]) -> AnyPathPoint:
    """PathPoint (body, location m), ConditionalPathPoint (+ coordinate and its range, both
    required), MovingPathPoint (x/y/z_location functions of socket_x/y/z_coordinate)."""
    if el.tag == "PathPoint":
        props = _properties(path, el, ("socket_parent_frame", "location"))
    elif el.tag == "ConditionalPathPoint":
        props = _properties(path, el, ("socket_parent_frame", "location", "socket_coordinate",
                                       "range"))
    elif el.tag == "MovingPathPoint":
        props = _properties(path, el, ("socket_parent_frame", "x_location", "y_location",
                                       "z_location", "socket_x_coordinate", "socket_y_coordinate",
                                       "socket_z_coordinate"))
    else:
        raise _error(path, el,
                     f"path point type not supported (supported: {', '.join(PATH_POINTS)})")
    name = _name(path, el)
    body = _resolve_body(path, _required(path, el, props, "socket_parent_frame"), bodies)
    if el.tag == "PathPoint":
        return PathPoint(name=name, body=body, location_m=_vec3_or_zero(path, props, "location"))
    if el.tag == "ConditionalPathPoint":
        low, high = _numbers(path, _required(path, el, props, "range"), 2)
        if low > high:
            raise _error(path, props["range"], f"range minimum {low} above maximum {high}")
        return ConditionalPathPoint(
            name=name, body=body, location_m=_vec3_or_zero(path, props, "location"),
            coordinate=_resolve_coordinate(path, _required(path, el, props, "socket_coordinate"),
                                           coordinates),
            range=(low, high))

    def location(key: str) -> Function:
        return _function_property(path, props[key], key) if key in props else Constant(0.0)

    def coordinate(key: str) -> str:
        return _resolve_coordinate(path, _required(path, el, props, key), coordinates)

    return MovingPathPoint(
        name=name, body=body, x=location("x_location"), y=location("y_location"),
        z=location("z_location"), x_coordinate=coordinate("socket_x_coordinate"),
        y_coordinate=coordinate("socket_y_coordinate"),
        z_coordinate=coordinate("socket_z_coordinate"))


def _read_geometry_path(path: str, el: Element, bodies: Collection[str],
                        coordinates: dict[str, str]) -> tuple[AnyPathPoint, ...]:
    """The path points in file order (at least two); path wraps are refused."""
    props = _properties(path, el, ("PathPointSet", "PathWrapSet"))
    _require_empty(path, props, "PathWrapSet", "path wrapping is not supported yet")
    points = _members(path, props["PathPointSet"]) if "PathPointSet" in props else []
    if len(points) < 2:
        raise _error(path, el, f"a path needs at least 2 points, found {len(points)}")
    names = [_name(path, p) for p in points]
    for point, name in zip(points, names):
        if names.count(name) > 1:
            raise _error(path, point, "path point name used twice in this path")
    return tuple(_read_path_point(path, p, bodies, coordinates) for p in points)


def _check_default(path: str, el: Element, parse: Callable, default: object) -> None:
    value = parse(path, el)
    equal = math.isclose(value, default, rel_tol=1e-12) if isinstance(default, float) \
        else value == default
    if not equal:
        raise _error(path, el, f"only OpenSim's default ({str(default).lower()}) is supported")


def _read_muscle(path: str, el: Element, bodies: Collection[str], coordinates: dict[str, str],
                 default: Element | None) -> Muscle:
    """Thelen2003Muscle: forces N, lengths m, angle rad, times s, max contraction velocity in
    optimal fibre lengths per second. An absent property takes the value of the <defaults> entry
    `default` if that has it (as OpenSim does), else OpenSim 4's default (`_THELEN`)."""
    if el.tag not in FORCES:
        raise _error(path, el, f"force type not supported (supported: {', '.join(FORCES)})")
    known = ["GeometryPath", "path", *_THELEN, *_THELEN_FIXED_NUMBERS, *_THELEN_FIXED_FLAGS]
    props = {} if default is None else _properties(path, default, known, ignored=_THELEN_IGNORED)
    props.update(_properties(path, el, known, ignored=_THELEN_IGNORED))
    if "path" in props:  # e.g. <FunctionBasedPath name="path"> (OpenSim 4.5)
        raise _error(path, props["path"], "path type not supported (supported: GeometryPath)")
    for key, default in _THELEN_FIXED_NUMBERS.items():
        if key in props:
            _check_default(path, props[key], _number, default)
    for key, flag in _THELEN_FIXED_FLAGS.items():
        if key in props:
            _check_default(path, props[key], _flag, flag)
    values = {field: _number(path, props[key]) if key in props else default
              for key, (field, default) in _THELEN.items()}
    for key, (field, _) in _THELEN.items():
        if values[field] < 0 or (values[field] == 0 and key != "pennation_angle_at_optimal"):
            raise _error(path, props.get(key, el), f"{key} must be positive, is {values[field]}")
    path_points = _read_geometry_path(path, _required(path, el, props, "GeometryPath"), bodies,
                                      coordinates)
    return Muscle(name=_name(path, el), path=path_points, source=_source(path, el), **values)


def _read_marker(path: str, el: Element, bodies: Collection[str]) -> Marker:
    """A marker fixed on a body (or ground) at `location` (m, body frame)."""
    if el.tag != "Marker":
        raise _error(path, el, "expected <Marker>")
    props = _properties(path, el, ("socket_parent_frame", "location"), ignored=("fixed",))
    body = _resolve_body(path, _required(path, el, props, "socket_parent_frame"), bodies)
    return Marker(name=_name(path, el), body=body,
                  location_m=_vec3_or_zero(path, props, "location"), source=_source(path, el))


# --------------------------------------------------------------------------------------------------
# Model and document
# --------------------------------------------------------------------------------------------------

def _read_defaults(path: str, el: Element) -> dict[str, Element]:
    """The <defaults> block by type. OpenSim registers each entry as the default object of its type,
    so an element of that type takes the entry's values for the properties it omits. Honoured for
    Thelen2003Muscle; an entry for another type this reader reads is refused; entries for other
    types (controls, actuators, CMC tasks) are ignored like those types."""
    defaults: dict[str, Element] = {}
    for child in _children(el):
        if child.tag in _DEFAULTS_REFUSED:
            raise _error(path, child, "a <defaults> entry for this type is not supported")
        if child.tag in defaults:
            raise _error(path, child, "a second <defaults> entry for this type")
        defaults[child.tag] = child
    return defaults


def _unique(path: str, items: list[tuple[object, Element]], kind: str) -> None:
    seen: set[str] = set()
    for item, el in items:
        name = item.name  # type: ignore[attr-defined]
        if name in seen:
            raise _error(path, el, f"a second {kind} named '{name}'")
        seen.add(name)


def _check_units(path: str, props: dict[str, Element]) -> None:
    length, force = props.get("length_units"), props.get("force_units")
    if length is not None and _text(path, length).lower() not in ("meters", "m"):
        raise _error(path, length, "only meters are supported")
    if force is not None and _text(path, force).lower() not in ("n", "newtons"):
        raise _error(path, props["force_units"], "only N is supported")


def _read_model(path: str, el: Element, forces: bool) -> OsimModel:
    """Bodies, then joints (which refer to bodies), then muscles (if ``forces``) and markers."""
    props = _properties(
        path, el,
        ("defaults", "Ground", "gravity", "BodySet", "JointSet", "ForceSet", "MarkerSet",
         "ConstraintSet", "ContactGeometrySet", "ComponentSet", "components", "length_units",
         "force_units"),
        ignored=("credits", "publications", "assembly_accuracy", "ControllerSet",
                 "ProbeSet", "ModelVisualPreferences"),
    )
    _check_units(path, props)
    defaults = _read_defaults(path, props["defaults"]) if "defaults" in props else {}
    _require_empty(path, props, "ConstraintSet", "constraints are not supported")
    _require_empty(path, props, "ContactGeometrySet", "contact geometry is not supported")
    _require_empty(path, props, "ComponentSet", "model components are not supported")
    _no_components(path, props)
    if "Ground" in props:
        _read_ground(path, props["Ground"])
    gravity = _vec3(path, props["gravity"]) if "gravity" in props else (0.0, -9.80665, 0.0)

    body_els = _members(path, _required(path, el, props, "BodySet"))
    for body_el in body_els:
        if body_el.tag != "Body":
            raise _error(path, body_el, "expected <Body>")
    bodies = [(_read_body(path, b), b) for b in body_els]
    _unique(path, bodies, "body")
    for body, body_el in bodies:
        if body.name == "ground":
            raise _error(path, body_el, "a body may not be named 'ground'")
    body_names = {body.name for body, _ in bodies}

    joint_els = _members(path, _required(path, el, props, "JointSet"))
    joints = [(_read_joint(path, j, body_names), j) for j in joint_els]
    _unique(path, joints, "joint")
    coordinate_els = [(c, j_el) for joint, j_el in joints for c in joint.coordinates]
    _unique(path, coordinate_els, "coordinate")
    ordered = _tree_order(path, joints, bodies)
    coordinates = {f"/jointset/{joint.name}/{c.name}": c.name for joint, _ in joints
                   for c in joint.coordinates}

    force_els = _members(path, props["ForceSet"]) if forces and "ForceSet" in props else []
    muscles = [(_read_muscle(path, f, body_names, coordinates, defaults.get(f.tag)), f)
               for f in force_els]
    _unique(path, muscles, "muscle")
    marker_els = _members(path, props["MarkerSet"]) if "MarkerSet" in props else []
    markers = [(_read_marker(path, m, body_names), m) for m in marker_els]
    _unique(path, markers, "marker")

    return OsimModel(name=el.get("name") or "", path=path, gravity_m_s2=gravity,
                     bodies=tuple(b for b, _ in bodies), joints=ordered,
                     muscles=tuple(m for m, _ in muscles), markers=tuple(m for m, _ in markers))


def _parse(path: str) -> Element:
    """The document's root element; lxml keeps source lines. No entities or network access."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise OsimFileError(f"{path}: cannot read the file ({exc.strerror or exc})") from None
    if not data.strip():
        raise OsimFileError(f"{path}: empty file, not an OpenSim model")
    parser = etree.XMLParser(remove_comments=True, remove_pis=True, resolve_entities=False,
                             no_network=True, load_dtd=False)
    try:
        return etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        raise OsimFileError(f"{path} line {exc.lineno}: not a well-formed XML file ({exc.msg})") \
            from None


def read_osim(path: str | Path, forces: bool = True) -> OsimModel:
    """Read an OpenSim 4 model file (without its ForceSet unless ``forces``); raises OsimFileError
    (see the module docstring)."""
    path = str(path)
    root = _parse(path)
    if root.tag != "OpenSimDocument":
        raise _error(path, root, "not an OpenSim document (expected <OpenSimDocument>)")
    version = (root.get("Version") or "").strip()
    if not version.isdigit():
        raise _error(path, root, f"missing or malformed Version attribute {version!r}")
    if int(version) < MIN_VERSION:
        raise _error(path, root, f"Version {version} is an OpenSim 3 (or older) file; this reader"
                                 f" reads OpenSim 4 files (Version {MIN_VERSION} or later):"
                                 " open and save the model in OpenSim 4 to convert it")
    models = [child for child in _children(root) if child.tag == "Model"]
    if len(models) != 1:
        raise _error(path, root, f"expected one <Model>, found {len(models)}")
    return _read_model(path, models[0], forces)
