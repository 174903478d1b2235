"""Options of the gait task (:class:`GaitOptions`): sections model, problem, solver, start and accept.

Every default is read from the dataclass the section builds (``gaitstudy.model.parameters``,
``gaitstudy.ocp.problem``), so it is stated once.  The subject (height, mass, muscle factors) is not
an option: it comes from the job spec (:meth:`GaitOptions.parameters`).
"""

from __future__ import annotations

from dataclasses import fields
from functools import lru_cache
from typing import Annotated, ClassVar, Literal, Optional, Union

from pydantic import Field, field_validator, model_validator

from ...model import layout
from ...model.parameters import (ACTUATIONS, ContactParameters, ModelParameters, MuscleConstants,
                                 MuscleFactors, PassiveJointParameters, ProsthesisParameters)
from ...model.scaling import scale_body
from ...ocp.problem import (CYCLES, DEFAULT_SPEEDS, EFFORT_OF, HESSIANS, METABOLIC_MODELS, METABOLIC_PER,
                            MUMPS_SCALINGS, SCHEMES, TERMS, TERMS_3D, GaitProblem, SolverSettings)
from . import (Flag, Integer, Iterations, MuInit, NonNegative, Number, RuleError, Section, Tolerance, none_is_empty,
               register)

#: Upper limit of ``problem.nodes`` (the NLP grows linearly: about 66 variables per node).
MAX_NODES = 1000
#: At most this many continuation speeds in ``start.speeds`` (each is one solve).
MAX_SPEEDS = 20
#: Walking speeds (problem.speed_m_per_s, start.speeds) up to this (m/s; sprinting is about 10).
MAX_SPEED_M_PER_S = 10.0
#: Gait cycle durations (problem.duration_s, duration_bounds_s) within this (s).
DURATION_S = (0.01, 10.0)
#: Largest weight of an objective term, and largest eps of an upper bound on one (a term is a cost, >= 0).
MAX_WEIGHT = 1e6
#: Largest magnitude of a bound in problem.bounds (an NLP variable bound; IPOPT reads 1e19 as none).
MAX_BOUND = 1e6
#: The body the options are checked with when no subject is given (the gait2d reference).
REFERENCE_SUBJECT = {"height_m": 1.80, "mass_kg": 75.0, "muscle_factors": {}}

_MODEL = {f.name: f.default for f in fields(ModelParameters) if f.name in ("actuation", "gravity_m_per_s2")}
_CONTACT, _PASSIVE, _MUSCLE = ContactParameters(), PassiveJointParameters(), MuscleConstants()
_PROSTHESIS, _SOLVER, _PROBLEM = ProsthesisParameters(), SolverSettings(), GaitProblem()

Angle = Annotated[Number, Field(ge=-180, le=180)]
Bound = Annotated[Number, Field(ge=-MAX_BOUND, le=MAX_BOUND)]
Speed = Annotated[NonNegative, Field(le=MAX_SPEED_M_PER_S)]
Duration = Annotated[Number, Field(ge=DURATION_S[0], le=DURATION_S[1])]
Weight = Annotated[NonNegative, Field(le=MAX_WEIGHT)]
_SCALINGS = ", ".join(map(str, MUMPS_SCALINGS))  # solver.mumps_scaling's values, as text
PLANAR_TERMS = tuple(t for t in TERMS if t not in TERMS_3D)  # the planar model's objective terms
Term = Literal[PLANAR_TERMS]


def _increasing(value: tuple, what: str) -> tuple:
    if not value[0] < value[1]:
        raise ValueError(f"{what} needs min < max, got [{value[0]:g}, {value[1]:g}]")
    return value


class _Part(Section):
    """A section that builds the model-parameter dataclass named by ``_builds``."""

    builds: ClassVar[type]

    def build(self):
        return self.builds(**self.model_dump())


class ContactOptions(_Part):
    """Ground contact at heel and toe (eq 2.29-2.31); defaults of ContactParameters."""

    builds = ContactParameters
    stiffness_n_per_m: NonNegative = Field(_CONTACT.stiffness_n_per_m, le=1e8,
                                           description="contact stiffness k1 (N/m), 0..1e8")
    damping_s_per_m: NonNegative = Field(_CONTACT.damping_s_per_m, le=1000,
                                         description="contact damping (s/m), 0..1000")
    ground_spring_n_per_m: NonNegative = Field(_CONTACT.ground_spring_n_per_m, le=1e6,
                                               description="small spring above the ground (N/m), 0..1e6")
    transition_m: Number = Field(_CONTACT.transition_m, ge=1e-6, le=0.1,
                                 description="smoothing depth of the contact (m), 1e-6..0.1")
    friction: NonNegative = Field(_CONTACT.friction, le=10, description="friction coefficient, 0..10")
    friction_velocity_m_per_s: Number = Field(_CONTACT.friction_velocity_m_per_s, ge=1e-6, le=10,
                                              description="slip velocity of full friction (m/s), 1e-6..10")


