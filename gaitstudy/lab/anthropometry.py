"""Winter's segment inertial parameters (Winter, Biomechanics and Motor Control of Human Movement,
table 4.1 of the 4th edition), the same numbers the gait model's scaling uses (model/scaling.py).

  segment  from -> to (segment length L)                 mass / body mass  COM from proximal  k / L
  foot     ankle -> metatarsal head II                   0.0145            0.50               0.475
  shank    femoral condyles -> medial malleolus          0.0465            0.433              0.302
  thigh    greater trochanter -> femoral condyles        0.100             0.433              0.323
  hat      greater trochanter -> glenohumeral joint      0.678             0.626              0.496
(hat = head, arms and trunk; "leg" is accepted for the shank.)  The centre of mass lies at
proximal + com_fraction (distal - proximal); the moment of inertia about it is I = m (k L)^2 (kg m^2)
with the radius of gyration k a fraction of L, L the mean measured length over the trial.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import LabDataError

WINTER_TABLE = {
    "foot": (0.0145, 0.50, 0.475),
    "shank": (0.0465, 0.433, 0.302),
    "thigh": (0.100, 0.433, 0.323),
    "hat": (0.678, 0.626, 0.496),
}
ALIASES = {"leg": "shank"}


@dataclass(frozen=True)
class SegmentInertia:
    """Mass (kg), centre of mass and radius of gyration about it as fractions of segment length."""

    mass_kg: float
    com_fraction: float
    gyration_fraction: float

    def moment_of_inertia(self, length_m: float) -> float:
        """I = m (k L)^2 about the centre of mass (kg m^2) for segment length L (m)."""
        return self.mass_kg * (self.gyration_fraction * length_m) ** 2


def winter_segment(name: str, body_mass_kg: float) -> SegmentInertia:
    """Winter's parameters of segment ``name`` (module table) for a body of ``body_mass_kg``."""
    key = ALIASES.get(name.lower(), name.lower())
    if key not in WINTER_TABLE:
        raise LabDataError(None, "segment", f"unknown segment {name!r}; known: "
                                            f"{', '.join(sorted(WINTER_TABLE) + sorted(ALIASES))}")
    if not body_mass_kg > 0:
        raise LabDataError(None, "body mass", f"must be positive, got {body_mass_kg} kg")
    mass_fraction, com, gyration = WINTER_TABLE[key]
    return SegmentInertia(mass_fraction * body_mass_kg, com, gyration)
