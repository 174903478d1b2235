"""Passive joint moments of the three-dimensional model (dissertation section 4.2.1), per
coordinate q (rad; moments in N m, positive in the direction of increasing q):

  T_pas = -k_q f+(q - q_max)^2 + k_q f+(q_min - q)^2 - k_lin (q - q_ref) - b qdot
  f+(x) = (x + sqrt(x^2 + e^2)) / 2     (``gaitstudy.model.passive.soft_positive``)

- Outside the range of motion [q_min, q_max] a quadratic spring, k_q = 5000 N m/rad^2 (text):
  f+(x)^2 is a smooth (C-infinity) version of max(x, 0)^2, as the planar range-of-motion moment
  smooths max(x, 0); its transition e is the planar model's 2 degrees. Inside the range the
  quadratic term is k_q e^4 / (16 x^2) to leading order at a distance x from the nearer bound
  (5e-3 N m at 0.3 rad); at a bound it is k_q e^2 / 4 (1.5 N m, e.g. at the elbow's q = 0).
- Over the whole range a linear spring k_lin = 1 N m/rad (text: "added to each joint ... active for
  the full range of motion"). The text gives no reference angle; q_ref = 0, the model's neutral
  upright posture, which is also the neutral angle of the prosthetic ankle spring that replaces
  this linear spring (chapter III) and the angle at which the prosthetic MTP and subtalar joints
  are held. (It does not move when a range is narrowed for muscle wrapping, as the middle of the
  range would.)
- No damping (b = 0) except the prosthetic ankle: the text names none.
- Coordinates without a passive moment (``free``): all translational coordinates and, in
  ``for_model``, every coordinate of a joint whose parent is ground (the pelvis's six: a moment
  between pelvis and ground would be an external load).

Prosthesis (``prosthesis_passive``; text): the prosthetic ankle's quadratic spring is disabled by
k_q = 1 N m/rad^2 and its linear spring becomes the prosthesis, 600 N m/rad and 15 N m s/rad;
the prosthetic-side MTP and subtalar joints are held by k_lin = 5000 N m/rad with k_q = 1.

Works with CasADi SX/MX/DM and numpy (a numeric q gives a DM), elementwise over coordinates.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Iterable, Sequence

import casadi as ca
import numpy as np

from gaitstudy.model.osim.arrays import per_entry
from gaitstudy.model.osim.elements import Coordinate, OsimModel
from gaitstudy.model.parameters import PassiveJointParameters
from gaitstudy.model.passive import soft_positive

K_QUADRATIC_NM_PER_RAD2 = 5000.0
K_LINEAR_NM_PER_RAD = 1.0
TRANSITION_RAD = math.radians(PassiveJointParameters().transition_deg)

PROSTHESIS_ANKLE_STIFFNESS_NM_PER_RAD = 600.0
PROSTHESIS_ANKLE_DAMPING_NMS_PER_RAD = 15.0
PROSTHESIS_FIXED_STIFFNESS_NM_PER_RAD = 5000.0
DISABLED_QUADRATIC_NM_PER_RAD2 = 1.0


@dataclass(frozen=True, eq=False)
class PassiveParameters:
    """Per-coordinate arrays in ``names`` order: range bounds (rad), quadratic stiffness
    (N m/rad^2), linear stiffness (N m/rad) and its reference angle (rad), damping (N m s/rad),
    transition of the smooth max (rad)."""

    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    k_quadratic: np.ndarray
    k_linear: np.ndarray
    linear_reference: np.ndarray
    damping: np.ndarray
    transition: np.ndarray

    _ARRAYS = ("lower", "upper", "k_quadratic", "k_linear", "linear_reference", "damping",
               "transition")

    def __post_init__(self) -> None:
        n = len(self.names)
        if len(set(self.names)) != n:
            raise ValueError("coordinate names must be unique")
        for name in self._ARRAYS:
            value = per_entry("passive", name, getattr(self, name), n)
            if name in ("k_quadratic", "k_linear", "damping") and np.any(value < 0):
                raise ValueError(f"passive parameter {name!r} must be non-negative")
            if name == "transition" and np.any(value <= 0):
                raise ValueError("passive parameter 'transition' must be positive")
            object.__setattr__(self, name, value)
        if np.any(self.lower >= self.upper):
            bad = [self.names[i] for i in np.flatnonzero(self.lower >= self.upper)]
            raise ValueError(f"passive ranges need lower < upper: {bad}")

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no coordinate {name!r} in the passive parameters") from None

    def replace(self, **changes) -> "PassiveParameters":
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return PassiveParameters(**values)

    def with_values(self, coordinate: str, **values: float) -> "PassiveParameters":
        """A copy with the named fields (e.g. k_linear=600.0) changed for one coordinate."""
        i = self.index(coordinate)
        changes = {}
        for key, value in values.items():
            if key not in self._ARRAYS:
                raise KeyError(f"no passive parameter {key!r}")
            arr = np.array(getattr(self, key))
            arr[i] = value
            changes[key] = arr
        return self.replace(**changes)

    @classmethod
    def for_coordinates(cls, coordinates: Iterable[Coordinate],
                        free: Iterable[str] = ()) -> "PassiveParameters":
        """Defaults of section 4.2.1 for each coordinate: its range from the model file,
        k_q = 5000 N m/rad^2, k_lin = 1 N m/rad about 0, no damping; coordinates named in ``free``
        and translational ones get no passive moment (k_q = k_lin = 0)."""
        coordinates = list(coordinates)
        free = set(free)
        unknown = free - {c.name for c in coordinates}
        if unknown:
            raise ValueError(f"no such coordinates: {sorted(unknown)}")
        active = np.array([c.name not in free and c.motion != "translational" for c in coordinates])
        return cls(
            names=tuple(c.name for c in coordinates),
            lower=[c.range[0] for c in coordinates],
            upper=[c.range[1] for c in coordinates],
            k_quadratic=np.where(active, K_QUADRATIC_NM_PER_RAD2, 0.0),
            k_linear=np.where(active, K_LINEAR_NM_PER_RAD, 0.0),
            linear_reference=np.zeros(len(coordinates)),
            damping=np.zeros(len(coordinates)),
            transition=np.full(len(coordinates), TRANSITION_RAD),
        )

    @classmethod
    def for_model(cls, model: OsimModel) -> "PassiveParameters":
        """``for_coordinates(model.coordinates())`` with the coordinates of joints on ground free."""
        free = [c.name for j in model.joints if j.parent.body == "ground" for c in j.coordinates]
        return cls.for_coordinates(model.coordinates(), free=free)


def prosthesis_passive(params: PassiveParameters, side: str = "r",
                       ankle: str | None = None, fixed: Sequence[str] | None = None) -> PassiveParameters:
    """The prosthesis changes of section 4.2.1 on one side ('r' or 'l'): the ankle (default
    ``ankle_angle_<side>``) gets k_q = 1 N m/rad^2, k_lin = 600 N m/rad about 0 and damping
    15 N m s/rad; the ``fixed`` joints (default ``mtp_angle_<side>``, ``subtalar_angle_<side>``)
    get k_q = 1 N m/rad^2 and k_lin = 5000 N m/rad about 0."""
    if side not in ("r", "l"):
        raise ValueError(f"side must be 'r' or 'l', got {side!r}")
    ankle = f"ankle_angle_{side}" if ankle is None else ankle
    fixed = (f"mtp_angle_{side}", f"subtalar_angle_{side}") if fixed is None else tuple(fixed)
    out = params.with_values(ankle, k_quadratic=DISABLED_QUADRATIC_NM_PER_RAD2,
                             k_linear=PROSTHESIS_ANKLE_STIFFNESS_NM_PER_RAD, linear_reference=0.0,
                             damping=PROSTHESIS_ANKLE_DAMPING_NMS_PER_RAD)
    for name in fixed:
        out = out.with_values(name, k_quadratic=DISABLED_QUADRATIC_NM_PER_RAD2,
                              k_linear=PROSTHESIS_FIXED_STIFFNESS_NM_PER_RAD, linear_reference=0.0)
    return out


def _col(values):
    if isinstance(values, (ca.SX, ca.MX, ca.DM)):
        return values
    return ca.DM(np.asarray(values, dtype=float).reshape(-1, 1))


def passive_moments(q, qd, p: PassiveParameters):
    """T_pas (N m) per coordinate of ``p`` (q in rad, qd in rad/s, both in ``p.names`` order):
    -k_q f+(q - q_max)^2 + k_q f+(q_min - q)^2 - k_lin (q - q_ref) - b qdot."""
    q, qd = _col(q), _col(qd)
    e = _col(p.transition)
    over = soft_positive(q - _col(p.upper), e)
    under = soft_positive(_col(p.lower) - q, e)
    kq = _col(p.k_quadratic)
    return (-kq * over ** 2 + kq * under ** 2 - _col(p.k_linear) * (q - _col(p.linear_reference))
            - _col(p.damping) * qd)