class PassiveOptions(_Part):
    """Range-of-motion moments of the joints; defaults of PassiveJointParameters."""

    builds = PassiveJointParameters
    hip_range_deg: tuple[Angle, Angle] = Field(_PASSIVE.hip_range_deg,
                                               description="[min, max] hip angle (deg), -180 <= min < max <= 180")
    knee_range_deg: tuple[Angle, Angle] = Field(_PASSIVE.knee_range_deg,
                                                description="[min, max] knee angle (deg), -180 <= min < max <= 180")
    ankle_range_deg: tuple[Angle, Angle] = Field(_PASSIVE.ankle_range_deg,
                                                 description="[min, max] ankle angle (deg), -180 <= min < max <= 180")
    stiffness_nm_per_rad: NonNegative = Field(_PASSIVE.stiffness_nm_per_rad, le=1e6,
                                              description="stiffness beyond the range (N m/rad), 0..1e6")
    transition_deg: Number = Field(_PASSIVE.transition_deg, ge=1e-3, le=90,
                                   description="smoothing width (deg), 1e-3..90")
    damping_nms_per_rad: NonNegative = Field(_PASSIVE.damping_nms_per_rad, le=1000,
                                             description="joint damping (N m s/rad), 0..1000")

    @field_validator("hip_range_deg", "knee_range_deg", "ankle_range_deg")
    @classmethod
    def _min_below_max(cls, value, info):
        return _increasing(value, info.field_name)


class MuscleConstantOptions(_Part):
    """Constants shared by all muscles (section 2.6.1); defaults of MuscleConstants."""

    builds = MuscleConstants
    vmax_lceopt_per_s: Number = Field(_MUSCLE.vmax_lceopt_per_s, ge=0.1, le=100,
                                      description="maximal shortening velocity (Lceopt/s), 0.1..100")
    hill_a: Number = Field(_MUSCLE.hill_a, ge=1e-3, le=10,
                           description="Hill's a/Fiso of the force-velocity curve, 1e-3..10")
    gmax: Number = Field(_MUSCLE.gmax, gt=1, le=10, description="eccentric force plateau (Fiso), > 1, <= 10")
    kpee: NonNegative = Field(_MUSCLE.kpee, le=1000, description="PEE stiffness (Fiso per Lceopt^2), 0..1000")
    umax: Number = Field(_MUSCLE.umax, ge=1e-3, le=1, description="SEE strain at Fiso, 1e-3..1")
    k_linear_fiso_per_m: NonNegative = Field(_MUSCLE.k_linear_fiso_per_m, le=1000,
                                             description="linear SEE/PEE stiffness (Fiso/m), 0..1000")
    damping_fiso_s_per_lceopt: NonNegative = Field(_MUSCLE.damping_fiso_s_per_lceopt, le=10,
                                                   description="CE damping (Fiso s/Lceopt), 0..10")
    c1_per_s: NonNegative = Field(_MUSCLE.c1_per_s, le=1000,
                                  description="activation rate constant c1 (1/s), 0..1000")
    c2_per_s: Number = Field(_MUSCLE.c2_per_s, ge=1e-3, le=1000,
                             description="deactivation rate constant c2 (1/s), 1e-3..1000")


class ProsthesisOptions(_Part):
    """Transtibial prosthesis on one side (chapter III); defaults of ProsthesisParameters."""

    builds = ProsthesisParameters
    side: Literal[layout.SIDES] = Field(_PROSTHESIS.side, description="right | left")
    ankle_stiffness_nm_per_rad: NonNegative = Field(_PROSTHESIS.ankle_stiffness_nm_per_rad, le=1e5,
                                                    description="prosthetic ankle stiffness K (N m/rad), 0..1e5")
    ankle_damping_nms_per_rad: NonNegative = Field(_PROSTHESIS.ankle_damping_nms_per_rad, le=1000,
                                                   description="prosthetic ankle damping B (N m s/rad), 0..1000")
    ankle_neutral_deg: Number = Field(_PROSTHESIS.ankle_neutral_deg, ge=-90, le=90,
                                      description="neutral ankle angle (deg), -90..90")
    alignment_flexion_deg: Number = Field(_PROSTHESIS.alignment_flexion_deg, ge=-90, le=90,
                                          description="socket flexion, applied at the knee (deg), -90..90")
    alignment_translation_mm: Number = Field(_PROSTHESIS.alignment_translation_mm, ge=-500, le=500,
                                             description="anterior socket translation (mm), -500..500")


