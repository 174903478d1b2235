"""Initial guesses for the gait NLP, as trajectories (X, U, T) at the N points of the problem.

  standing: the static standing solution at every point, moved forward at the walking speed;
  winter:   joint angles from Winter's data, hip height putting the lowest contact point 5 mm into
            the ground, velocities by periodic central differences, fibres at SEE slack length;
  random:   uniform within sensible ranges at every point, independently (seeded);
  random_gait: a random periodic gait (seeded): joint angles and excitations as random two-harmonic
            Fourier series of the cycle, the left leg the right one half a cycle later (so a half
            cycle meets the left/right periodicity of eq 5.27c), hip height and velocities as for
            winter (:func:`random_gait`);
  reference_data: the model's tracking reference at the points: Winter's data (winter) for the
            planar model; for the 3D model its reference's 17 angles, the body lowered until the
            vertical GRF at rest is the reference's, activations 0.05 (`model.osim.gait_guess`),
            full cycles, the problem's duration or the reference's (:func:`reference_data`);
  previous: a solution's trajectory resampled in cycle phase to the problem's points;
  reference: the able-bodied solution shipped in gaitstudy/data/reference_gait.npz (60 points, full
            cycle, 1.80 m, 1.325 m/s; see gaitstudy/data/README.md) resampled in cycle phase to the
            problem's points (a half cycle takes its first half) and scaled to the subject and speed
            (:func:`reference`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ..model import layout
from ..model.gait2d import Gait2D
from .periodic_spline import periodic_cubic
from .problem import GaitProblem
from .standing import solve_standing
from .tracking import winter_data
from .transcription import cycle_fraction, interval_fraction

GUESS_EXCITATION = 0.1
PENETRATION_M = 0.005
REFERENCE_FILE = "reference_gait.npz"


@dataclass
class Trajectory:
    """States X (n_x, N), controls U (n_u, N), full-cycle duration T (s) and walking speed (m/s)
    at the problem's points."""

    X: np.ndarray
    U: np.ndarray
    T: float
    speed: float

    @classmethod
    def of(cls, sol) -> "Trajectory":
        """A solution's states, controls, duration and speed (an `ocp.solution.Solution`)."""
        return cls(sol.X, sol.U, sol.T, sol.speed_m_per_s)


def _duration(problem: GaitProblem) -> float:
    """The problem's fixed duration, or Winter's mean cycle duration when it is free (s)."""
    return winter_data([0.0]).duration_s if problem.duration_s is None else problem.duration_s


def _times(problem: GaitProblem, T: float) -> np.ndarray:
    """Time (s) of each point for cycle duration T."""
    return np.arange(problem.nodes) * T * interval_fraction(problem) / problem.nodes


def _periodic_derivative(values: np.ndarray, step: float, drift: np.ndarray, perm=None) -> np.ndarray:
    """Central differences along columns of a trajectory whose next interval starts at
    S(x) = x[perm] + drift (perm None: no mirroring)."""
    mapped = values if perm is None else values[perm]
    after = np.hstack([values[:, 1:], mapped[:, :1] + drift[:, None]])
    before = np.hstack([mapped[:, -1:] - drift[:, None], values[:, :-1]])
    return (after - before) / (2 * step)


def _velocities(X: np.ndarray, problem: GaitProblem, T: float, speed: float) -> np.ndarray:
    """Generalised velocities of the coordinates in X by periodic central differences over the
    simulated interval (mirrored for a half cycle, hip x advancing by speed x interval)."""
    interval = T * interval_fraction(problem)
    drift = np.zeros(layout.NQ)
    drift[0] = speed * interval
    mirror = layout.mirror_permutation(False)["x"][:layout.NQ] if problem.cycle == "half" else None
    return _periodic_derivative(X[:layout.NQ], interval / problem.nodes, drift, mirror)


def _controls(model: Gait2D, n: int) -> np.ndarray:
    if model.muscle_driven:
        return np.tile((GUESS_EXCITATION * model.control_bounds()[1])[:, None], n)
    return np.zeros((model.nu, n))


def standing(model: Gait2D, problem: GaitProblem, speed: float) -> Trajectory:
    """Static standing posture at every point, translated at the walking speed (m/s) over the cycle."""
    sol = solve_standing(model)
    T = _duration(problem)
    X = np.tile(sol.x[:, None], problem.nodes)
    X[0] = speed * _times(problem, T)
    X[layout.NQ] = speed
    U = np.tile(sol.u[:, None], problem.nodes)
    return Trajectory(X, U, T, speed)


