"""A solved gait problem: trajectories, solver figures, objective terms and derived signals.

Derived signals are the model's outputs at the collocation points (one column per point; for the
midpoint scheme these lie halfway between the points of X): joint angles (rad) and moments (N m), GRFs (N and BW), muscle forces (N), CE lengths and velocities, and the
hip and knee joint contact forces (N and BW).  ``save``/``load`` round-trip everything through one
``.npz`` file (arrays plus a JSON header), written to a temporary name and renamed into place.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..npz import write_npz
from .transcription import cycle_fraction, point_phases

#: The model outputs a solution keeps over its points (those the model has): planar, then the 3D
#: model's intersegmental hip and knee loads in femur axes (force N, moment N m), resultant forces
#: (N/kg) and knee abduction moment (N m/kg/m) per side (model.osim.joint_loads).
SIGNALS = ("joint_moments", "grf", "grf_bw", "muscle_forces", "ce_forces", "force_length", "lce_m",
           "vce_m_per_s", "activations", "joint_contact_forces", "joint_contact_forces_bw",
           "contact_positions", "points",
           *(f"{name}_{side}" for name in ("hip_load_femur", "knee_load_femur", "hip_force_per_kg", "knee_force_per_kg",
                                           "knee_abduction_moment_per_kg_m") for side in ("r", "l")))


@dataclass
class Solution:
    """Everything a study keeps of one solve.  X (n_x, N), U (n_u, N), V (trapezoid only), T (s)."""

    X: np.ndarray
    U: np.ndarray
    T: float
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    objective: float
    terms: dict
    weights: dict
    problem: dict
    model: dict
    model_p: np.ndarray
    speed_m_per_s: float
    signals: dict = field(default_factory=dict)
    V: np.ndarray | None = None
    stats: dict = field(default_factory=dict, repr=False)  # IPOPT/CasADi statistics (not saved)

    @property
    def nodes(self) -> int:
        return self.X.shape[1]

    @property
    def step_s(self) -> float:
        """Time step h (s): the simulated interval (T or T/2) over the points."""
        return self.T * cycle_fraction(self.problem["cycle"]) / self.nodes

    @property
    def phases(self) -> np.ndarray:
        """Cycle phase of each collocation point (where the signals are)."""
        return point_phases(self.nodes, self.problem["scheme"], self.problem["cycle"])

    def weighted_terms(self) -> dict:
        """w_t J_t for every weighted term; these add up to ``objective``."""
        return {t: self.weights[t] * self.terms[t] for t in self.weights}

    def save(self, path: str | Path) -> Path:
        """Write to ``path`` (.npz) atomically."""
        header = {k: getattr(self, k) for k in ("T", "status", "success", "iterations", "wall_time_s",
                                                 "objective", "terms", "weights", "problem", "model",
                                                 "speed_m_per_s")}
        arrays = {"X": self.X, "U": self.U, "model_p": self.model_p}
        if self.V is not None:
            arrays["V"] = self.V
        arrays.update({f"signal_{k}": v for k, v in self.signals.items()})
        return write_npz(path, json.dumps(header, default=_jsonable), **arrays)

    @classmethod
    def load(cls, path: str | Path) -> "Solution":
        with np.load(Path(path), allow_pickle=False) as data:
            header = json.loads(str(data["header"]))
            signals = {k[len("signal_"):]: data[k] for k in data.files if k.startswith("signal_")}
            return cls(X=data["X"], U=data["U"], model_p=data["model_p"],
                       V=data["V"] if "V" in data.files else None, signals=signals, **header)


def _jsonable(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, (np.ndarray, tuple)):
        return list(value)
    raise TypeError(f"cannot store {type(value).__name__} in a solution header")
