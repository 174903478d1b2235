"""Options of the pendulum tasks of chapter VI: :class:`SwingupOptions` (section 6.3) and
:class:`MuscleOptions` (section 6.4).

Size limits: the episode NLP grows with nodes x episodes; its build takes about 28 kB per node and
episode for the swing-up and 140 kB for the muscle pendulum (measured: 60 x 100 swing-up 220 MB,
600 x 5 muscle pendulum 480 MB), so the limits keep a build well under 2 GB.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from . import (MAX_GAIN, Gain, Integer, Iterations, NonNegative, Number, Positive, RuleError, Section, Tolerance,
               register)

FEEDBACK = ("shared", "per_actuator", "none")
SCHEMES = ("midpoint", "backward_euler")
NOISE = ("gaussian", "uniform")
TASK_CONSTRAINTS = ("mean", "circular_mean")
#: Limits of the swing-up: nodes, episodes, and their product.
SWINGUP_MAX_NODES, SWINGUP_MAX_EPISODES, SWINGUP_MAX_NODE_EPISODES = 3000, 1000, 30_000
#: Limits of the muscle pendulum: nodes, episodes, and their product.
MUSCLE_MAX_NODES, MUSCLE_MAX_EPISODES, MUSCLE_MAX_NODE_EPISODES = 6000, 100, 8_000
#: Durations T of both tasks within this (s).
DURATION_S = (0.01, 1000.0)
#: Largest noise intensity sigma of both tasks (rad/s^2).
MAX_SIGMA = 1000.0


def _size_rule(opts, max_product: int):
    if opts.nodes * opts.episodes > max_product:
        raise RuleError(("episodes",), f"nodes x episodes = {opts.nodes} x {opts.episodes} exceeds the "
                                       f"limit {max_product} (NLP memory)")
    return opts


@register
class SwingupOptions(Section):
    """Options of the swing-up (task pendulum_swingup), all optional."""

    nodes: Integer = Field(60, ge=10, le=SWINGUP_MAX_NODES,
                           description=f"N collocation nodes per episode, 10..{SWINGUP_MAX_NODES}")
    episodes: Integer = Field(30, ge=1, le=SWINGUP_MAX_EPISODES,
                              description=f"N_s episodes, 1..{SWINGUP_MAX_EPISODES}, nodes x episodes <= "
                                          f"{SWINGUP_MAX_NODE_EPISODES} (ignored when sigma = 0: one episode)")
    duration_s: Number = Field(10.0, ge=DURATION_S[0], le=DURATION_S[1],
                               description=f"T (s), {DURATION_S[0]:g}..{DURATION_S[1]:g}")
    sigma: NonNegative = Field(0.0, le=MAX_SIGMA,
                               description="noise SD (gaussian) or amplitude (uniform) on the angular acceleration "
                                           f"(rad/s^2), 0..{MAX_SIGMA:g}, one sample per interval; 0: deterministic")
    noise: Literal[NOISE] = Field("gaussian", description=" | ".join(NOISE))
    feedback: Literal[FEEDBACK] = Field(
        "shared", description="shared (u0 + Kp theta + Kd omega), per_actuator, or none (u = u0)")
    scheme: Literal[SCHEMES] = Field("midpoint", description="midpoint (eq 6.20) | backward_euler")
    task_constraint: Literal[TASK_CONSTRAINTS] = Field(
        "mean", description="mean: episode mean of [theta(T), omega(T)] = [pi/2, 0] (eq 6.17); circular_mean: "
                            "episode means cos theta(T) = 0, sin theta(T) >= cos(circular_spread_rad), omega(T) = 0")
    circular_spread_rad: NonNegative = Field(
        0.05, lt=1.5, description="s of circular_mean (rad, < 1.5): mean sin theta(T) >= cos s, what episodes "
                                  "all s from upright give (about an RMS deviation of s; 0: all exactly upright)")
    initial_guess: Literal["swing", "random"] = Field("swing", description="swing or random (seeded); "
                                                                            "used without a guess file")
    length_m: Number = Field(0.6, ge=0.01, le=100, description="pendulum length l (m), 0.01..100")
    mass_kg: Number = Field(2.0, ge=0.01, le=1000, description="point mass m (kg), 0.01..1000")
    max_gain_p_nm_per_rad: Gain = Field(100.0, description=f"bound |Kp| (N m/rad), 0..{MAX_GAIN:g}")
    max_gain_d_nms_per_rad: Gain = Field(30.0, description=f"bound |Kd| (N m s/rad), 0..{MAX_GAIN:g}")
    tol: Tolerance = Field(1e-6, description="IPOPT tol, 0 < tol <= 1")
    max_iter: Iterations = Field(3000, description="IPOPT iteration limit, 1..100000")

    @model_validator(mode="after")
    def _size(self):
        return _size_rule(self, SWINGUP_MAX_NODE_EPISODES)


@register
class MuscleOptions(Section):
    """Options of the muscle pendulum (task muscle_pendulum), all optional."""

    nodes: Integer = Field(600, ge=10, le=MUSCLE_MAX_NODES,
                           description=f"N collocation nodes, 10..{MUSCLE_MAX_NODES}")
    episodes: Integer = Field(1, ge=1, le=MUSCLE_MAX_EPISODES,
                              description=f"N_s episodes (the text: 1, each node a sample), 1..{MUSCLE_MAX_EPISODES}, "
                                          f"nodes x episodes <= {MUSCLE_MAX_NODE_EPISODES}")
    duration_s: Number = Field(10.0, ge=DURATION_S[0], le=DURATION_S[1],
                               description=f"T (s), {DURATION_S[0]:g}..{DURATION_S[1]:g}")
    sigma: NonNegative = Field(0.0, le=MAX_SIGMA,
                               description=f"noise intensity, 0..{MAX_SIGMA:g}: per-node SD sigma / sqrt(h / s) "
                                           "rad/s^2 on the angular acceleration; 0: deterministic (one episode, "
                                           "no feedback)")
    weight: NonNegative = Field(1000.0, le=1e8, description="W of eq 6.24 (1/rad^2), 0..1e8")
    noise: Literal[NOISE] = Field("gaussian", description=" | ".join(NOISE))
    feedback: Literal[FEEDBACK] = Field(
        "per_actuator", description="per_actuator (Kp_k, Kd_k per muscle), shared (one Kp, Kd) or none")
    scheme: Literal[SCHEMES] = Field("backward_euler", description="backward_euler (the text) | midpoint")
    initial_guess: Literal["upright", "random"] = Field(
        "upright", description="upright (at rest, muscles slack) or random (seeded)")
    max_open_loop_input: Positive = Field(0.4, le=1, description="upper bound of u0, an excitation, in (0, 1] "
                                                                 "(the text: 0.4)")
    max_gain_p_per_rad: Gain = Field(100.0, description=f"upper bound of Kp (1/rad), 0..{MAX_GAIN:g}")
    max_gain_d_s_per_rad: Gain = Field(10.0, description=f"upper bound of Kd (s/rad), 0..{MAX_GAIN:g}")
    tol: Tolerance = Field(1e-6, description="IPOPT tol, 0 < tol <= 1")
    max_iter: Iterations = Field(3000, description="IPOPT iteration limit, 1..100000")

    @model_validator(mode="after")
    def _size(self):
        return _size_rule(self, MUSCLE_MAX_NODE_EPISODES)
