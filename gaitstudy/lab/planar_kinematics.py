"""Sagittal-plane segment and joint angles from landmark positions (dissertation 5.2.1).

Plane: x forward (walking direction), y up; angles CCW positive seen from the subject's right side
(from +x towards +y), rad, unwrapped over time.  Segment angle = atan2 of the proximal -> distal
vector:
  trunk  shoulder -> hip         thigh  hip -> knee (greater trochanter)
  shank  knee -> ankle           foot   heel -> toe (fifth metatarsal head)
Joint angles (0 in upright standing with the foot perpendicular to the shank):
  hip   = phi_thigh - phi_trunk           (flexion +)
  knee  = phi_shank - phi_thigh           (flexion -)
  ankle = phi_foot - phi_shank - pi/2     (dorsiflexion +)
each wrapped to (-pi, pi] at the first sample, then unwrapped.  Angular velocities (rad/s) and
accelerations (rad/s^2) by ``filtering.derivative``.  NaN samples stay NaN (unwrapping skips them).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .errors import LabDataError
from .filtering import derivative

SEGMENTS = {"trunk": ("shoulder", "hip"), "thigh": ("hip", "knee"), "shank": ("knee", "ankle"),
            "foot": ("heel", "toe")}
JOINTS = {"hip": ("trunk", "thigh", 0.0), "knee": ("thigh", "shank", 0.0),
          "ankle": ("shank", "foot", -np.pi / 2)}
LANDMARKS = ("shoulder", "hip", "knee", "ankle", "heel", "toe")
#: OpenSim inverse-kinematics coordinate of each joint ({s}: r or l); its conventions are these.
IK_COORDINATES = {"hip": "hip_flexion_{s}", "knee": "knee_angle_{s}", "ankle": "ankle_angle_{s}"}
AXES = {"X": 0, "Y": 1, "Z": 2}


def _axis(spec: str, option: str) -> tuple[int, float]:
    text = str(spec).strip().upper()
    sign = -1.0 if text.startswith("-") else 1.0
    letter = text.lstrip("+-")
    if len(text) - len(letter) > 1 or letter not in AXES:
        raise LabDataError(None, f"option {option}", f"lab axis must be X, Y or Z with an optional sign "
                                                     f"(e.g. '+Y', '-X'), got {spec!r}")
    return AXES[letter], sign


def project_sagittal(points, forward: str = "+X", up: str = "+Y") -> np.ndarray:
    """Sagittal coordinates (..., 2) = [forward, up] of lab-frame points (..., 3), with ``forward``
    and ``up`` the lab axes (e.g. '+X'/'+Y' for OpenSim files, '+Y'/'+Z' in many C3D labs)."""
    (i, si), (j, sj) = _axis(forward, "forward"), _axis(up, "up")
    if i == j:
        raise LabDataError(None, "option up", f"up axis {up!r} must differ from the forward axis "
                                              f"{forward!r}")
    p = np.asarray(points, dtype=float)
    if p.shape[-1] != 3:
        raise LabDataError(None, "marker", f"expected 3-D points (..., 3), got shape {p.shape}")
    return np.stack([si * p[..., i], sj * p[..., j]], axis=-1)


def unwrap(angle) -> np.ndarray:
    """np.unwrap over the finite samples only, NaN left in place."""
    a = np.asarray(angle, dtype=float)
    out = a.copy()
    ok = np.isfinite(a)
    out[ok] = np.unwrap(a[ok])
    return out


def segment_angle(proximal, distal) -> np.ndarray:
    """Unwrapped angle (rad) of the proximal -> distal vector, points (n, 2)."""
    v = np.asarray(distal, dtype=float) - np.asarray(proximal, dtype=float)
    return unwrap(np.arctan2(v[:, 1], v[:, 0]))


@dataclass(frozen=True)
class PlanarKinematics:
    """Angles (rad), angular velocities (rad/s) and accelerations (rad/s^2), each a dict over the
    segments (trunk, thigh, shank, foot) and joints (hip, knee, ankle) of one side."""

    angles: dict[str, np.ndarray]
    velocities: dict[str, np.ndarray]
    accelerations: dict[str, np.ndarray]


def leg_kinematics(landmarks: Mapping[str, np.ndarray], rate_hz: float) -> PlanarKinematics:
    """Segment and joint kinematics of one side from sagittal landmarks {name: (n, 2)} named as in
    LANDMARKS (that side's shoulder, hip, knee, ankle, heel, toe)."""
    points = {}
    for name in LANDMARKS:
        if name not in landmarks:
            raise LabDataError(None, f"marker {name}", "landmark missing")
        p = np.asarray(landmarks[name], dtype=float)
        if p.ndim != 2 or p.shape[1] != 2:
            raise LabDataError(None, f"marker {name}", f"expected sagittal points (n, 2), got shape "
                                                       f"{p.shape}")
        points[name] = p
    lengths = {len(p) for p in points.values()}
    if len(lengths) != 1:
        raise LabDataError(None, "marker", f"landmarks have different numbers of samples {sorted(lengths)}")
    angles = {seg: segment_angle(points[a], points[b]) for seg, (a, b) in SEGMENTS.items()}
    for joint, (proximal, distal, offset) in JOINTS.items():
        relative = angles[distal] - angles[proximal] + offset
        angles[joint] = unwrap(np.angle(np.exp(1j * relative)))
    velocities = {k: derivative(v, rate_hz) for k, v in angles.items()}
    accelerations = {k: derivative(v, rate_hz) for k, v in velocities.items()}
    return PlanarKinematics(angles, velocities, accelerations)
