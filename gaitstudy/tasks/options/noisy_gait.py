"""Options of the noisy_gait task (:class:`NoisyGaitOptions`): the gait task's sections (model,
problem, solver, start) for one simulated interval, plus ``noise`` (sections 6.5-6.6).

The problem section describes one interval of the series (nodes per interval, cycle half or full,
weights of tracking, effort and regularisation); the series repeats it ``noise.cycles`` times.
Size limit: the NLP grows with cycles x nodes; a 600-point muscle-driven series (section 6.6) has
about 30 000 variables, so the limit keeps builds within memory.
"""

from __future__ import annotations

from typing import Literal, Optional

from pydantic import Field, field_validator, model_validator

from ...model import layout
from . import MAX_GAIN, Gain, Integer, NonNegative, RuleError, Section, register
from .gait import AcceptOptions, GaitOptions

DISTRIBUTIONS = ("uniform", "gaussian")
FEEDBACK = ("shared", "none")
TERMS = ("tracking", "effort", "regularisation")
#: At most this many cycles, and this many points in the whole series (cycles x nodes).
MAX_CYCLES, MAX_SERIES_POINTS = 50, 1200
#: Largest noise amplitude (N m; the joint moments of walking are below 200 N m).
MAX_AMPLITUDE_NM = 1e4


class NoiseOptions(Section):
    """The series, its noise and its feedback."""

    cycles: Integer = Field(10, ge=1, le=MAX_CYCLES,
                            description=f"N_s simulated intervals in the series, 1..{MAX_CYCLES}")
    amplitude_nm: NonNegative = Field(0.0, le=MAX_AMPLITUDE_NM,
                                      description="noise amplitude (uniform: values in [-A, A]; gaussian: SD) on "
                                                  f"the joint moments (N m), 0..{MAX_AMPLITUDE_NM:g}; 0: none")
    distribution: Literal[DISTRIBUTIONS] = Field("uniform", description=" | ".join(DISTRIBUTIONS))
    seed: Optional[Integer] = Field(None, ge=0, lt=2 ** 32, description="seed of the noise sample, 0..2**32-1; null: "
                                                                         "the job's seed (each job its own sample)")
    joints: tuple[Literal[layout.JOINTS], ...] = Field(
        layout.JOINTS, min_length=1, description=f"joints the noise enters, of {', '.join(layout.JOINTS)}")
    feedback: Literal[FEEDBACK] = Field("shared", description="shared (u0 + Kp A theta + Kd A omega, one "
                                                              "gain pair) | none (u = u0)")
    max_gain_p: Gain = Field(1000.0, description=f"bound |Kp| (N m/rad torque-driven, per rad of muscle stretch "
                                                 f"in Lceopt muscle-driven), 0..{MAX_GAIN:g}")
    max_gain_d: Gain = Field(100.0, description=f"bound |Kd| (N m s/rad, or s per Lceopt), 0..{MAX_GAIN:g}")

    @field_validator("joints")
    @classmethod
    def _distinct(cls, value):
        if len(set(value)) != len(value):
            raise ValueError("each joint at most once")
        return value


@register
class NoisyGaitOptions(GaitOptions):
    """Options of the noisy_gait task.  All fields are optional."""

    noise: NoiseOptions = Field(default_factory=NoiseOptions)

    @field_validator("noise", mode="before")
    @classmethod
    def _empty_noise(cls, value):
        return {} if value is None else value

    @model_validator(mode="after")
    def _series(self):
        problem = self.problem
        if problem.scheme != "backward_euler":
            raise RuleError(("problem", "scheme"), "the noisy series is transcribed by backward_euler only")
        for term in problem.weights:
            if term not in TERMS:
                raise RuleError(("problem", "weights", term), f"not a term of the noisy series ({', '.join(TERMS)})")
        if problem.effort_of != "excitations":
            raise RuleError(("problem", "effort_of"), "the noisy series squares the controls (excitations)")
        if problem.upper_bounds:
            raise RuleError(("problem", "upper_bounds"), "the noisy series takes weighted terms only")
        if self.accept != AcceptOptions():
            raise RuleError(("accept",), "the noisy_gait task applies no acceptance check (task gait does)")
        points = self.noise.cycles * problem.nodes
        if points > MAX_SERIES_POINTS:
            raise RuleError(("noise", "cycles"), f"cycles x nodes = {self.noise.cycles} x {problem.nodes} "
                                                 f"exceeds the limit {MAX_SERIES_POINTS} (NLP memory)")
        return self