def _hip_height(model: Gait2D, X: np.ndarray) -> np.ndarray:
    """Hip height (m) at each point that puts the lowest contact point PENETRATION_M into the ground,
    for the angles in X (hip height 0 in X)."""
    zero = np.zeros(model.nx)
    return np.array([-np.min(model.evaluate(X[:, i], zero, np.zeros(model.nu))["contact_positions"][1::2])
                     - PENETRATION_M for i in range(X.shape[1])])


def winter(model: Gait2D, problem: GaitProblem, speed: float) -> Trajectory:
    """Winter's joint angles at the points, hip height from the lowest contact point (module doc)."""
    prob, n = problem, problem.nodes
    T = _duration(prob)
    times = _times(prob, T)
    data = winter_data(times / T)
    X = np.zeros((model.nx, n))
    X[3:layout.NQ] = data.mean[:, :6].T
    X[0] = speed * times
    X[1] = _hip_height(model, X)
    X[layout.QDOT] = _velocities(X, prob, T, speed)
    if model.muscle_driven:
        for i in range(n):
            X[layout.LCE, i] = model.slack_fibre_lengths(X[:, i])
        X[layout.ACT] = GUESS_EXCITATION * model.control_bounds()[1][:, None]
    return Trajectory(X, _controls(model, n), T, speed)


def reference_data(model, problem: GaitProblem, speed: float) -> Trajectory:
    """The model's tracking reference as a guess (module docstring)."""
    source = model.collocation_spec().tracking_reference
    if source == "winter":
        return winter(model, problem, speed)
    if source != "gait3d":
        raise ValueError("the model has no tracking reference to start from")
    if problem.cycle != "full":
        raise ValueError("the 3D reference guess is a full cycle")
    from ..model.osim.gait_guess import gait_guess
    from .tracking import gait3d_data
    data = gait3d_data(np.arange(problem.nodes) / problem.nodes)
    T = data.duration_s if problem.duration_s is None else problem.duration_s
    names = model.collocation_spec().tracked_states
    n_angles = len(names)
    angles = {model.coordinates[i]: data.mean[:, k] for k, i in enumerate(names)}
    grf = data.mean[:, n_angles:]
    X, U = gait_guess(model, model.p0, angles, T, speed, vertical_bw=grf[:, 1] + grf[:, 4])
    return Trajectory(X, U, T, speed)


def random(model: Gait2D, problem: GaitProblem, speed: float, seed: int) -> Trajectory:
    """Uniform random states and controls (seeded): joint angles within +-0.5 rad, hip height near
    standing, fibre lengths in [0.7, 1.3], activations and excitations in [0, 0.5]; clipped to the
    model's bounds; moving forward at ``speed`` (m/s)."""
    rng = np.random.default_rng(seed)
    n = problem.nodes
    T = _duration(problem)
    X = np.zeros((model.nx, n))
    X[0] = speed * _times(problem, T)
    X[1] = 0.51 * model.params.body.height_m + rng.uniform(-0.02, 0.02, n)
    X[2:layout.NQ] = rng.uniform(-0.5, 0.5, (layout.NQ - 2, n))
    X[layout.QDOT] = rng.uniform(-1.0, 1.0, (layout.NQ, n))
    X[layout.NQ] += speed
    if model.muscle_driven:
        X[layout.LCE] = rng.uniform(0.7, 1.3, (layout.NM, n))
        X[layout.ACT] = rng.uniform(0.0, 0.5, (layout.NM, n))
        U = rng.uniform(0.0, 0.5, (model.nu, n)) * model.control_bounds()[1][:, None]
    else:
        U = rng.uniform(-50.0, 50.0, (model.nu, n))
    xlo, xhi = model.state_bounds()
    ulo, uhi = model.control_bounds()
    X = np.clip(X, xlo[:, None], xhi[:, None])
    return Trajectory(X, np.clip(U, ulo[:, None], uhi[:, None]), T, speed)


#: Guess kinds drawn from a seed (the functions of the same names).
RANDOM_GUESSES = ("random", "random_gait")

#: random_gait: the range of the mean joint angles (rad) and of each harmonic's cosine and sine
#: coefficients (rad); trunk mean and coefficients; excitation means and coefficients (x the upper bound).
RANDOM_GAIT_JOINT = (0.3, 0.3)
RANDOM_GAIT_TRUNK = (0.1, 0.05)
RANDOM_GAIT_EXCITATION = ((0.0, 0.3), 0.15)
RANDOM_GAIT_HARMONICS = 2


