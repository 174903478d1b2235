"""Options of the gait3d task (:class:`Gait3DOptions`): predictive 3D gait of chapter IV (section 4.2)
with the 3D model (`gaitstudy.model.osim.gait3d.Gait3D`), sections model, subject, problem, start and
solver.

The model (prosthesis side, knee alignment with its signs and refusals) and the subject (mass, BMI)
are the standing3d task's sections (:mod:`.standing3d`), the model with eq 4.4-4.5's friction
velocity added.  ``subject`` is the body only when the study has no ``subjects:``; a study subject
(mass, height, its own muscle factors) takes its place.

Objective (eq 4.14a) J = J_tra + W_eff J_eff + W_tru J_tru + W_sho J_sho, plus W_reg times eq 2.17's
regularisation: ``problem.weights`` names the terms (:data:`GAIT3D_TERMS`, the collocation core's
terms the 3D model provides; eq 4.14c's volume weighting of the effort is the 3D collocation spec's).
Defaults (:data:`EQ_4_14_WEIGHTS`): tracking 1, effort 150, trunk 0.5, shoulder 10 (section 4.2.2)
and regularisation 1e-3 instead of the text's W_reg = 1.  Our eq 2.17 acts on the unscaled states and
controls, where the joint velocities (rad/s) dominate it and their jumps at foot contact make it grow
with the number of points: measured 9 at 8 points (other weighted terms 0.46 in all), 45-60 at 20
points (ABLE and TTA/REF of a virtual subject at v0 1e-3 m/s: 83 % from the velocities; other terms
0.32-0.44), so W_reg = 1 would be the objective; 1e-3, the weight the 3D core's tests converge with,
adds 2 % at 8 points and 12 % at 20 (measured 2026-12-23).  The metabolic and asymmetry terms are
not available for the 3D model (its collocation spec refuses them: planar parameter layout and joint
order).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from ...ocp.problem import SCHEMES, TERMS, GaitProblem
from . import Integer, Number, Section, Tolerance, none_is_empty, register
from .gait import MAX_NODES, MAX_WEIGHT, Duration, Speed, Weight, _increasing
from .gait import SolverOptions as GaitSolverOptions
from .standing3d import ModelOptions as StandingModelOptions
from .standing3d import SubjectOptions

#: The collocation core's terms the 3D model cannot provide (gait3d_interface.UNSUPPORTED_TERMS, spelt
#: here because that module imports CasADi; tests/tasks/test_gait3d_task.py checks they agree).
UNSUPPORTED_TERMS = ("asymmetry", "metabolic")
#: The objective terms of problem.weights: the core's (ocp.problem.TERMS) less UNSUPPORTED_TERMS.
GAIT3D_TERMS = tuple(t for t in TERMS if t not in UNSUPPORTED_TERMS)
#: problem.weights' default: eq 4.14's weights (section 4.2.2) and the regularisation weight of the
#: module docstring.
EQ_4_14_WEIGHTS = {"tracking": 1.0, "effort": 150.0, "trunk": 0.5, "shoulder": 10.0, "regularisation": 1e-3}
#: Eq 4.4-4.5's v0 of the model (section 4.2.1; gait3d.FRICTION_VELOCITY_M_PER_S) and the steps of the
#: cold start's friction continuation (ocp.continuation.FRICTION_VELOCITIES, whose docstring has the
#: measurements), spelt here for the same reason as UNSUPPORTED_TERMS.
FRICTION_VELOCITY_M_PER_S = 1e-4
FRICTION_VELOCITIES_M_PER_S = (0.1, 0.03, 0.01, 0.003, 0.001, 3e-4)
FRICTION_VELOCITY_RANGE = (1e-6, 1.0)
MAX_FRICTION_STEPS = 20

FrictionVelocity = Annotated[Number, Field(ge=FRICTION_VELOCITY_RANGE[0], le=FRICTION_VELOCITY_RANGE[1])]
_RANGE = f"{FRICTION_VELOCITY_RANGE[0]:g}..{FRICTION_VELOCITY_RANGE[1]:g}"


class ModelOptions(StandingModelOptions):
    """The 3D model variant (prosthesis and knee alignment as in standing3d) and its contact friction."""

    friction_velocity_m_per_s: FrictionVelocity = Field(
        FRICTION_VELOCITY_M_PER_S,
        description=f"eq 4.4-4.5's v0 (m/s), {_RANGE}: the slip velocity of full friction; default the model's "
                    f"{FRICTION_VELOCITY_M_PER_S:g} (section 4.2.1); larger values smooth the contact (tests)")


class ProblemOptions(Section):
    """The optimal-control problem over one full gait cycle with a free duration (GaitProblem)."""

    nodes: Integer = Field(60, ge=4, le=MAX_NODES,
                           description=f"collocation points per gait cycle, 4..{MAX_NODES} (section 4.2.3: 60)")
    scheme: Literal[SCHEMES] = Field("backward_euler", description=" | ".join(SCHEMES) + " (section 4.2.3: "
                                                                   "backward_euler)")
    speed_m_per_s: Speed = Field(1.0, description="walking speed (m/s), 0..10 (section 4.2.3: 1 m/s)")
    duration_bounds_s: tuple[Duration, Duration] = Field(
        GaitProblem().duration_bounds_s, description="[min, max] of the free cycle duration (s), 0.01 <= min < "
                                                     "max <= 10")
    weights: dict[Literal[GAIT3D_TERMS], Weight] = Field(
        default_factory=lambda: dict(EQ_4_14_WEIGHTS),
        description=f"term -> weight 0..{MAX_WEIGHT:g} (replaces the default as a whole); terms "
                    f"{', '.join(GAIT3D_TERMS)}; "
                    "default eq 4.14's tracking 1, effort 150, trunk 0.5, shoulder 10 and regularisation 1e-3")

    @field_validator("duration_bounds_s")
    @classmethod
    def _duration_order(cls, value):
        return _increasing(value, "duration_bounds_s")


class StartOptions(Section):
    """The start of a job without a guess job (``guess``): the 3D reference data
    (`ocp.guess.reference_data`: its 17 angles, pelvis height from its vertical GRF, on the unscaled
    body), the body's standing posture at every point (`tasks.gait3d.standing_start`), or a shipped 3D
    solution (gaitstudy/data/reference_gait3d*.npz, carried to the body and
    resampled to the problem's points and speed as a guess job's solution); then solved with eq
    4.4-4.5's v0 at each of ``friction_velocities_m_per_s`` above model.friction_velocity_m_per_s and
    then at it (`ocp.continuation.friction_continuation`).  A job with a guess job solves from that
    job's solution at each of ``warm_friction_velocities_m_per_s`` above the model's v0 (none by
    default) and then at model.friction_velocity_m_per_s."""

    guess: Literal["reference_data", "standing", "reference", "reference_20"] = Field(
        "reference_data", description="reference_data | standing | reference | reference_20: the 3D reference "
                                      "data, the body's static standing posture at every point (section 4.2.3), "
                                      "or an able-bodied solution shipped with gaitstudy at 1 m/s (reference: 8 "
                                      "points, v0 0.1 m/s; reference_20: 20 points, v0 1e-3 m/s)")
    friction_velocities_m_per_s: tuple[FrictionVelocity, ...] = Field(
        FRICTION_VELOCITIES_M_PER_S, max_length=MAX_FRICTION_STEPS,
        description=f"decreasing friction velocities v0 (m/s, each {_RANGE}), at most {MAX_FRICTION_STEPS}; "
                    "those not above the model's are skipped; [] solves at the model's v0 directly (which "
                    "ended in IPOPT's restoration from the reference data at 20 points)")

    warm_friction_velocities_m_per_s: tuple[FrictionVelocity, ...] = Field(
        (), max_length=MAX_FRICTION_STEPS,
        description=f"decreasing friction velocities v0 (m/s, each {_RANGE}), at most {MAX_FRICTION_STEPS}, for "
                    "a job with a guess job: the contact smoothed again before the model's v0 (those not above it "
                    "are skipped); [] (the default) solves at the model's v0 directly")

    @field_validator("friction_velocities_m_per_s", "warm_friction_velocities_m_per_s")
    @classmethod
    def _decreasing(cls, value):
        if any(b >= a for a, b in zip(value, value[1:])):
            raise ValueError(f"must decrease strictly, got {list(value)}")
        return value


class SolverOptions(GaitSolverOptions):
    """IPOPT settings (SolverSettings; tolerances apply to the scaled problem).  ``compile``: the 3D
    point Jacobian and Hessian are compiled in column blocks (ocp.point_blocks), about 8 min of gcc per
    model (ABLE, TTA) the first time on this machine, then cached."""

    tol: Tolerance = Field(1e-4, description="IPOPT tol, 0 < tol <= 1; default 1e-4 (gaitstudy.tasks.gait3d's "
                                             "docstring: 1e-6 measured)")


@register
class Gait3DOptions(Section):
    """Options of the gait3d task (predictive 3D gait, section 4.2).  All fields are optional."""

    model: ModelOptions = Field(default_factory=ModelOptions)
    subject: SubjectOptions = Field(default_factory=SubjectOptions)
    problem: ProblemOptions = Field(default_factory=ProblemOptions)
    start: StartOptions = Field(default_factory=StartOptions)
    solver: SolverOptions = Field(default_factory=SolverOptions)

    @field_validator("model", "subject", "problem", "start", "solver", mode="before")
    @classmethod
    def _empty(cls, value):
        return none_is_empty(value)

    @model_validator(mode="after")
    def _builds(self):
        self.gait_problem()  # GaitProblem's own checks
        return self

    def gait_problem(self) -> GaitProblem:
        p = self.problem
        return GaitProblem(nodes=p.nodes, scheme=p.scheme, cycle="full", speed_m_per_s=p.speed_m_per_s,
                           duration_bounds_s=p.duration_bounds_s, weights=dict(p.weights),
                           solver=self.solver.build())
