"""What fixes a compiled gait NLP: its structure, frozen and hashed like the job ids.

Two (model, problem) pairs with equal :class:`NLPStructure` share one built solver (``nlp.BuiltNLP``);
everything else (the model vector p, speed, weights, term bounds, variable bounds, tracking data,
duration, guesses) is a value computed per job and handed to the solver as NLP parameters and bounds.

  structure = model structure (actuation, prosthesis side, the constants compiled into the model's
              Functions, the length of p, its `model.interface.CollocationSpec`) + transcription (nodes, scheme, cycle, free duration) +
              terms (weighted, constrained; for a metabolic term its model, normalisation, smoothing
              epsilon and the muscle properties compiled into it) + IPOPT settings
  digest    = SHA-256 of the canonical JSON of the structure (as ``study.expand.digest``)
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .. import metabolics
from ..model.interface import CollocationSpec, GaitModel
from ..model.parameter_vector import ParameterLayout
from .problem import GaitProblem, ProblemError, SolverSettings


def _plain(value):
    """JSON-able form of dataclasses, tuples and numpy values (floats kept exactly by json's repr)."""
    if dataclasses.is_dataclass(value):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (tuple, list, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def canonical_json(data) -> str:
    return json.dumps(_plain(data), sort_keys=True, separators=(",", ":"), allow_nan=False)


@dataclass(frozen=True)
class MetabolicMuscles:
    """The muscles a metabolic term sums over (Fmax > 0) and their properties compiled into it:
    indices in layout.MUSCLES, Fmax (N), Lceopt (m), force-length width, vmax (Lceopt/s)."""

    present: tuple
    fmax_n: tuple
    lceopt_m: tuple
    width: tuple
    vmax_lceopt_per_s: tuple

    @classmethod
    def of(cls, p) -> "MetabolicMuscles":
        blocks = ParameterLayout.default().unpack(np.asarray(p, dtype=float))
        present = np.flatnonzero(blocks["fmax_n"] > 0)
        return cls(tuple(present.tolist()), *(tuple(blocks[k][present].tolist()) for k in
                                              ("fmax_n", "lceopt_m", "width", "vmax_lceopt_per_s")))

    def properties(self) -> metabolics.MuscleProperties:
        """metabolics.MuscleProperties of these muscles (fast-twitch fractions from Table I)."""
        table = metabolics.gait_model_properties(both_legs=True)
        pick = list(self.present)
        return metabolics.MuscleProperties(
            names=tuple(np.asarray(table.names)[pick]), fmax=np.array(self.fmax_n),
            lceopt=np.array(self.lceopt_m), fast_twitch=table.fast_twitch[pick],
            width=np.array(self.width), vmax=np.array(self.vmax_lceopt_per_s))


@dataclass(frozen=True)
class NLPStructure:
    """Everything that is compiled into a gait NLP and its IPOPT solver (module docstring).

    ``model_constants`` is the canonical JSON of the model constants compiled into its Functions
    (``structure_key`` of the model without actuation and prosthesis side); ``collocation`` what the
    core reads from the model besides its Functions."""

    actuation: str
    prosthesis_side: Optional[str]
    model_constants: str
    nx: int
    nu: int
    np: int
    collocation: CollocationSpec
    nodes: int
    scheme: str
    cycle: str
    free_duration: bool
    terms: tuple
    weighted: tuple
    constrained: tuple
    metabolic_model: Optional[str]
    metabolic_per: Optional[str]
    metabolic_epsilon: Optional[float]
    metabolic_muscles: Optional[MetabolicMuscles]
    effort_of: Optional[str]
    solver: SolverSettings

    @property
    def muscle_driven(self) -> bool:
        return self.actuation == "muscles"

    def to_json(self) -> str:
        return canonical_json(self)

    @property
    def digest(self) -> str:
        """SHA-256 (hex) of the canonical JSON: the identity of the built NLP."""
        return hashlib.sha256(self.to_json().encode()).hexdigest()

    @property
    def model_part(self) -> tuple:
        """(actuation, prosthesis side, model constants, length of p): what :func:`model_part` of
        a model must equal for the model to lend its Functions to a build."""
        return (self.actuation, self.prosthesis_side, self.model_constants, self.np)


def model_part(model: GaitModel) -> tuple:
    """The model's share of a structure (NLPStructure.model_part)."""
    actuation, side, *constants = model.structure_key()
    return (actuation, side, canonical_json(constants), model.np)


def structure_of(model: GaitModel, problem: GaitProblem) -> NLPStructure:
    """The structure of the NLP that solves ``problem`` for ``model`` (a pure function)."""
    actuation, side, *constants = model.structure_key()
    metabolic = "metabolic" in problem.terms
    effort = "effort" in problem.terms
    spec = model.collocation_spec()
    if effort and problem.effort_of == "activations" and spec.activations is None:
        raise ProblemError("problem field 'effort_of: activations' needs the muscle-driven model")
    lacking = {"trunk": not spec.trunk_velocity_pairs, "shoulder": not spec.shoulder_states}
    unsupported = [t for t in problem.terms if t in spec.unsupported_terms or lacking.get(t, False)]
    if unsupported:
        raise ProblemError(f"objective terms {unsupported} are not available for this model")
    if problem.cycle == "half" and spec.mirror_x is None:
        raise ProblemError("problem field 'cycle: half' needs a model with a left/right mirror map")
    return NLPStructure(
        actuation=actuation, prosthesis_side=side, model_constants=canonical_json(constants),
        nx=model.nx, nu=model.nu, np=model.np, collocation=spec, nodes=problem.nodes, scheme=problem.scheme,
        cycle=problem.cycle, free_duration=problem.duration_s is None, terms=problem.terms,
        weighted=tuple(t for t in problem.terms if t in problem.weights),
        constrained=problem.constrained_terms,
        metabolic_model=problem.metabolic_model if metabolic else None,
        metabolic_per=problem.metabolic_per if metabolic else None,
        metabolic_epsilon=problem.metabolic_epsilon if metabolic else None,
        metabolic_muscles=MetabolicMuscles.of(model.p0) if metabolic else None,
        effort_of=problem.effort_of if effort else None, solver=problem.solver)