def _fourier(rng, rows: int, harmonics, amplitude: float):
    """Random coefficients (rows, 1) of cos(k phase) and sin(k phase) for each k in ``harmonics``,
    each uniform in [-amplitude, amplitude]; returns the series as a function of the phase (N,) ->
    (rows, N), without a constant."""
    coef = [(k, rng.uniform(-amplitude, amplitude, (rows, 1)), rng.uniform(-amplitude, amplitude, (rows, 1)))
            for k in harmonics]
    return lambda ph: sum(a * np.cos(k * ph) + b * np.sin(k * ph) for k, a, b in coef)


def random_gait(model: Gait2D, problem: GaitProblem, speed: float, seed: int) -> Trajectory:
    """A random periodic gait (seeded), moving forward at ``speed`` (m/s).  With phase
    phi = 2 pi t / T: right joint angles q(phi) = c + sum_{k=1,2} a_k cos(k phi) + b_k sin(k phi) (rad,
    c and a_k, b_k uniform in +-RANDOM_GAIT_JOINT), left angles q(phi + pi); trunk angle with the
    second harmonic only (period T/2); excitations the same form (RANDOM_GAIT_EXCITATION, times the
    upper bound, clipped to the bounds) and activations equal to them.  Hip height puts the lowest
    contact point 5 mm into the ground, velocities are periodic central differences and fibres at SEE
    slack length, as for winter.  No solution of any problem enters it."""
    rng = np.random.default_rng(seed)
    n, T = problem.nodes, _duration(problem)
    times = _times(problem, T)
    phase = 2 * np.pi * times / T
    X = np.zeros((model.nx, n))
    X[0] = speed * times
    mean, amplitude = RANDOM_GAIT_TRUNK
    X[2] = rng.uniform(-mean, mean) + _fourier(rng, 1, (2,), amplitude)(phase)[0]
    mean, amplitude = RANDOM_GAIT_JOINT
    offset = rng.uniform(-mean, mean, (3, 1))
    leg = _fourier(rng, 3, range(1, RANDOM_GAIT_HARMONICS + 1), amplitude)
    X[3:6], X[6:9] = offset + leg(phase), offset + leg(phase + np.pi)
    xlo, xhi = model.state_bounds()
    X[2:layout.NQ] = np.clip(X[2:layout.NQ], xlo[2:layout.NQ, None], xhi[2:layout.NQ, None])
    X[1] = _hip_height(model, X)
    X[layout.QDOT] = _velocities(X, problem, T, speed)
    if not model.muscle_driven:
        U = _controls(model, n)
    else:
        (lo, hi), amplitude = RANDOM_GAIT_EXCITATION
        base = rng.uniform(lo, hi, (layout.NLEG, 1))
        excitation = _fourier(rng, layout.NLEG, range(1, RANDOM_GAIT_HARMONICS + 1), amplitude)
        ulo, uhi = model.control_bounds()
        U = np.vstack([base + excitation(phase), base + excitation(phase + np.pi)]) * uhi[:, None]
        U = np.clip(U, ulo[:, None], uhi[:, None])
        for i in range(n):
            X[layout.LCE, i] = model.slack_fibre_lengths(X[:, i])
        X[layout.ACT] = U
    return Trajectory(np.clip(X, xlo[:, None], xhi[:, None]), U, T, speed)


