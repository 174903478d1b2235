"""Planar inverse dynamics of one leg by Winter's bottom-up Newton-Euler method (dissertation 5.2.1).

Plane x forward, y up, moments CCW positive (about +z, seen from the subject's right side).  Each
segment, from the foot up, has a proximal load (F_p, M_p) applied by the segment above at the
proximal point r_p, and a distal load (F_d, M_d) at r_d: the ground reaction force at the centre of
pressure plus a free moment for the foot, minus the proximal load of the segment below otherwise.
With centre of mass c, acceleration a, angular acceleration alpha, mass m, inertia I about c and
gravity g = [0, -g]:
    F_p = m a - F_d - m g
    M_p = I alpha - M_d - (r_p - c) x F_p - (r_d - c) x F_d,       u x v = u_x v_y - u_y v_x.
(F_p, M_p) is the joint reaction force (N) and the net joint moment (N m) on the distal segment of
each joint (ankle on the foot, knee on the shank, hip on the thigh): hip flexion, knee extension and
ankle dorsiflexion moments are positive (stance plantarflexion negative), as the gait model's
``joint_moments`` and OpenSim's hip_flexion/knee_angle/ankle_angle moments.

Segment kinematics (``segment_motion``): c = r_p + com_fraction (r_d - r_p) unless given; a and alpha
are second derivatives (``filtering.derivative`` twice) of c and of the proximal -> distal angle
of the already filtered trajectories; I = m (k L)^2 with L the mean proximal-distal distance
unless given (the foot: ankle -> toe).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .anthropometry import SegmentInertia
from .errors import LabDataError
from .filtering import derivative
from .planar_kinematics import segment_angle


@dataclass(frozen=True)
class SegmentMotion:
    """One segment over n samples: proximal and distal points, centre of mass and its acceleration
    (n, 2; m, m/s^2), angular acceleration (n,; rad/s^2), mass (kg) and inertia about the COM
    (kg m^2)."""

    proximal: np.ndarray
    distal: np.ndarray
    com: np.ndarray
    com_acceleration: np.ndarray
    angular_acceleration: np.ndarray
    mass_kg: float
    inertia_kgm2: float


def _points(value, n: Optional[int], field: str) -> np.ndarray:
    p = np.asarray(value, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or (n is not None and len(p) != n):
        expected = "(n, 2)" if n is None else f"({n}, 2)"
        raise LabDataError(None, field, f"expected sagittal points {expected}, got shape {p.shape}")
    return p


def segment_motion(proximal, distal, inertia: SegmentInertia, rate_hz: float, *, com=None,
                   length_m: Optional[float] = None, name: str = "segment") -> SegmentMotion:
    """Kinematics of a segment from its filtered proximal and distal trajectories (n, 2) (module
    doc); ``com`` (n, 2) replaces the COM on the proximal-distal line, ``length_m`` the mean
    measured length in I = m (k L)^2."""
    p = _points(proximal, None, f"marker {name} proximal")
    d = _points(distal, len(p), f"marker {name} distal")
    c = p + inertia.com_fraction * (d - p) if com is None else _points(com, len(p), f"{name} com")
    length = float(np.nanmean(np.hypot(*(d - p).T))) if length_m is None else length_m
    alpha = derivative(derivative(segment_angle(p, d), rate_hz), rate_hz)
    acc = derivative(derivative(c, rate_hz), rate_hz)
    return SegmentMotion(p, d, c, acc, alpha, inertia.mass_kg, inertia.moment_of_inertia(length))


@dataclass(frozen=True)
class JointLoad:
    """Net force (n, 2; N) and moment (n,; N m) on the distal segment at its proximal joint."""

    force: np.ndarray
    moment: np.ndarray


@dataclass(frozen=True)
class LegInverseDynamics:
    """Joint loads of one leg, each on the distal segment (module doc for the signs)."""

    ankle: JointLoad
    knee: JointLoad
    hip: JointLoad


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]


def _newton_euler(seg: SegmentMotion, force_d, point_d, moment_d, gravity: float) -> JointLoad:
    weight = np.array([0.0, -seg.mass_kg * gravity])
    force_p = seg.mass_kg * seg.com_acceleration - force_d - weight
    moment_p = (seg.inertia_kgm2 * seg.angular_acceleration - moment_d
                - _cross(seg.proximal - seg.com, force_p) - _cross(point_d - seg.com, force_d))
    return JointLoad(force_p, moment_p)


def leg_inverse_dynamics(foot: SegmentMotion, shank: SegmentMotion, thigh: SegmentMotion, grf,
                         cop_x, *, cop_y=0.0, free_moment=None,
                         gravity_m_per_s2: float = 9.81) -> LegInverseDynamics:
    """Ankle, knee and hip loads of one leg, foot (ankle -> toe), shank (knee -> ankle) and thigh
    (hip -> knee) from ``segment_motion``, with the ground reaction force on that foot ``grf``
    (n, 2; N) acting at the centre of pressure (``cop_x``, ``cop_y``) (m; cop_y scalar or (n,)) plus
    ``free_moment`` about z (n,; N m, default 0).  Where the force is zero the COP may be NaN."""
    n = len(foot.proximal)
    for name, seg in (("shank", shank), ("thigh", thigh)):
        if len(seg.proximal) != n:
            raise LabDataError(None, f"segment {name}", f"{len(seg.proximal)} samples, the foot has {n}")
    force = _points(grf, n, "signal ground reaction force")
    if not np.all(np.isfinite(force)):
        raise LabDataError(None, "signal ground reaction force", "contains NaN or infinite samples")
    cop = np.column_stack([np.broadcast_to(np.asarray(cop_x, dtype=float), (n,)),
                           np.broadcast_to(np.asarray(cop_y, dtype=float), (n,))])
    loaded = np.any(force != 0.0, axis=1)
    if not np.all(np.isfinite(cop[loaded])):
        raise LabDataError(None, "signal centre of pressure", "NaN where the foot is loaded")
    cop[~loaded] = 0.0
    moment = np.zeros(n) if free_moment is None else np.broadcast_to(
        np.asarray(free_moment, dtype=float), (n,))
    if not np.all(np.isfinite(moment)):
        raise LabDataError(None, "signal free moment", "contains NaN or infinite samples")
    ankle = _newton_euler(foot, force, cop, moment, gravity_m_per_s2)
    knee = _newton_euler(shank, -ankle.force, foot.proximal, -ankle.moment, gravity_m_per_s2)
    hip = _newton_euler(thigh, -knee.force, shank.proximal, -knee.moment, gravity_m_per_s2)
    return LegInverseDynamics(ankle, knee, hip)
