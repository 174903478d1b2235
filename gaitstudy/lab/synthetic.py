"""A lab trial synthesised from a predictive simulation of the planar model (round trips, examples).

The solution's periodic cycle (states at N points of a full cycle) is interpolated by a periodic
cubic spline and repeated for ``cycles`` cycles, the forward motion continued at the walking speed
and then removed as a treadmill belt would (x_lab = x − v t).  Markers sit on the model's own
points: per side the shoulder, hip joint (greater trochanter), knee, ankle, heel and toe contact
points of that leg (the trunk points are shared by both sides), ``lateral_m`` to the right (side r)
or left (side l) of the sagittal plane.  Each foot has its own force plate (a split-belt treadmill):
the force is the sum of that foot's heel and toe contact forces, the centre of pressure on the
ground plane y = 0 is the point about which those forces have no moment,
x_cop = Σ (x_i F_y,i − y_i F_x,i) / Σ F_y,i (undefined, NaN, below forceplates.MIN_FZ_N as a C3D
plate has it), and there is no free moment in the sagittal plane.
Noise: independent Gaussian, ``marker_noise_m`` on every marker coordinate and ``force_noise_n`` on
every force component (seeded).

Lab frame (C3D convention used here): X forward, Y to the subject's left, Z up; the planar model's
(x forward, y up) become (X, Z).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import layout
from ..model.gait2d import Gait2D
from ..ocp.periodic_spline import periodic_cubic
from .forceplates import MIN_FZ_N
from .records import ForcePlateData, MarkerData, PlateRecord

#: Planar landmark -> model stick point ({s}: r or l; the trunk points have no side).
MODEL_POINTS = {"shoulder": "shoulder", "hip": "hip", "knee": "knee_{s}", "ankle": "ankle_{s}",
                "heel": "heel_{s}", "toe": "toe_{s}"}
#: Lab marker names of the synthetic trials (side prefix R. / L.).
MARKER_NAMES = {"shoulder": "Shoulder", "hip": "Trochanter", "knee": "Knee", "ankle": "Ankle",
                "heel": "Heel", "toe": "MT5"}
PLATE_OF_SIDE = {"r": "plate1", "l": "plate2"}


def marker_names() -> dict[str, str]:
    """The study-file mapping landmark_side -> lab marker name of the synthetic trials."""
    return {f"{lm}_{s}": f"{s.upper()}.{name}" for s in ("r", "l") for lm, name in MARKER_NAMES.items()}


@dataclass(frozen=True)
class CycleTrajectory:
    """A periodic full-cycle solution: states X (nx, N) at t_k = k T / N, duration T (s), speed (m/s)."""

    X: np.ndarray
    duration_s: float
    speed_m_per_s: float


#: Time step (s) of the central difference that gives the generalised velocities of the spline.
VELOCITY_STEP_S = 1e-5


def _spline_states(traj: CycleTrajectory, t: np.ndarray) -> np.ndarray:
    n = traj.X.shape[1]
    knots = np.arange(n + 1) * traj.duration_s / n
    X = traj.X.copy()
    X[0] -= traj.speed_m_per_s * knots[:-1]          # periodic part of the forward position
    closed = np.hstack([X, X[:, :1]])
    out = periodic_cubic(knots, closed, t, axis=1)
    out[0] += traj.speed_m_per_s * t
    return out


def _states_at(traj: CycleTrajectory, t: np.ndarray) -> np.ndarray:
    """States at times t (s) over any number of cycles: the periodic cubic spline of X (hip x
    continued by speed x time), with the generalised velocities replaced by the time derivative of
    the spline's coordinates, so that contact forces (which depend on the point velocities) belong
    to the motion the markers show."""
    x = _spline_states(traj, t)
    nq = layout.NQ
    ahead, behind = (_spline_states(traj, t + d)[:nq] for d in (VELOCITY_STEP_S, -VELOCITY_STEP_S))
    x[nq:2 * nq] = (ahead - behind) / (2 * VELOCITY_STEP_S)
    return x


def synthesize_trial(model: Gait2D, traj: CycleTrajectory, *, cycles: int = 3,
                     marker_rate_hz: float = 100.0, analog_rate_hz: float = 1000.0,
                     marker_noise_m: float = 0.0, force_noise_n: float = 0.0, lateral_m: float = 0.1,
                     seed: int = 0) -> tuple[MarkerData, ForcePlateData]:
    """Markers and force plates of ``cycles`` cycles of ``traj`` walked on a treadmill by ``model``
    (module docstring).  Analog samples (an integer multiple of the marker rate) cover the same
interval as the marker frames."""
    rng = np.random.default_rng(seed)
    duration = cycles * traj.duration_s
    ratio = int(round(analog_rate_hz / marker_rate_hz))
    if ratio < 1 or abs(ratio * marker_rate_hz - analog_rate_hz) > 1e-9 * analog_rate_hz:
        raise ValueError("the analog rate must be an integer multiple of the marker rate")
    frames = int(duration * marker_rate_hz)
    t_marker = np.arange(frames) / marker_rate_hz
    t_analog = np.arange(frames * ratio) / analog_rate_hz
    belt = traj.speed_m_per_s

    def outputs(t):
        x = _states_at(traj, t)
        zeros_xd, zeros_u = np.zeros(model.nx), np.zeros(model.nu)
        return [model.evaluate(x[:, k], zeros_xd, zeros_u) for k in range(len(t))], t

    frames, _ = outputs(t_marker)
    point_index = {name: i for i, name in enumerate(layout.STICK_POINTS)}
    names, columns = [], []
    for s, lateral in (("r", -lateral_m), ("l", lateral_m)):
        for lm, point in MODEL_POINTS.items():
            i = point_index[point.format(s=s)]
            xy = np.array([f["points"][2 * i:2 * i + 2] for f in frames])
            names.append(f"{s.upper()}.{MARKER_NAMES[lm]}")
            columns.append(np.column_stack([xy[:, 0] - belt * t_marker, np.full(len(t_marker), lateral),
                                            xy[:, 1]]))
    positions = np.stack(columns, axis=1) + rng.normal(0.0, marker_noise_m, (len(t_marker), len(names), 3))
    markers = MarkerData(marker_rate_hz, t_marker, tuple(names), positions)

    samples, _ = outputs(t_analog)
    plates = []
    for s in ("r", "l"):
        ids = [layout.CONTACT_POINTS.index(f"{c}_{s}") for c in ("heel", "toe")]
        fx = sum(np.array([f["contact_forces"][2 * i] for f in samples]) for i in ids)
        fy = sum(np.array([f["contact_forces"][2 * i + 1] for f in samples]) for i in ids)
        about_origin = sum(np.array([f["contact_positions"][2 * i] * f["contact_forces"][2 * i + 1]
                                     - f["contact_positions"][2 * i + 1] * f["contact_forces"][2 * i]
                                     for f in samples]) for i in ids)
        fx = fx + rng.normal(0.0, force_noise_n, fx.shape)
        fy = fy + rng.normal(0.0, force_noise_n, fy.shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            cop_x = np.where(fy > MIN_FZ_N, about_origin / fy, np.nan) - belt * t_analog
        lateral = -lateral_m if s == "r" else lateral_m
        force = np.column_stack([fx, np.zeros_like(fx), fy])
        on_ground = np.isfinite(cop_x)
        cop = np.column_stack([cop_x, np.where(on_ground, lateral, np.nan), np.where(on_ground, 0.0, np.nan)])
        plates.append(PlateRecord(PLATE_OF_SIDE[s], force, cop, np.zeros_like(force)))
    return markers, ForcePlateData(analog_rate_hz, t_analog, tuple(plates))