class ModelOptions(Section):
    """The musculoskeletal model (ModelParameters without the body, which the subject scales)."""

    actuation: Literal[ACTUATIONS] = Field(_MODEL["actuation"], description="muscles (16) | torques (6 joints)")
    gravity_m_per_s2: NonNegative = Field(_MODEL["gravity_m_per_s2"], le=100, description="gravity (m/s^2), 0..100")
    prosthesis: Optional[ProsthesisOptions] = Field(None, description="null: able-bodied; else prosthesis fields")
    contact: ContactOptions = Field(default_factory=ContactOptions)
    passive: PassiveOptions = Field(default_factory=PassiveOptions)
    muscle_constants: MuscleConstantOptions = Field(default_factory=MuscleConstantOptions)

    @field_validator("contact", "passive", "muscle_constants", mode="before")
    @classmethod
    def _empty(cls, value):
        return none_is_empty(value)


class ProblemOptions(Section):
    """The optimal-control problem (GaitProblem fields; the solver section fills its ``solver``)."""

    nodes: Integer = Field(_PROBLEM.nodes, ge=4, le=MAX_NODES,
                           description=f"collocation points per simulated interval, 4..{MAX_NODES}")
    scheme: Literal[SCHEMES] = Field(_PROBLEM.scheme, description=" | ".join(SCHEMES))
    cycle: Literal[CYCLES] = Field(_PROBLEM.cycle, description="full | half (left/right symmetric model only)")
    speed_m_per_s: Speed = Field(_PROBLEM.speed_m_per_s, description=f"walking speed (m/s), 0..{MAX_SPEED_M_PER_S:g}")
    duration_s: Optional[Duration] = Field(
        _PROBLEM.duration_s, description=f"cycle duration (s), {DURATION_S[0]:g}..{DURATION_S[1]:g}; null: free")
    duration_bounds_s: tuple[Duration, Duration] = Field(
        _PROBLEM.duration_bounds_s, description=f"[min, max] of a free duration (s), {DURATION_S[0]:g} <= min < max "
                                                f"<= {DURATION_S[1]:g}")
    weights: dict[Term, Weight] = Field(
        default_factory=lambda: dict(_PROBLEM.weights),
        description=f"term -> weight 0..{MAX_WEIGHT:g} (replaces the default as a whole); terms {', '.join(PLANAR_TERMS)}")
    upper_bounds: dict[Term, Weight] = Field(
        default_factory=dict, description=f"term -> eps, 0..{MAX_WEIGHT:g} (a term is a cost, >= 0): the constraint "
                                          "J_t <= eps instead of a weight")
    bounds: dict[str, tuple[Bound, Bound]] = Field(
        default_factory=dict, description="state or control name (model.layout) -> [lower, upper], "
                                          f"-{MAX_BOUND:g} <= lower <= upper <= {MAX_BOUND:g}")
    metabolic_model: Literal[METABOLIC_MODELS] = Field(_PROBLEM.metabolic_model, description=" | ".join(METABOLIC_MODELS))
    metabolic_per: Literal[METABOLIC_PER] = Field(_PROBLEM.metabolic_per, description="distance | time")
    metabolic_epsilon: Number = Field(_PROBLEM.metabolic_epsilon, ge=1e-6, le=10,
                                      description="smoothing of the metabolic term, 1e-6..10")
    effort_of: Literal[EFFORT_OF] = Field(_PROBLEM.effort_of, description="effort squares the excitations "
                                          "(eq 3.2) or the activations (eq 5.26; muscle-driven model only)")

    @field_validator("duration_bounds_s")
    @classmethod
    def _duration_order(cls, value):
        return _increasing(value, "duration_bounds_s")

    @field_validator("bounds")
    @classmethod
    def _bound_order(cls, value):
        for name, (lo, hi) in value.items():
            if lo > hi:
                raise RuleError((name,), f"lower bound {lo:g} exceeds upper bound {hi:g}")
        return value

    @model_validator(mode="after")
    def _asymmetry_needs_full_even_cycle(self):
        for section in ("weights", "upper_bounds"):
            if "asymmetry" in getattr(self, section) and (self.cycle != "full" or self.nodes % 2):
                raise RuleError((section, "asymmetry"), "the asymmetry term needs cycle: full and an even "
                                f"number of nodes (got cycle {self.cycle}, {self.nodes} nodes)")
        return self

    def build(self, solver: SolverSettings) -> GaitProblem:
        return GaitProblem(**{**self.model_dump(), "weights": dict(self.weights),
                              "upper_bounds": dict(self.upper_bounds), "bounds": dict(self.bounds)},
                           solver=solver)


