"""What the collocation core (``gaitstudy.ocp``: nlp, structure, transcription) needs from a gait model.

A model is any object with the attributes and methods of :class:`GaitModel` (a ``typing.Protocol``;
`gait2d.Gait2D` and `osim.gait3d.Gait3D` implement it).  Everything the core needs beyond the model's
CasADi Functions, bounds and names is one frozen, hashable :class:`CollocationSpec` (numbers and index
ranges only, no Functions), which the NLP structure keeps (so it is part of the structure's digest and
a built NLP, which holds no model, still knows it):

  forward_index       the horizontal (walking direction) coordinate: pinned to 0 at point 0 and
                      shifted by speed x interval by the periodicity map
  state_scale         typical magnitude per state (IPOPT sees x / scale)
  residual_divisors   per residual row: d (the row is multiplied by h / d, h the nominal step, so it
                      reads as a state increment over one step), or None (row unscaled)
  joint_angles, joint_velocities   (start, stop) state ranges reported as the signals joint_angles /
                      joint_velocities (and, for tracking, the angles compared with Winter's data)
  activations         (start, stop) state range of the muscle activations, or None (no muscles)
  mirror_x, mirror_u  left/right swap of states (and residual rows) and controls, or None: then
                      the model has no half-cycle (symmetric) problems
  mirror_x_sign, mirror_u_sign  +-1 per entry applied after the swap (None: all +1)
  point_output_rows   rows of the point outputs the terms read: (GRF in BW, joint moments)
  tracked_states, tracked_grf_rows   the states (joint angles) and GRF rows the tracking term
                      compares with its reference, in the reference's signal order
  tracking_reference  which reference (``ocp.tracking.reference_data``): winter, gait3d
  effort_weights      weight per control of the effort term, sum_j w_j mean_i u_ji^2 (empty: 1 / n_u
                      each, eq 3.2); the 3D model's eq 4.14c
  trunk_velocity_pairs  pairs of state indices whose sums are squared by the trunk term (eq 4.14d)
  shoulder_states     states squared by the shoulder term (eq 4.14e)
  unsupported_terms   objective terms the model cannot provide (the structure refuses them)

``structure_key()`` returns (actuation, prosthesis side, *constants compiled into the Functions).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Protocol, Sequence, runtime_checkable

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class CollocationSpec:
    """The model's numbers and index ranges the collocation core reads (module docstring)."""

    forward_index: int
    state_scale: tuple
    residual_divisors: tuple
    joint_angles: tuple
    joint_velocities: tuple
    activations: Optional[tuple]
    mirror_x: Optional[tuple]
    mirror_u: Optional[tuple]
    mirror_x_sign: Optional[tuple]
    mirror_u_sign: Optional[tuple]
    point_output_rows: tuple
    unsupported_terms: tuple = ()
    tracked_states: tuple = ()
    tracked_grf_rows: tuple = ()
    tracking_reference: str = ""
    effort_weights: tuple = ()
    trunk_velocity_pairs: tuple = ()
    shoulder_states: tuple = ()

    @property
    def n_tracked(self) -> int:
        """Signals the tracking term compares: tracked states and GRF rows."""
        return len(self.tracked_states) + len(self.tracked_grf_rows)

    def residual_row_scale(self, step_s: float) -> np.ndarray:
        """Multiplier per residual row: h / d for the rows with a divisor d, 1 for the others."""
        scale = np.ones(len(self.residual_divisors))
        for i, d in enumerate(self.residual_divisors):
            if d is not None:
                scale[i] = step_s / d
        return scale


@runtime_checkable
class GaitModel(Protocol):
    """A model the collocation core accepts: x, xdot, u, p sizes and names, the implicit residual
    ``dynamics(x, xdot, u, p) -> f`` (nx rows, f = 0), ``outputs(x, xdot, u, p)`` (named by
    ``output_names``; the core reads grf_bw, joint_moments and, for the metabolic term, the muscle
    quantities), bounds, the model vector p0 and its layout, and :class:`CollocationSpec`."""

    nx: int
    nu: int
    np: int
    p0: np.ndarray
    muscle_driven: bool
    prosthesis_side: Optional[str]
    state_names: Sequence[str]
    control_names: Sequence[str]
    output_names: Sequence[str]
    dynamics: ca.Function
    outputs: ca.Function

    def state_bounds(self, p=None) -> tuple[np.ndarray, np.ndarray]: ...

    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]: ...

    def structure_key(self) -> tuple: ...

    def collocation_spec(self) -> CollocationSpec: ...

    def description(self, p=None) -> dict: ...