def resample(traj: Trajectory, nodes: int, speed: float, half_cycle: bool = False,
             forward: tuple[int, int] = (0, layout.NQ)) -> Trajectory:
    """The trajectory at ``nodes`` equally spaced points of the same interval (periodic cubic spline
    over the gait cycle of everything but the forward coordinate), moved to walking speed ``speed``:
    the forward coordinate and its rate (state rows ``forward``: the planar hip x and its velocity by
    default, the model's `CollocationSpec.forward_index` and nq + it in general) are shifted by the
    change of speed.  A half cycle (the planar model's) is first unfolded to the full cycle (its second
    half the mirrored first, eq 6.31) and the first half of the resampled cycle kept."""
    X, U = traj.X.copy(), traj.U.copy()
    at, rate = forward
    n = X.shape[1]
    interval = traj.T * cycle_fraction("half" if half_cycle else "full")
    if n != nodes:
        if half_cycle:
            mirror = layout.mirror_permutation(X.shape[0] > 2 * layout.NQ)
            second = X[mirror["x"]]
            second[at] += traj.speed * interval
            X, U = np.hstack([X, second]), np.hstack([U, U[mirror["u"]]])
        cycle = X.shape[1]
        old, new = np.arange(cycle + 1) / cycle, np.arange(nodes) / (cycle // n * nodes)
        X[at] -= traj.speed * traj.T * old[:-1]  # periodic once the forward motion is removed

        def spline(a):
            return periodic_cubic(old, np.hstack([a, a[:, :1]]), new, axis=1)

        X, U = spline(X), spline(U)
        X[at] += traj.speed * traj.T * new
    X[at] += (speed - traj.speed) * interval * np.arange(nodes) / nodes
    X[rate] += speed - traj.speed
    return Trajectory(X, U, traj.T, speed)


def _reference_file() -> dict:
    """The shipped reference solution: X (50, N), U (16, N), T (s), speed (m/s), height_m."""
    with (resources.files("gaitstudy") / "data" / REFERENCE_FILE).open("rb") as fh, np.load(fh) as data:
        return {k: np.asarray(data[k]) for k in data.files}


def reference_duration(T_ref: float, height_ref: float, speed_ref: float, height: float, speed: float) -> float:
    """Cycle duration (s) for another leg length and speed (m/s): Froude scaling (T sqrt(g/L) a
    function of v_hat = v / sqrt(g L), leg length L proportional to height) with stride length
    proportional to sqrt(speed) (Grieve and Gear 1966), i.e. T = T_ref sqrt(s) (v_hat_ref / v_hat)^(1/2)
    with s = height / height_ref; speeds below 10 % of the reference count as 10 %."""
    s = height / height_ref
    v_ratio = max(speed / speed_ref, 0.1) / np.sqrt(s)  # v_hat / v_hat_ref
    return float(T_ref * np.sqrt(s) / np.sqrt(v_ratio))


def reference(model: Gait2D, problem: GaitProblem, speed: float) -> Trajectory:
    """The shipped reference gait at the problem's points (module doc), scaled to the model's subject
    and to ``speed`` (m/s): the cycle duration is the problem's fixed one or
    :func:`reference_duration` within the duration bounds; hip x and y scale with height (leg
    length) and the forward motion is replaced by ``speed``; joint angles, fibre lengths and
    activations keep their values at the same cycle phase, rates scale with 1/T.  A torque-driven
    model takes the kinematics with zero torques; excitations are kept for a muscle-driven one."""
    prob, n = problem, problem.nodes
    ref = _reference_file()
    X_ref, U_ref = ref["X"], ref["U"]
    T_ref, v_ref, h_ref = float(ref["T"]), float(ref["speed"]), float(ref["height_m"])
    s = model.params.body.height_m / h_ref
    if prob.duration_s is not None:
        T = prob.duration_s
    else:
        T = float(np.clip(reference_duration(T_ref, h_ref, v_ref, model.params.body.height_m, speed),
                          *prob.duration_bounds_s))
    m = X_ref.shape[1]
    old = np.arange(m + 1) / m
    phases = _times(prob, T) / T
    X = X_ref.copy()
    X[0] -= v_ref * T_ref * old[:-1]  # periodic once the forward motion is removed

    def spline(a):
        return periodic_cubic(old, np.hstack([a, a[:, :1]]), phases, axis=1)

    X, U = spline(X)[:model.nx], spline(U_ref)
    rate = T_ref / T
    X[[0, 1]] *= s
    X[0] += speed * phases * T
    X[layout.QDOT] *= rate
    X[layout.NQ] = (X[layout.NQ] - v_ref * rate) * s + speed
    X[layout.NQ + 1] *= s
    return Trajectory(X, U if model.muscle_driven else _controls(model, n), T, speed)


def save_reference(trajectory: str | Path, out: str | Path) -> Path:
    """Write the reference file from a gait ``trajectory.npz`` (a full-cycle, muscle-driven,
    able-bodied solution): X, U, T (s), speed (m/s), height_m, mass_kg."""
    with np.load(Path(trajectory), allow_pickle=False) as data:
        header = json.loads(str(data["header"]))
        X, U = np.asarray(data["X"]), np.asarray(data["U"])
    if header["problem"]["cycle"] != "full" or header["model"]["actuation"] != "muscles" \
            or header["model"]["prosthesis_side"] is not None or not header["success"]:
        raise ValueError(f"{trajectory}: the reference must be a successful full-cycle able-bodied "
                         "muscle-driven solution")
    out = Path(out)
    np.savez_compressed(out, X=X, U=U, T=float(header["T"]), speed=float(header["speed_m_per_s"]),
                        height_m=float(header["model"]["height_m"]), mass_kg=float(header["model"]["mass_kg"]))
    return out