class SolverOptions(_Part):
    """IPOPT settings (SolverSettings; tolerances apply to the scaled problem)."""

    builds = SolverSettings
    hessian: Literal[HESSIANS] = Field(_SOLVER.hessian, description=" | ".join(HESSIANS))
    tol: Tolerance = Field(_SOLVER.tol, description="IPOPT tol, 0 < tol <= 1")
    constraint_tol: Tolerance = Field(_SOLVER.constraint_tol, description="IPOPT constr_viol_tol, 0 < tol <= 1")
    max_iter: Iterations = Field(_SOLVER.max_iter, description="IPOPT iteration limit, 1..100000")
    mumps_pivot_order: Integer = Field(_SOLVER.mumps_pivot_order, ge=0, le=7,
                                       description="MUMPS ordering 0..7 (5: METIS, 7: automatic)")
    mumps_permuting_scaling: Integer = Field(_SOLVER.mumps_permuting_scaling, ge=0, le=7,
                                             description="MUMPS permuting scaling 0..7 (0: off, 7: automatic)")
    mumps_mem_percent: Integer = Field(_SOLVER.mumps_mem_percent, ge=0, le=10000,
                                       description="MUMPS working space beyond its estimate, % (IPOPT's default 1000)")
    mumps_scaling: Integer = Field(_SOLVER.mumps_scaling,
                                   description=f"MUMPS scaling of the KKT matrix, one of {_SCALINGS} "
                                               "(0: none, 1: diagonal, 7 and 8: iterative, 77: automatic)")
    perturb_always_cd: Flag = Field(_SOLVER.perturb_always_cd, description="constant constraint regularisation")
    max_soc: Integer = Field(_SOLVER.max_soc, ge=0, le=100,
                             description="IPOPT second-order corrections per trial step 0..100 (0: none)")
    print_level: Integer = Field(_SOLVER.print_level, ge=0, le=12, description="IPOPT output 0..12")
    mu_init: Optional[MuInit] = Field(_SOLVER.mu_init, description="IPOPT mu_init, in (0, 1000]; null: IPOPT's default "
                                      "0.1, or 1e-6 where a gait task's solve starts at a solution (the reference "
                                      "guess, a guess job)")
    bound_push: Optional[Number] = Field(_SOLVER.bound_push, gt=0, lt=1,
                                         description="IPOPT bound_push, in (0, 1); null: IPOPT's default "
                                                     "0.01, or 1e-8 from a solution (as mu_init)")
    bound_frac: Optional[Number] = Field(_SOLVER.bound_frac, gt=0, le=0.5,
                                         description="IPOPT bound_frac, in (0, 0.5]; null: IPOPT's default "
                                                     "0.01, or 1e-8 from a solution (as mu_init)")
    mu_strategy: Optional[Literal["monotone", "adaptive"]] = Field(
        _SOLVER.mu_strategy, description="IPOPT mu_strategy, monotone | adaptive; null: IPOPT's default monotone")
    compile: Flag = Field(_SOLVER.compile, description="compile the NLP's per-point derivative blocks to C (cached per machine)")

    @field_validator("mumps_scaling")
    @classmethod
    def _scaling(cls, value: int) -> int:
        if value not in MUMPS_SCALINGS:
            raise ValueError(f"must be one of {_SCALINGS}, got {value}")
        return value


class StartOptions(Section):
    """The initial guess when the job has no guess job."""

    guess: Literal["standing", "winter", "random", "random_gait", "reference"] = Field(
        "standing", description="standing posture, Winter's data, random (uniform at every point, seeded), "
                                "random_gait (a random periodic gait, seeded), or the stored reference solution")
    speeds: tuple[Speed, ...] = Field(
        DEFAULT_SPEEDS, max_length=MAX_SPEEDS,
        description=f"continuation speeds (m/s, each 0..{MAX_SPEED_M_PER_S:g}) solved before the problem's speed, "
                    f"at most {MAX_SPEEDS}; [] solves it directly")
    coarse_nodes: Union[Literal["auto", "off"], Integer] = Field(
        "auto", description="solve the speed continuation on this many points per simulated interval first, "
                            "then the problem's points from it: a number below problem.nodes (even with an "
                            "asymmetry term), off (or false), or auto (10 points per gait cycle for a muscle-driven "
                            "model started from standing or winter with a tracking term, when problem.nodes "
                            "is at least 3 times that; gaitstudy.ocp.continuation.coarse_nodes)")

    @field_validator("coarse_nodes", mode="before")
    @classmethod
    def _coarse(cls, value):
        if value is False:  # YAML reads an unquoted off as false
            return "off"
        if value in ("auto", "off") or (type(value) is int and value >= 4):
            return value
        raise ValueError(f"expected auto, off or an integer of at least 4, got {value!r}")


