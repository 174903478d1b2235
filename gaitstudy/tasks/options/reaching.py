"""Options of the reaching task (:class:`ReachingOptions`, section 5.3.1)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, field_validator

from ..arm import THETA_BOUNDS_RAD, ArmParameters
from . import Integer, Iterations, MuInit, Number, Section, Tolerance, register

MUSCLE_MODELS = ("umberger", "bhargava", "houdijk", "lichtwark", "minetti", "margaria")
OBJECTIVES = ("effort",) + MUSCLE_MODELS
SCHEMES = ("backward_euler", "midpoint")
PER = ("time", "movement")
GUESSES = ("bounds_midpoint", "linear", "random")
#: IPOPT's linear_solver values.  The casadi wheel bundles MUMPS and SPRAL; HSL (ma*) and Pardiso
#: need the user's libraries (without them a solve ends with Invalid_Option); a value this IPOPT
#: build does not know (e.g. wsmp) is a TaskError when the NLP is built.
LINEAR_SOLVERS = ("mumps", "ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "pardisomkl", "spral",
                  "wsmp")
#: Upper limit of ``nodes``: 8 variables per node, the NLP of 5000 nodes builds in well under 1 GB.
MAX_NODES = 5000
#: At most this many values in the epsilon continuation (each is one solve).
MAX_EPSILONS = 10
#: The smoothing parameters epsilon within this.
EPSILON = (1e-6, 10.0)
Epsilon = Annotated[Number, Field(ge=EPSILON[0], le=EPSILON[1])]
#: The amplitude at least this far from 0 (deg): a tinier one is 0 in radians, a degenerate movement.
MIN_AMPLITUDE_DEG = 0.01
_ARM = ArmParameters()
_THETA_DEG = tuple(math.degrees(b) for b in THETA_BOUNDS_RAD)


@register
class ReachingOptions(Section):
    """Options of the reaching task, all optional.

    The objective (~0.2 W/kg, ~1e-3 for effort) is small next to IPOPT's initial log-barrier terms,
    which then keep a and u near mid-range: measured from the default guess, IPOPT's defaults
    (factor 1, mu_init 0.1) leave Bhargava, Houdijk and Margaria at the iteration limit at 50 nodes,
    factor 100 with mu_init 0.1 leaves Umberger, Houdijk and Margaria there at 200 nodes; 100 and
    1e-3 solve all seven objectives at 50 and at 200 nodes.
    """

    objective: Literal[OBJECTIVES] = Field("effort", description="effort, or a smooth muscle metabolic model")
    epsilon: tuple[Epsilon, ...] = Field(
        (1e-2, 1e-3), min_length=1, max_length=MAX_EPSILONS,
        description=f"smoothing continuation: a number or a list of 1..{MAX_EPSILONS} numbers, each "
                    f"{EPSILON[0]:g}..{EPSILON[1]:g} (effort and Minetti, which have no epsilon: one solve with the "
                    "last value)")
    nodes: Integer = Field(200, ge=10, le=MAX_NODES,
                           description=f"collocation nodes N, even (theta(T/2) is a node), 10..{MAX_NODES}")
    duration_s: Number = Field(5.0, ge=0.01, le=1000, description="T (s) of the movement out and back, 0.01..1000")
    amplitude_deg: Number = Field(
        90.0, ge=_THETA_DEG[0], le=_THETA_DEG[1],
        description=f"theta(T/2) (deg), at least {MIN_AMPLITUDE_DEG:g} from 0, within the theta bounds "
                    f"[{_THETA_DEG[0]:g}, {_THETA_DEG[1]:g}]")
    per: Literal[PER] = Field("time", description="metabolic objective per time (W/kg) or per movement (J/kg)")
    scheme: Literal[SCHEMES] = Field("backward_euler", description=" | ".join(SCHEMES))
    initial_guess: Literal[GUESSES] = Field(
        "bounds_midpoint", description="bounds_midpoint (section 5.3.1), linear, or random (seeded); "
                                       "ignored when a guess file is given")
    inertia_kg_m2: Number = Field(_ARM.inertia_kg_m2, ge=1e-3, le=100, description="arm inertia J (kg m^2), 1e-3..100")
    mass_kg: Number = Field(_ARM.mass_kg, ge=0.01, le=1000, description="pendulum mass m_pend (kg), 0.01..1000")
    width: Number = Field(_ARM.width, ge=0.01, le=10, description="force-length width W (Lceopt), 0.01..10")
    tol: Tolerance = Field(1e-8, description="IPOPT tol, 0 < tol <= 1")
    max_iter: Iterations = Field(3000, description="IPOPT iteration limit, 1..100000")
    linear_solver: Literal[LINEAR_SOLVERS] = Field(
        "mumps", description="IPOPT linear solver; an unavailable one gives a failed result")
    objective_scaling: Number = Field(100.0, ge=1e-6, le=1e6, description="IPOPT obj_scaling_factor, 1e-6..1e6")
    mu_init: MuInit = Field(1e-3, description="IPOPT mu_init, in (0, 1000]")

    @field_validator("epsilon", mode="before")
    @classmethod
    def _one_epsilon(cls, value):
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        return [value] if number else value

    @field_validator("nodes")
    @classmethod
    def _even(cls, value):
        if value % 2:
            raise ValueError(f"must be even (theta(T/2) is a node), got {value}")
        return value

    @field_validator("amplitude_deg")
    @classmethod
    def _nonzero(cls, value):
        if value == 0:
            raise ValueError("must not be 0")
        if abs(value) < MIN_AMPLITUDE_DEG:
            raise ValueError(f"must be at least {MIN_AMPLITUDE_DEG:g} deg from 0, got {value:g}")
        return value

    @property
    def params(self) -> ArmParameters:
        return ArmParameters(inertia_kg_m2=self.inertia_kg_m2, mass_kg=self.mass_kg, width=self.width)

    @property
    def epsilons(self) -> tuple:
        """The continuation actually solved: one step for objectives without epsilon."""
        return self.epsilon[-1:] if self.objective in ("effort", "minetti") else self.epsilon
