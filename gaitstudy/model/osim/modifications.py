"""The chapter IV changes to Hamner's OpenSim model (dissertation section 4.2.1), as pure functions
on `elements.OsimModel`, and the coordinate ranges used throughout (bounds and muscle-path fits).

Changes (`chapter4_model`):

- talus_r and talus_l get mass 0 (file: 0.1 kg); their inertia is then ignored, as in OpenSim
  (`dynamics.inertia_matrix`);
- subtalar and MTP joints are unlocked (the file locks them) and get the gait ranges below;
- the four wrist coordinates are welded at 0 (`kinematics.fix_coordinates`): 37 - 4 = 33 DOF;
- every other coordinate keeps its place; the 10 arm coordinates (`ARM_TORQUE_COORDINATES`) are
  driven by ideal torques, the six pelvis coordinates are unactuated.

Ranges (`GAIT_RANGES_DEG`). The text decreased the range of motion where OpenSim's wrapping gave
unrealistic moment arms and "used [it] throughout". With the file's ranges (hip +-120 deg in three
axes) 44 muscles miss a 3 mm moment-arm RMS, and iliacus/psoas have a 3 cm length jump at a
conditional path point (hip flexion 45 deg). The ranges below cover walking (and standing) with a
margin; with them every one of the 92 polynomial fits (`path_fits.load_or_fit(...,
fit_settings())`) meets a held-out length RMS < 3 mm (and < 5 % of its range) and a moment-arm RMS
<= 3 mm (orders 1: 6 muscles, 2: 21, 3: 65; worst length RMS 0.68 mm flex_dig_l, worst moment-arm
RMS 2.96 mm glut_max3_r; 19 s to fit, then cached):

  ==================  ==============  ================  =====================================
  coordinate          range (deg)     file (deg)        reason
  ==================  ==============  ================  =====================================
  hip_flexion         -30 ... 45      -120 ... 120      iliacus/psoas conditional point at 45
  hip_adduction       -30 ... 30      -120 ... 120      gait: about +-10
  hip_rotation        -30 ... 30      -120 ... 120      gait: about +-15
  knee_angle          -120 ... 0      -120 ... 10       no hyperextension (flexion negative)
  ankle_angle         -40 ... 30      -90 ... 90        gait: -25 (plantar) ... +15 (dorsi)
  subtalar_angle      -30 ... 30      -90 ... 90, lock  unlocked, gait about +-15
  mtp_angle           -30 ... 60      -90 ... 90, lock  unlocked, push-off about +40
  lumbar_*            -30 ... 30      -90 ... 90        gait: about +-10
  ==================  ==============  ================  =====================================

(Applied to both sides.) Pelvis and arm coordinates keep the file's ranges (no muscle spans them).

`scale_model` scales a model numerically (uniform length factor, mass factor); it is the
independent reference for the similarity scaling used symbolically in `gait3d`.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Mapping

from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim.elements import (Body, Constant, Coordinate, Frame, Joint, LinearFunction,
                                           OsimModel, SimmSpline, Source, TransformAxis)
from gaitstudy.model.osim.path_fits import FitSettings

WRIST_COORDINATES = ("wrist_flex_r", "wrist_dev_r", "wrist_flex_l", "wrist_dev_l")
MASSLESS_BODIES = ("talus_r", "talus_l")
ARM_TORQUE_COORDINATES = ("arm_flex_r", "arm_add_r", "arm_rot_r", "elbow_flex_r", "pro_sup_r",
                          "arm_flex_l", "arm_add_l", "arm_rot_l", "elbow_flex_l", "pro_sup_l")
PELVIS_COORDINATES = ("pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty",
                      "pelvis_tz")
#: The twelve lower-leg muscles (those crossing the ankle) removed on a prosthesis side.
LOWER_LEG_MUSCLES = ("med_gas", "lat_gas", "soleus", "tib_post", "flex_dig", "flex_hal", "tib_ant",
                     "per_brev", "per_long", "per_tert", "ext_dig", "ext_hal")

#: Gait ranges (deg) per coordinate stem (both sides; lumbar names are full names).
GAIT_RANGES_DEG: Mapping[str, tuple[float, float]] = {
    "hip_flexion": (-30.0, 45.0),
    "hip_adduction": (-30.0, 30.0),
    "hip_rotation": (-30.0, 30.0),
    "knee_angle": (-120.0, 0.0),
    "ankle_angle": (-40.0, 30.0),
    "subtalar_angle": (-30.0, 30.0),
    "mtp_angle": (-30.0, 60.0),
    "lumbar_extension": (-30.0, 30.0),
    "lumbar_bending": (-30.0, 30.0),
    "lumbar_rotation": (-30.0, 30.0),
}

#: Winter's acromion height as a fraction of body height (Winter, Biomechanics and Motor Control
#: of Human Movement, segment-length figure: shoulder 0.818 H).
ACROMION_HEIGHT_FRACTION = 0.818


def gait_ranges_rad() -> dict[str, tuple[float, float]]:
    """Coordinate name -> (low, high) in rad for every coordinate the table names."""
    out = {}
    for stem, (lo, hi) in GAIT_RANGES_DEG.items():
        names = [stem] if stem.startswith("lumbar") else [f"{stem}_r", f"{stem}_l"]
        for name in names:
            out[name] = (math.radians(lo), math.radians(hi))
    return out


def fit_settings(**changes) -> FitSettings:
    """`FitSettings` sampling the gait ranges (the default criteria otherwise)."""
    ranges = tuple((name, lo, hi) for name, (lo, hi) in gait_ranges_rad().items())
    return FitSettings(ranges=ranges, **changes)


def set_body_masses(model: OsimModel, masses: Mapping[str, float]) -> OsimModel:
    unknown = set(masses) - {b.name for b in model.bodies}
    if unknown:
        raise ValueError(f"no such bodies: {sorted(unknown)}")
    return dataclasses.replace(model, bodies=tuple(
        dataclasses.replace(b, mass_kg=float(masses[b.name])) if b.name in masses else b for b in model.bodies))


def set_coordinates(model: OsimModel, ranges: Mapping[str, tuple[float, float]],
                    unlock: tuple[str, ...] = ()) -> OsimModel:
    """The model with the given coordinate ranges (rad or m) and the `unlock` coordinates unlocked
    (and unclamped)."""
    known = {c.name for c in model.coordinates()}
    unknown = (set(ranges) | set(unlock)) - known
    if unknown:
        raise ValueError(f"no such coordinates: {sorted(unknown)}")
    joints = []
    for joint in model.joints:
        coords = []
        for c in joint.coordinates:
            if c.name in ranges:
                c = dataclasses.replace(c, range=(float(ranges[c.name][0]), float(ranges[c.name][1])))
            if c.name in unlock:
                c = dataclasses.replace(c, locked=False, clamped=False)
            coords.append(c)
        joints.append(dataclasses.replace(joint, coordinates=tuple(coords)))
    return dataclasses.replace(model, joints=tuple(joints))


def chapter4_model(model: OsimModel) -> OsimModel:
    """Talus massless, subtalar and MTP unlocked, gait ranges, wrists welded at 0 (33 DOF)."""
    out = set_body_masses(model, {name: 0.0 for name in MASSLESS_BODIES})
    unlock = tuple(c.name for c in out.coordinates() if c.name.startswith(("subtalar_angle", "mtp_angle")))
    out = set_coordinates(out, gait_ranges_rad(), unlock=unlock)
    return kin.fix_coordinates(out, {name: 0.0 for name in WRIST_COORDINATES})


def removed_muscles(side: str) -> tuple[str, ...]:
    """Names of the twelve lower-leg muscles of `side` ('r' or 'l')."""
    if side not in ("r", "l"):
        raise ValueError(f"side must be 'r' or 'l', got {side!r}")
    return tuple(f"{m}_{side}" for m in LOWER_LEG_MUSCLES)


# ----------------------------------------------------------------------------- knee alignment

#: Alignment coordinates, (suffix, kind, axis in the knee's child frame). Signs for the right side
#: (OpenSim frames: x anterior, y up, z to the right = lateral):
#:   flexion   rotation about -z: + moves the distal tibia posteriorly (like knee flexion, which
#:             is negative knee_angle about +z);
#:   abduction rotation about -x: + moves the distal tibia laterally (away from the midline, valgus);
#:   rotation  rotation about +y: + internal rotation (the tibia's anterior side turns medially);
#:   ap        translation along +x: + moves the tibia anteriorly (m);
#:   ml        translation along +z: + moves the tibia laterally (m).
#: For the left side the z components flip sign (mirror image), so the same meanings hold.
ALIGNMENT_AXES = (("flexion", "rotation", (0.0, 0.0, -1.0)), ("abduction", "rotation", (-1.0, 0.0, 0.0)),
                  ("rotation", "rotation", (0.0, 1.0, 0.0)), ("ap", "translation", (1.0, 0.0, 0.0)),
                  ("ml", "translation", (0.0, 0.0, 1.0)))


def alignment_coordinate_names(side: str) -> tuple[str, ...]:
    return tuple(f"alignment_{name}_{side}" for name, _, _ in ALIGNMENT_AXES)


def insert_knee_alignment(model: OsimModel, side: str = "r") -> OsimModel:
    """The model with a fixed alignment transform between the knee joint's child frame and the
    tibia, as a massless body ``knee_alignment_<side>`` and a CustomJoint ``alignment_<side>`` whose
    five coordinates (`alignment_coordinate_names`, signs in `ALIGNMENT_AXES`) are meant to be held
    at parameter values (zero speed): the tibia's pose in the femur becomes
    X_PF X_FM(knee) X_A X_BM^-1, X_A = (Rot(flexion) Rot(abduction) Rot(rotation) body-fixed,
    translation along the frame's x and z, not rotated), all axes of the knee's child frame M
    (which coincides with the femur's knee frame F at knee angle 0). The new coordinates come right
    after the knee's in `coordinates()`."""
    if side not in ("r", "l"):
        raise ValueError(f"side must be 'r' or 'l', got {side!r}")
    knee_name = f"knee_{side}"
    knees = [j for j in model.joints if j.name == knee_name]
    if len(knees) != 1:
        raise ValueError(f"no joint {knee_name}")
    knee = knees[0]
    mirror = 1.0 if side == "r" else -1.0
    body = f"knee_alignment_{side}"
    src = Source("modifications.insert_knee_alignment", 0)
    new_knee = dataclasses.replace(knee, child=Frame(f"{body}_knee_child", body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
    axes, coords = [], []
    n_rot = n_trans = 0
    for (name, kind, axis), cname in zip(ALIGNMENT_AXES, alignment_coordinate_names(side)):
        axis = (axis[0], axis[1], mirror * axis[2] + 0.0)
        if kind == "rotation":
            n_rot += 1
            label = f"rotation{n_rot}"
            motion = "rotational"
            rng = (-math.pi / 2, math.pi / 2)
        else:
            n_trans += 1
            label = f"translation{n_trans}"
            motion = "translational"
            rng = (-0.1, 0.1)
        axes.append(TransformAxis(label, axis, (cname,), LinearFunction(1.0, 0.0)))
        coords.append(Coordinate(cname, 0.0, rng, False, False, motion, src))
    axes.append(TransformAxis("translation3", (0.0, 1.0, 0.0), (), Constant(0.0)))
    joint = Joint(f"alignment_{side}", "CustomJoint",
                  Frame(f"{body}_offset", body, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), knee.child,
                  tuple(coords), tuple(axes), src)
    joints = []
    for j in model.joints:
        if j.name == knee_name:
            joints += [new_knee, joint]
        else:
            joints.append(j)
    bodies = model.bodies + (Body(body, 0.0, (0.0, 0.0, 0.0), (0.0,) * 6, src),)
    return dataclasses.replace(model, joints=tuple(joints), bodies=bodies)


# ----------------------------------------------------------------------------- numeric scaling

def _scale_function(f, factor: float):
    if isinstance(f, Constant):
        return Constant(f.value * factor)
    if isinstance(f, LinearFunction):
        return LinearFunction(f.slope * factor, f.intercept * factor)
    if isinstance(f, SimmSpline):
        return SimmSpline(f.x, tuple(v * factor for v in f.y))
    raise TypeError(f"cannot scale {type(f).__name__}")


def _scale_frame(frame: Frame, length: float) -> Frame:
    return dataclasses.replace(frame, translation_m=tuple(length * v for v in frame.translation_m))


def scale_model(model: OsimModel, length: float, mass: float) -> OsimModel:
    """Uniformly scaled copy (numeric): every position (frames, mass centres, joint translation
    functions of angles, markers) x `length`, masses x `mass`, inertias x `mass` `length`^2;
    translational coordinates stay metres (their ranges x `length`). Muscle paths are not scaled
    (the dynamics do not need them)."""
    bodies = tuple(dataclasses.replace(
        b, mass_kg=b.mass_kg * mass, mass_center_m=tuple(length * v for v in b.mass_center_m),
        inertia_kg_m2=tuple(mass * length ** 2 * v for v in b.inertia_kg_m2)) for b in model.bodies)
    translational = {c.name for c in model.coordinates() if c.motion == "translational"}
    joints = []
    for j in model.joints:
        # a translation driven by a translational coordinate is that coordinate (already in m);
        # constant ones and those driven by angles (the knee's splines) are geometry and scale
        axes = tuple(dataclasses.replace(a, function=_scale_function(a.function, length))
                     if a.name.startswith("translation") and not set(a.coordinates) & translational
                     else a for a in j.axes)
        coords = tuple(dataclasses.replace(c, range=(c.range[0] * length, c.range[1] * length))
                       if c.motion == "translational" else c for c in j.coordinates)
        joints.append(dataclasses.replace(j, parent=_scale_frame(j.parent, length),
                                          child=_scale_frame(j.child, length), axes=axes, coordinates=coords))
    markers = tuple(dataclasses.replace(m, location_m=tuple(length * v for v in m.location_m))
                    for m in model.markers)
    return dataclasses.replace(model, bodies=bodies, joints=tuple(joints), markers=markers)
