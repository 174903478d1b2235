"""Options of the standing3d task (:class:`Standing3DOptions`): static standing of the 3D model of
chapter IV (`gaitstudy.model.osim.gait3d.Gait3D`, `gaitstudy.model.osim.standing`), sections model,
subject, start and solver.

The subject is an option here, not the study's ``subjects`` (whose virtual subjects are planar
height/mass bodies with 16-muscle factors and which the study schema gives to the gait tasks only):
``subject: {mass_kg, bmi_kg_per_m2}`` scales the 3D model as section 4.2.3 does (height sqrt(mass /
BMI), length factor height / the model's reference height 1.779 m, mass factor mass / 74.96 kg);
the muscle parameters keep their file values (no +-5 % factors).  A study sweeps subjects as a factor
whose levels set ``subject``.  The default subject is the unscaled Hamner model itself.

Knee alignment (chapter IV, Table III) exists only on the prosthesis side: a non-zero
``model.alignment`` value with ``model.prosthesis: none`` is refused, naming that value.  Signs (modifications.ALIGNMENT_AXES, the same meaning on
either side): flexion > 0 moves the distal tibia posteriorly (like knee flexion; < 0 is extension),
abduction > 0 moves the distal tibia laterally, away from the midline (valgus; < 0 is adduction),
rotation > 0 is internal rotation (the tibia's anterior side turns medially; < 0 external),
anterior > 0 translates the tibia anteriorly, lateral > 0 translates it laterally (away from the
midline; < 0 is medial).  Rotations are body-fixed in the order flexion, abduction, rotation,
between the knee's child frame and the tibia; the translation is not rotated.
"""

from __future__ import annotations

import math
from typing import Literal, Optional

from pydantic import Field, field_validator, model_validator

from . import Flag, Integer, Iterations, Number, RuleError, Section, Tolerance, none_is_empty, register
from ...study.subjects import HEIGHT_M

#: Largest alignment rotation (deg) and translation (mm) of model.alignment (Table III goes to 10 deg
#: and 20 mm; chapter IV found 15 deg unwalkable).
MAX_ALIGNMENT_DEG = 20.0
MAX_ALIGNMENT_MM = 30.0
#: Body mass (kg) and BMI (kg/m^2) of subject; the height sqrt(mass / BMI) must lie within HEIGHT_M.
MASS_KG = (20.0, 250.0)
BMI_KG_PER_M2 = (10.0, 60.0)
#: The unscaled Hamner 2010 model (gait3d docstring): its mass and reference height.
MODEL_MASS_KG = 74.9646
MODEL_HEIGHT_M = 1.779


class AlignmentOptions(Section):
    """Knee alignment of the prosthesis (socket) side, applied at the knee (chapter IV, Table III)."""

    flexion_deg: Number = Field(0.0, ge=-MAX_ALIGNMENT_DEG, le=MAX_ALIGNMENT_DEG,
                                description=f"flexion (+) / extension (-) of the socket (deg), "
                                            f"+-{MAX_ALIGNMENT_DEG:g}; + moves the distal tibia posteriorly")
    abduction_deg: Number = Field(0.0, ge=-MAX_ALIGNMENT_DEG, le=MAX_ALIGNMENT_DEG,
                                  description=f"abduction (+) / adduction (-) (deg), +-{MAX_ALIGNMENT_DEG:g}; "
                                              "+ moves the distal tibia laterally, away from the midline")
    rotation_deg: Number = Field(0.0, ge=-MAX_ALIGNMENT_DEG, le=MAX_ALIGNMENT_DEG,
                                 description=f"internal (+) / external (-) rotation (deg), +-{MAX_ALIGNMENT_DEG:g}; "
                                             "+ turns the tibia's anterior side medially")
    anterior_mm: Number = Field(0.0, ge=-MAX_ALIGNMENT_MM, le=MAX_ALIGNMENT_MM,
                                description=f"anterior (+) / posterior (-) translation of the tibia (mm), "
                                            f"+-{MAX_ALIGNMENT_MM:g}")
    lateral_mm: Number = Field(0.0, ge=-MAX_ALIGNMENT_MM, le=MAX_ALIGNMENT_MM,
                               description=f"lateral (+) / medial (-) translation of the tibia (mm), "
                                           f"+-{MAX_ALIGNMENT_MM:g}")

    def blocks(self) -> dict[str, float]:
        """The Gait3D parameter blocks alignment_* (rad, m)."""
        return {"alignment_flexion": math.radians(self.flexion_deg),
                "alignment_abduction": math.radians(self.abduction_deg),
                "alignment_rotation": math.radians(self.rotation_deg),
                "alignment_ap": self.anterior_mm / 1000.0, "alignment_ml": self.lateral_mm / 1000.0}


