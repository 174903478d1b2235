"""Ground contact of the three-dimensional model (dissertation section 4.2.1, eq 4.2-4.5), in
OpenSim's ground frame: y up, x forward, z sideways (to the right); the ground is the plane y = 0.

Per contact point at ground position (x, y, z) (m) moving with (xdot, ydot, zdot) (m/s):
  d   = (sqrt(y^2 + y0^2) - y) / 2                  eq 4.3, deformation (m)
  F_y = k d (1 - b ydot)                            eq 4.2, k = 100 BW/m, b = 0.75 s/m (N)
  F_x = -mu F_y xdot / sqrt(xdot^2 + v0^2)          eq 4.4, mu = 1, v0 = 1e-4 m/s (N)
  F_z = -mu F_y zdot / sqrt(zdot^2 + v0^2)          eq 4.5 (N)
with y0 = 1e-3 m and BW the body weight (N). Eq 4.2 is printed as k d (1 - b y); the damping
factor of eq 2.29, which eq 4.2 is "similar to", has the vertical velocity ydot, as here. Unlike
eq 2.29, chapter IV has no weak ground spring k_g y. Deep in the ground d -> |y| (F_y -> k |y|);
far above it d -> y0^2 / (4 y), so F_y is small but never exactly zero; F_y turns negative (pulls)
when ydot > 1/b, as eq 4.2 implies.

Contact points: eight per foot. The text puts four on the "talus segment" and four on the toes.
In the Hamner model the talus is a small (here massless) body between the ankle and the subtalar
joint, and the heel bone and the metatarsals belong to ``calcn``; the subtalar joint is free in
chapter IV (33 DOF), so points fixed on the talus would let the calcaneus rotate under them and
keep the ground from loading the heel. The four hindfoot points are therefore fixed on ``calcn``
(two under the heel, two under the first and fifth metatarsal heads), the other four on ``toes``.

Placement: the lowest points of the bone meshes of the model's feet (foot.vtp and bofoot.vtp of
OpenSim's model geometry, not shipped here) lie at y = -0.010 m (calcaneus),
-0.005 m (metatarsal heads) and -0.012 m (phalanges) in the calcn frame; the heel marker sits 1 cm behind the calcaneus, i.e. about 1 cm of soft
tissue. All points lie on one sole plane 1 cm below the calcaneus, y = -0.020 m in the calcn
frame; the toes frame's origin is 0.002 m below the calcn origin (mtp joint offset), so toe points
have y = -0.018 m in their own frame. At the default posture (all coordinates zero) the calcn and
toes frames of both feet are parallel to ground, so all sixteen points lie in one horizontal
plane. Right foot (z lateral); the left foot is the mirror image (z -> -z):

  ========  =====  ======  ======  ======  ============================
  point     body   x (m)   y (m)   z (m)   landmark
  ========  =====  ======  ======  ======  ============================
  heel_med  calcn   0.000  -0.020  -0.025  medial calcaneal tuberosity
  heel_lat  calcn   0.000  -0.020   0.015  lateral calcaneal tuberosity
  met1      calcn   0.170  -0.020  -0.030  first metatarsal head
  met5      calcn   0.140  -0.020   0.035  fifth metatarsal head
  toe1      toes    0.060  -0.018  -0.025  hallux tip
  toe2      toes    0.050  -0.018   0.000  second/third toe tip
  toe4      toes    0.035  -0.018   0.025  fourth toe tip
  toe5      toes    0.015  -0.018   0.045  fifth toe tip
  ========  =====  ======  ======  ======  ============================
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim.elements import OsimModel


@dataclass(frozen=True)
class ContactParameters:
    """Eq 4.2-4.5 constants (section 4.2.1 values); ``body_weight_n`` (N) scales the stiffness."""

    body_weight_n: float
    stiffness_bw_per_m: float = 100.0
    damping_s_per_m: float = 0.75
    transition_m: float = 1.0e-3
    friction: float = 1.0
    friction_velocity_m_per_s: float = 1.0e-4

    def __post_init__(self) -> None:
        for name in ("body_weight_n", "transition_m", "friction_velocity_m_per_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"contact parameter {name!r} must be positive")
        for name in ("stiffness_bw_per_m", "damping_s_per_m", "friction"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"contact parameter {name!r} must be non-negative")

    @property
    def stiffness_n_per_m(self) -> float:
        """k = 100 BW/m in N/m."""
        return self.stiffness_bw_per_m * self.body_weight_n

    @classmethod
    def for_model(cls, model: OsimModel, **changes) -> "ContactParameters":
        """BW = total body mass times |gravity| of the model."""
        mass = sum(b.mass_kg for b in model.bodies)
        return cls(body_weight_n=mass * float(np.linalg.norm(model.gravity_m_s2)), **changes)


@dataclass(frozen=True)
class ContactPoint:
    name: str
    body: str
    location_m: tuple[float, float, float]


# Right foot, see the table in the module docstring: (name, body stem, x, y, z).
_RIGHT_FOOT = (
    ("heel_med", "calcn", 0.000, -0.020, -0.025),
    ("heel_lat", "calcn", 0.000, -0.020, 0.015),
    ("met1", "calcn", 0.170, -0.020, -0.030),
    ("met5", "calcn", 0.140, -0.020, 0.035),
    ("toe1", "toes", 0.060, -0.018, -0.025),
    ("toe2", "toes", 0.050, -0.018, 0.000),
    ("toe4", "toes", 0.035, -0.018, 0.025),
    ("toe5", "toes", 0.015, -0.018, 0.045),
)


def foot_points(side: str) -> tuple[ContactPoint, ...]:
    """The eight contact points of one foot (``side`` 'r' or 'l'); left = right with z -> -z."""
    if side not in ("r", "l"):
        raise ValueError(f"side must be 'r' or 'l', got {side!r}")
    sign = 1.0 if side == "r" else -1.0
    return tuple(ContactPoint(f"{name}_{side}", f"{body}_{side}", (x, y, sign * z + 0.0))
                 for name, body, x, y, z in _RIGHT_FOOT)


def hamner_contact_points() -> tuple[ContactPoint, ...]:
    """Right foot then left foot, eight points each."""
    return foot_points("r") + foot_points("l")


def _matrix(values):
    """CasADi passes; numpy/lists become DM (a 1-D array becomes a column)."""
    if isinstance(values, (ca.SX, ca.MX, ca.DM)):
        return values
    arr = np.asarray(values, dtype=float)
    return ca.DM(arr.reshape(-1, 1) if arr.ndim < 2 else arr)


def contact_force(position, velocity, c: ContactParameters, friction_velocity=None):
    """Ground reaction forces (N) on points at ``position`` (m) moving with ``velocity`` (m/s),
    both 3 x n (rows x, y, z in ground; a 3-vector for one point). Returns 3 x n (F_x, F_y, F_z),
    eq 4.2-4.5; ``friction_velocity`` (m/s, may be symbolic) replaces c's v0 when given."""
    position, velocity = _matrix(position), _matrix(velocity)
    if position.shape[0] != 3 or velocity.shape != position.shape:
        raise ValueError(f"position and velocity must both be 3 x n, got {position.shape} and "
                         f"{velocity.shape}")
    y = position[1, :]
    xdot, ydot, zdot = velocity[0, :], velocity[1, :], velocity[2, :]
    d = 0.5 * (ca.sqrt(y ** 2 + c.transition_m ** 2) - y)
    fy = c.stiffness_n_per_m * d * (1.0 - c.damping_s_per_m * ydot)
    v0sq = (c.friction_velocity_m_per_s if friction_velocity is None else friction_velocity) ** 2
    fx = -c.friction * fy * xdot / ca.sqrt(xdot ** 2 + v0sq)
    fz = -c.friction * fy * zdot / ca.sqrt(zdot ** 2 + v0sq)
    return ca.vertcat(fx, fy, fz)


def point_kinematics(model: OsimModel, q, qd, points: Sequence[ContactPoint]):
    """(positions, velocities) in ground, each 3 x n, of the contact ``points`` at (q, qd)."""
    poses = kin.body_poses(model, q)
    twists = kin.body_velocities(model, q, qd)
    pos = [kin.station_position(model, q, p.body, p.location_m, poses) for p in points]
    vel = [kin.station_velocity(model, q, qd, p.body, p.location_m, poses, twists) for p in points]
    return ca.horzcat(*pos), ca.horzcat(*vel)


def contact_forces(model: OsimModel, q, qd, c: ContactParameters,
                   points: Sequence[ContactPoint] | None = None):
    """(positions 3 x n, forces 3 x n) of the contact points (default: ``hamner_contact_points``)
    at the state (q, qd)."""
    points = hamner_contact_points() if points is None else tuple(points)
    pos, vel = point_kinematics(model, q, qd, points)
    return pos, contact_force(pos, vel, c)
