"""Virtual subjects (chapter IV): random body mass and BMI, height from both, and muscle-parameter
factors with a 5 % standard deviation.

  mass ~ N(75, 10) kg,  BMI ~ N(23, 2.7) kg/m^2,  height = sqrt(mass / BMI) m
  factor ~ N(1, sd) for Fmax, Lceopt, vmax, activation time, deactivation time and the squared
  force-length width, per muscle, the same on both legs
Subject i is drawn from its own stream seeded by (seed, i): the same seed always gives the same
subjects, and adding subjects to a study leaves the earlier ones unchanged.  A drawn mass outside
10-300 kg, height outside 0.5-3 m or a non-positive muscle factor is refused (SubjectError).
A model with other muscles (the 3D model of task gait3d) draws its factors with :func:`pair_factors`
from a second stream of the subject, (seed, i, MODEL_MUSCLE_STREAM): one factor per muscle pair (a
muscle's left and right share it, as the planar legs do), independent of the planar draws.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MASS_KG = (10.0, 300.0)   # plausible bodies; wider than listed subjects allow (tails of N())
HEIGHT_M = (0.5, 3.0)
FACTOR_NAMES = ("fmax", "lceopt", "vmax", "t_act", "t_deact", "width_sq")
MUSCLES_PER_LEG = 8
#: The third entropy word of a subject's second stream (:func:`pair_factors`).
MODEL_MUSCLE_STREAM = 3


class SubjectError(ValueError):
    """A drawn subject outside the allowed ranges; ``field`` is the subjects field to blame."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


@dataclass(frozen=True)
class VirtualSubject:
    """One subject: body mass (kg), height (m) and per-muscle factors (16 values each, right leg then
    left, keyed like the model's MuscleFactors fields)."""

    index: int
    mass_kg: float
    height_m: float
    muscle_factors: dict

    @property
    def bmi(self) -> float:
        return self.mass_kg / self.height_m ** 2


def virtual_subject(index: int, seed: int, mass=(75.0, 10.0), bmi=(23.0, 2.7),
                    muscle_sd: float = 0.05) -> VirtualSubject:
    """Subject ``index`` of the stream ``seed``; mass and bmi are (mean, SD)."""
    if index < 0:
        raise ValueError("subject index must be non-negative")
    rng = np.random.default_rng([seed, index])
    body_mass = rng.normal(*mass)
    body_bmi = rng.normal(*bmi)
    if not MASS_KG[0] < body_mass < MASS_KG[1]:
        raise SubjectError("mass_kg", f"subject {index}: drew a body mass of {body_mass:.4g} kg, outside "
                                      f"{MASS_KG[0]}-{MASS_KG[1]} kg; narrow the distribution")
    height = np.sqrt(body_mass / body_bmi) if body_bmi > 0 else np.nan
    if not HEIGHT_M[0] < height < HEIGHT_M[1]:
        raise SubjectError("bmi_kg_per_m2", f"subject {index}: drew a BMI of {body_bmi:.4g} kg/m^2 (height "
                                            f"{height:.3g} m, outside {HEIGHT_M[0]}-{HEIGHT_M[1]} m); "
                                            f"narrow the distribution")
    return VirtualSubject(index=index, mass_kg=float(body_mass), height_m=float(height),
                          muscle_factors=_muscle_factors(rng, muscle_sd, index))


def listed_subject(index: int, seed: int, height_m: float, mass_kg: float,
                   muscle_sd: float = 0.0) -> VirtualSubject:
    """A subject of given height and mass; muscle factors drawn from the stream (seed, index)."""
    rng = np.random.default_rng([seed, index])
    return VirtualSubject(index=index, mass_kg=float(mass_kg), height_m=float(height_m),
                          muscle_factors=_muscle_factors(rng, muscle_sd, index))


def pair_factors(seed: int, index: int, pairs: int, muscle_sd: float) -> dict:
    """Factors ~ N(1, muscle_sd) of ``pairs`` muscle pairs for each of FACTOR_NAMES (name -> tuple of
    ``pairs`` values) from the stream (seed, index, MODEL_MUSCLE_STREAM) of subject ``index``."""
    rng = np.random.default_rng([seed, index, MODEL_MUSCLE_STREAM])
    return {name: tuple(leg.tolist()) for name, leg in _draws(rng, muscle_sd, index, pairs).items()}


def _draws(rng, muscle_sd: float, index: int, count: int) -> dict:
    """name -> ``count`` factors ~ N(1, muscle_sd) (all 1 for muscle_sd 0), per FACTOR_NAMES in turn."""
    factors = {}
    for name in FACTOR_NAMES:
        leg = rng.normal(1.0, muscle_sd, count) if muscle_sd > 0 else np.ones(count)
        if np.any(leg <= 0):
            raise SubjectError("muscle_sd", f"subject {index}: drew a non-positive {name} factor; muscle_sd too large")
        factors[name] = leg
    return factors


def _muscle_factors(rng, muscle_sd: float, index: int) -> dict:
    return {name: tuple(np.concatenate([leg, leg]).tolist())
            for name, leg in _draws(rng, muscle_sd, index, MUSCLES_PER_LEG).items()}


def virtual_subjects(count: int, seed: int, **distributions) -> list[VirtualSubject]:
    """Subjects 0 .. count-1 of the stream ``seed`` (keyword arguments as ``virtual_subject``)."""
    if count < 1:
        raise ValueError("the number of subjects must be at least 1")
    return [virtual_subject(i, seed, **distributions) for i in range(count)]