class ModelOptions(Section):
    """The 3D model variant: able-bodied, or a transtibial prosthesis on one side with its alignment."""

    prosthesis: Literal["none", "right", "left"] = Field(
        "none", description="none: able-bodied; right | left: transtibial prosthesis on that side (its 12 "
                            "lower-leg muscles removed, ankle 600 N m/rad and 15 N m s/rad)")
    alignment: AlignmentOptions = Field(
        default_factory=AlignmentOptions,
        description="knee alignment of the prosthesis side; a non-zero value needs a prosthesis (the able-bodied "
                    "model has no socket); default: the reference alignment (all zero)")

    @field_validator("alignment", mode="before")
    @classmethod
    def _empty(cls, value):
        return none_is_empty(value)

    @model_validator(mode="after")
    def _alignment_needs_prosthesis(self):
        if self.prosthesis == "none":
            for name, value in self.alignment.model_dump().items():
                if value != 0:
                    raise RuleError(("alignment", name), f"a knee alignment needs a prosthesis (model.prosthesis: "
                                                         f"right or left); the able-bodied model has none, got {value:g}")
        return self

    @property
    def side(self) -> Optional[str]:
        """Gait3D's prosthesis_side: None, 'r' or 'l'."""
        return None if self.prosthesis == "none" else self.prosthesis[0]


class SubjectOptions(Section):
    """The body (section 4.2.3 scaling: height sqrt(mass / BMI)); default the unscaled Hamner model."""

    mass_kg: Number = Field(MODEL_MASS_KG, ge=MASS_KG[0], le=MASS_KG[1],
                            description=f"body mass (kg), {MASS_KG[0]:g}..{MASS_KG[1]:g}")
    bmi_kg_per_m2: Number = Field(round(MODEL_MASS_KG / MODEL_HEIGHT_M ** 2, 4), ge=BMI_KG_PER_M2[0],
                                  le=BMI_KG_PER_M2[1],
                                  description=f"body mass index (kg/m^2), {BMI_KG_PER_M2[0]:g}..{BMI_KG_PER_M2[1]:g}; "
                                              f"height sqrt(mass / BMI) within {HEIGHT_M[0]:g}..{HEIGHT_M[1]:g} m")

    @model_validator(mode="after")
    def _height(self):
        height = math.sqrt(self.mass_kg / self.bmi_kg_per_m2)
        if not HEIGHT_M[0] <= height <= HEIGHT_M[1]:
            raise RuleError(("bmi_kg_per_m2",), f"gives a height of {height:.3g} m (sqrt(mass / BMI)), outside "
                                                f"{HEIGHT_M[0]:g}..{HEIGHT_M[1]:g} m")
        return self

    @property
    def height_m(self) -> float:
        return math.sqrt(self.mass_kg / self.bmi_kg_per_m2)


class StartOptions(Section):
    """The starts of the solve: the guess job's posture (if the job has one, scaled to this body), then
    ``guess``, then the other kind; standing has several local optima (e.g. a TTA posture leaning on
    the intact leg), so by default every start is solved and the lowest objective kept."""

    guess: Literal["reference_body", "default"] = Field(
        "reference_body", description="reference_body: solve the unscaled body (same model and alignment) from "
                                      "the default posture first, then the subject from it (scaled); default: "
                                      "the subject from the default posture directly "
                                      "(standing.initial_guess)")
    keep: Literal["lowest", "first"] = Field(
        "lowest", description="lowest: solve from every start and keep the successful solve of lowest objective; "
                              "first: stop at the first successful start")
    fallback: Flag = Field(True, description="with keep: first, try the next start after a failed one; false: "
                                             "only the first start (the guess job's posture if there is one)")


class SolverOptions(Section):
    """IPOPT settings of the standing solve (the constraint rows are in body weights)."""

    tol: Tolerance = Field(1e-9, description="IPOPT tol, 0 < tol <= 1")
    max_iter: Iterations = Field(1000, description="IPOPT iteration limit per solve, 1..100000")
    print_level: Integer = Field(0, ge=0, le=12, description="IPOPT output 0..12")


@register
class Standing3DOptions(Section):
    """Options of the standing3d task (static standing of the 3D model).  All fields are optional."""

    model: ModelOptions = Field(default_factory=ModelOptions)
    subject: SubjectOptions = Field(default_factory=SubjectOptions)
    start: StartOptions = Field(default_factory=StartOptions)
    solver: SolverOptions = Field(default_factory=SolverOptions)

    @field_validator("model", "subject", "start", "solver", mode="before")
    @classmethod
    def _empty(cls, value):
        return none_is_empty(value)
