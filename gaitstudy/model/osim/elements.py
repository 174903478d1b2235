"""Plain, frozen data read from an OpenSim 4 model file (.osim): the contract between the reader
(`reader.py`) and everything built on it (kinematics, dynamics, muscle paths).

Units are SI as in the file: m, kg, kg m², rad. Frames follow OpenSim: a joint connects a parent
offset frame P (fixed on the parent body) to a child offset frame B (fixed on the child body); the
CustomJoint's SpatialTransform gives the pose of B in P from six TransformAxis entries.
No CasADi and no numpy arrays here (tuples only), so elements hash and compare by value.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Constant:
    """f(x) = value."""

    value: float


@dataclass(frozen=True)
class LinearFunction:
    """f(x) = slope * x + intercept (OpenSim <coefficients> slope intercept)."""

    slope: float
    intercept: float


@dataclass(frozen=True)
class SimmSpline:
    """OpenSim's SimmSpline through the knots (x, y): a cubic spline with OpenSim's end conditions
    (third derivative at each end from the cubic through the four end knots; a parabola for 3
    knots, a line for 2); outside the knots OpenSim extrapolates linearly with the end slope, not
    with the end polynomials (see functions.py)."""

    x: tuple[float, ...]
    y: tuple[float, ...]


Function = Constant | LinearFunction | SimmSpline


@dataclass(frozen=True)
class Source:
    """Where an element was read: file path and 1-based line, for error messages."""

    path: str
    line: int


@dataclass(frozen=True)
class Body:
    name: str
    mass_kg: float
    mass_center_m: Vec3
    inertia_kg_m2: tuple[float, float, float, float, float, float]  # Ixx Iyy Izz Ixy Ixz Iyz about the mass centre
    source: Source


@dataclass(frozen=True)
class Frame:
    """A PhysicalOffsetFrame: fixed on `body` at `translation_m`, rotated by body-fixed X-Y-Z
    angles `orientation_rad` (OpenSim's convention for <orientation>)."""

    name: str
    body: str  # "ground" for the ground frame
    translation_m: Vec3
    orientation_rad: Vec3


@dataclass(frozen=True)
class Coordinate:
    name: str
    default: float
    range: tuple[float, float]
    locked: bool
    clamped: bool
    motion: Literal["rotational", "translational", "coupled"]
    source: Source


@dataclass(frozen=True)
class TransformAxis:
    """One of rotation1-3 / translation1-3: `axis` (unit vector, in the parent offset frame for the
    first rotation, see kinematics.py for the composition), the coordinates it depends on (zero or
    one in files this reader accepts) and the function of that coordinate."""

    name: str  # rotation1, rotation2, rotation3, translation1, translation2, translation3
    axis: Vec3
    coordinates: tuple[str, ...]
    function: Function


@dataclass(frozen=True)
class Joint:
    """CustomJoint (six TransformAxis) or WeldJoint (no axes, no coordinates)."""

    name: str
    kind: Literal["CustomJoint", "WeldJoint"]
    parent: Frame
    child: Frame
    coordinates: tuple[Coordinate, ...]
    axes: tuple[TransformAxis, ...]  # empty for a WeldJoint
    source: Source


@dataclass(frozen=True)
class Marker:
    name: str
    body: str
    location_m: Vec3
    source: Source


@dataclass(frozen=True)
class PathPoint:
    name: str
    body: str
    location_m: Vec3


@dataclass(frozen=True)
class ConditionalPathPoint:
    """A path point that is part of the path only while `coordinate` lies in `range` (inclusive)."""

    name: str
    body: str
    location_m: Vec3
    coordinate: str
    range: tuple[float, float]


@dataclass(frozen=True)
class MovingPathPoint:
    """A path point whose body-frame x, y, z are functions of one coordinate each."""

    name: str
    body: str
    x: Function
    y: Function
    z: Function
    x_coordinate: str
    y_coordinate: str
    z_coordinate: str


AnyPathPoint = PathPoint | ConditionalPathPoint | MovingPathPoint


@dataclass(frozen=True)
class Muscle:
    """Thelen2003Muscle: parameters as in the file, path points in file order. The six curve
    parameters (dimensionless, OpenSim's property names in brackets) default to OpenSim 4's
    Thelen2003Muscle defaults; the reader always sets them from the file or those defaults."""

    name: str
    max_isometric_force_N: float
    optimal_fiber_length_m: float
    tendon_slack_length_m: float
    pennation_angle_at_optimal_rad: float
    max_contraction_velocity: float  # optimal fibre lengths per second
    activation_time_constant_s: float
    deactivation_time_constant_s: float
    path: tuple[AnyPathPoint, ...]
    source: Source
    fmax_tendon_strain: float = 0.04  # [FmaxTendonStrain] tendon strain at max isometric force
    fmax_muscle_strain: float = 0.6  # [FmaxMuscleStrain] passive fibre strain at max iso. force
    kshape_active: float = 0.45  # [KshapeActive] width of the Gaussian active force-length
    kshape_passive: float = 5.0  # [KshapePassive] exponential shape of passive force-length
    af: float = 0.25  # [Af] force-velocity shape factor
    flen: float = 1.4  # [Flen] maximum normalized lengthening force


@dataclass(frozen=True)
class OsimModel:
    """A whole model: bodies (ground excluded), joints in tree order (every parent before its
    children), muscles and markers, gravity in ground (m/s²)."""

    name: str
    path: str
    gravity_m_s2: Vec3
    bodies: tuple[Body, ...]
    joints: tuple[Joint, ...]
    muscles: tuple[Muscle, ...]
    markers: tuple[Marker, ...]

    def coordinates(self) -> tuple[Coordinate, ...]:
        """All coordinates, in joint order and within a joint in file order (the model's q)."""
        return tuple(c for j in self.joints for c in j.coordinates)