class AcceptOptions(Section):
    """When a solve that IPOPT ends as optimal counts as a success: IPOPT finds a local optimum, and a
    cold start can end in a poor one (a chain from standing that reaches a non-gait).  A rejected
    solve is a failed result (status 'rejected: <criterion>'), so the study's ``retry`` changes are
    tried and the jobs warm-started from it follow ``on_guess_failure``."""

    min_within_sd: Optional[Number] = Field(
        None, ge=0, le=1, description="every tracked signal (joint angles, GRF) within 1 SD of Winter's mean over "
                                      "at least this fraction of the cycle, 0..1; null: no check")
    max_objective: Optional[Number] = Field(None, description="the objective at most this (any finite number, only "
                                                              "compared); null: no check")


@register
class GaitOptions(Section):
    """Options of the gait task.  All fields are optional."""

    model: ModelOptions = Field(default_factory=ModelOptions)
    problem: ProblemOptions = Field(default_factory=ProblemOptions)
    solver: SolverOptions = Field(default_factory=SolverOptions)
    start: StartOptions = Field(default_factory=StartOptions)
    accept: AcceptOptions = Field(default_factory=AcceptOptions)

    @field_validator("model", "problem", "solver", "start", "accept", mode="before")
    @classmethod
    def _empty(cls, value):
        return none_is_empty(value)

    @model_validator(mode="after")
    def _consistent(self):
        if self.problem.cycle == "half" and self.model.prosthesis is not None:
            raise RuleError(("problem", "cycle"), "a half cycle assumes left/right symmetry; "
                                                  "a prosthesis model needs cycle: full")
        driven = self.model.actuation == "muscles"
        if self.problem.effort_of == "activations" and not driven:
            raise RuleError(("problem", "effort_of"), "the torque-driven model has no activations")
        names = set(layout.state_names(driven)) | set(layout.control_names(driven))
        for name in self.problem.bounds:
            if name not in names:
                raise RuleError(("problem", "bounds", name),
                                f"not a state or control of the {self.model.actuation}-driven model "
                                "(gaitstudy.model.layout.state_names / control_names)")
        _check_model(self.model)  # the dataclasses' own checks, for the reference body
        problem = self.gait_problem()
        coarse = self.start.coarse_nodes
        if isinstance(coarse, int):
            if coarse >= self.problem.nodes:
                raise RuleError(("start", "coarse_nodes"), f"must be below problem.nodes ({self.problem.nodes}), "
                                                           f"got {coarse}")
            if "asymmetry" in problem.terms and coarse % 2:
                raise RuleError(("start", "coarse_nodes"), f"must be even with an asymmetry term, got {coarse}")
        return self

    def parameters(self, subject: Optional[dict] = None) -> ModelParameters:
        """ModelParameters of ``subject`` ({height_m, mass_kg, muscle_factors}; default the reference
        body); ParameterError if the subject's values are not valid."""
        return _parameters(self.model, subject or REFERENCE_SUBJECT)

    def gait_problem(self) -> GaitProblem:
        return self.problem.build(self.solver.build())


@lru_cache(maxsize=256)
def _check_model(model: ModelOptions) -> None:
    """ModelParameters' own checks of ``model`` for the reference body (once per distinct section:
    a sweep over problem options shares it)."""
    _parameters(model, REFERENCE_SUBJECT)


def _parameters(m: ModelOptions, subject: dict) -> ModelParameters:
    factors = {k: tuple(v) if isinstance(v, list) else v for k, v in subject["muscle_factors"].items()}
    return ModelParameters(
        body=scale_body(subject["height_m"], subject["mass_kg"]), actuation=m.actuation,
        gravity_m_per_s2=m.gravity_m_per_s2, contact=m.contact.build(), passive=m.passive.build(),
        muscle_constants=m.muscle_constants.build(), muscle_factors=MuscleFactors(**factors),
        prosthesis=None if m.prosthesis is None else m.prosthesis.build())
