"""One lab trial in, joint angles and moments and its average gait cycle out (section 5.2.1, step 1).

Two kinematic sources:
- markers (C3D or TRC): the planar marker set per side (shoulder, greater trochanter, lateral knee,
  lateral malleolus, heel, fifth metatarsal head; ``marker_names`` maps them to the lab's names),
  filtered, gaps up to ``max_gap_s`` filled after filtering (filtering.filter_markers), projected on
  the sagittal plane; segment angles from the proximal to the distal marker, joint angles from them
  (planar_kinematics);
- inverse kinematics (an OpenSim .mot of coordinates) with the model it was made with: joint angles
  hip_flexion, knee_angle, ankle_angle of each side from the file (their conventions are the planar
  model's), joint centres from the model posed by the file (model_kinematics), both filtered.
Force plates come from the C3D's analog channels or an OpenSim GRF .mot; ``plates`` names the plate
each foot stands on.  With ``filter_forces`` the sagittal force (Fx, Fy) and its moment about the
lab origin, x_cop Fy − y_cop Fx, are filtered with the same filter (the COP is recomputed from
them), so that kinematics and kinetics keep the same bandwidth; without it they are used as
measured.  Forces act over the whole trial as measured (no threshold: a plate's noise or drift in
swing enters the moments; 20 N cut off at heel strike would be some 20 N m at the hip);
``contact_threshold_n`` only marks the gait events and where the centre of pressure must be known.
Forces are interpolated linearly onto the kinematic samples.

Joint moments by Winter's bottom-up method (inverse_dynamics) with ``segments: winter``: Winter's
segment table scaled by the subject's mass (anthropometry), segment lengths from the data, the foot
from ankle to toe marker; or ``segments: gait2d``: the planar model's own segments scaled to the
subject's height and mass (model.scaling: thigh and shank as Winter's with the model's lengths, the
foot's centre of mass placed in the foot frame whose x axis runs from the heel to the toe contact
point; markers path only), the body a synthetic trial of the model walks with.  Gait events (heel strikes)
from each foot's plate; cycles resampled to 100 points and both sides averaged (cycles).
All angles in rad and moments in N m in the planar model's conventions (hip flexion, knee
extension, ankle dorsiflexion positive).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Optional

import numpy as np

from ..model import layout
from ..ocp.muscle_states import MeasuredCycle
from . import cycles as cycle_cuts
from ..model.scaling import scale_body
from .anthropometry import SegmentInertia, winter_segment
from .c3d import read_c3d
from .errors import LabDataError
from .events import foot_events
from .filtering import butterworth_dual_pass, derivative, filter_markers
from .forceplates import plates_from_mot
from .inverse_dynamics import leg_inverse_dynamics, segment_motion
from .model_kinematics import sides_joint_centres
from .planar_kinematics import IK_COORDINATES, LANDMARKS, leg_kinematics, project_sagittal, segment_angle
from .records import ForcePlateData, MarkerData
from .sto import read_sto
from .trc import read_trc

SIDES = ("r", "l")
JOINTS = ("hip", "knee", "ankle")


@dataclass(frozen=True)
class TrialSource:
    """Where a trial's data are and how to read them (paths absolute; see the module docstring).
    ``marker_names``: planar landmark with side suffix (``hip_r``) -> the lab's marker name;
    ``plates``: side ('r', 'l') -> plate name (C3D: '1', '2', ...; .mot: the column prefix)."""

    name: str
    mass_kg: float
    height_m: float
    plates: Mapping[str, str]
    markers: Optional[Path] = None
    forces: Optional[Path] = None
    kinematics: Optional[Path] = None
    model: Optional[Path] = None
    marker_names: Mapping[str, str] = field(default_factory=dict)
    forward: str = "+X"
    up: str = "+Y"
    cutoff_hz: float = 6.0
    max_gap_s: float = 0.1
    filter_forces: bool = True
    contact_threshold_n: float = 20.0
    segments: str = "winter"
    gravity_m_per_s2: float = 9.81


@dataclass(frozen=True)
class SideSignals:
    """One side over the trial: joint angles (rad), velocities (rad/s) and moments (N m) by joint,
    the ground reaction force on that foot (n, 2; N, forward and up)."""

    angles: dict
    velocities: dict
    moments: dict
    grf: np.ndarray


@dataclass(frozen=True)
class TrialDynamics:
    """The trial at its kinematic samples: time (s), rate (Hz), both sides, heel strikes per side (s),
    and the unfilled marker gaps {marker: [(start_s, stop_s)]}."""

    time_s: np.ndarray
    rate_hz: float
    sides: dict
    heel_strikes_s: dict
    long_gaps: dict


def _fail(source: TrialSource, file, fieldname: str, message: str) -> LabDataError:
    return LabDataError(file, fieldname, message, trial=source.name)


def _read_markers(source: TrialSource) -> tuple[MarkerData, Optional[ForcePlateData]]:
    path = source.markers
    if path.suffix.lower() == ".c3d":
        return read_c3d(path)
    if path.suffix.lower() == ".trc":
        return read_trc(path), None
    raise _fail(source, path, "markers", "marker files are .c3d or .trc")


def _plates(source: TrialSource, from_c3d: Optional[ForcePlateData]) -> ForcePlateData:
    if source.forces is not None:
        return plates_from_mot(read_sto(source.forces), file=source.forces)
    if from_c3d is None:
        raise _fail(source, source.markers, "forces", "the marker file has no force plates and the "
                                                      "trial names no force file")
    return from_c3d


def _marker_kinematics(source: TrialSource, markers: MarkerData):
    """Filtered sagittal landmarks per side, their joint angles and velocities, the long gaps."""
    wanted = {f"{lm}_{s}": source.marker_names.get(f"{lm}_{s}") for s in SIDES for lm in LANDMARKS}
    missing = sorted(k for k, v in wanted.items() if v is None)
    if missing:
        raise _fail(source, None, "marker_names", f"no lab marker named for {', '.join(missing)}")
    names = list(dict.fromkeys(wanted.values()))
    positions = np.stack([markers.marker(n, file=source.markers) for n in names], axis=1)
    filtered = filter_markers(positions, markers.rate_hz, names, cutoff_hz=source.cutoff_hz,
                              max_gap_s=source.max_gap_s, start_s=float(markers.time_s[0]))
    sagittal = {n: project_sagittal(filtered.positions[:, j], source.forward, source.up)
                for j, n in enumerate(names)}
    landmarks, angles, velocities = {}, {}, {}
    for s in SIDES:
        landmarks[s] = {lm: sagittal[wanted[f"{lm}_{s}"]] for lm in LANDMARKS}
        kin = leg_kinematics(landmarks[s], markers.rate_hz)
        angles[s] = {j: kin.angles[j] for j in JOINTS}
        velocities[s] = {j: kin.velocities[j] for j in JOINTS}
    return markers.time_s, markers.rate_hz, landmarks, angles, velocities, filtered.long_gaps


def _ik_kinematics(source: TrialSource):
    """Joint centres and angles per side from the IK file and its model, filtered."""
    if source.model is None:
        raise _fail(source, source.kinematics, "model", "an inverse-kinematics file needs the model it "
                                                        "was made with (.osim)")
    table = read_sto(source.kinematics)
    time = table["time"].to_numpy(dtype=float)
    steps = np.diff(time)
    if len(time) < 3 or np.any(steps <= 0) or np.ptp(steps) > 1e-6 * steps.mean():
        raise _fail(source, source.kinematics, "time", "needs at least 3 frames at a constant rate")
    rate = 1.0 / float(steps.mean())
    landmarks, angles, velocities = {}, {}, {}
    centres = sides_joint_centres(source.model, table, SIDES)
    for s in SIDES:
        landmarks[s] = {lm: butterworth_dual_pass(project_sagittal(p, source.forward, source.up), rate,
                                                  source.cutoff_hz) for lm, p in centres[s].items()}
        angles[s], velocities[s] = {}, {}
        for j, column in IK_COORDINATES.items():
            name = column.format(s=s)
            if name not in table.columns:
                raise _fail(source, source.kinematics, name, "coordinate missing")
            values = table[name].to_numpy(dtype=float)
            values = np.radians(values) if table.attrs.get("in_degrees") else values
            angles[s][j] = butterworth_dual_pass(values, rate, source.cutoff_hz)
            velocities[s][j] = derivative(angles[s][j], rate)
    return time, rate, landmarks, angles, velocities, {}


def _sagittal_load(source: TrialSource, plates: ForcePlateData, side: str):
    """(Fx, Fy, moment about the origin, ground height) of one foot's plate at the plate's samples."""
    by_name = {p.name: p for p in plates.plates}
    name = source.plates.get(side)
    if name not in by_name:
        raise _fail(source, source.forces or source.markers, f"plates.{side}",
                    f"no force plate {name!r}; the file has {', '.join(by_name) or 'none'}")
    plate = by_name[name]
    force = project_sagittal(plate.force_n, source.forward, source.up)
    cop = project_sagittal(plate.cop_m, source.forward, source.up)
    loaded = force[:, 1] > source.contact_threshold_n
    if not loaded.any():
        raise _fail(source, source.forces or source.markers, f"plate {name}",
                    f"the vertical force never exceeds {source.contact_threshold_n:g} N")
    if not np.all(np.isfinite(cop[loaded])):
        raise _fail(source, source.forces or source.markers, f"plate {name}",
                    "centre of pressure missing while the plate is loaded")
    ground = float(np.median(cop[loaded, 1]))
    # where the file gives no centre of pressure (an unloaded plate) neither force nor moment acts
    known = np.isfinite(cop[:, 0])
    force = np.where(known[:, None], force, 0.0)
    moment = np.where(known, np.nan_to_num(cop[:, 0]) * force[:, 1] - ground * force[:, 0], 0.0)
    signals = np.column_stack([force, moment])
    if not np.all(np.isfinite(signals)):
        raise _fail(source, source.forces or source.markers, f"plate {name}", "NaN force samples")
    if source.filter_forces:
        signals = butterworth_dual_pass(signals, plates.rate_hz, source.cutoff_hz)
    return signals, ground


def _leg_segments(source: TrialSource, points: dict, rate: float, side: str):
    """segment_motion of foot (ankle -> toe), shank (knee -> ankle), thigh (hip -> knee) with the
    segment parameters ``source.segments`` names (module docstring)."""
    lines = {"foot": ("ankle", "toe"), "shank": ("knee", "ankle"), "thigh": ("hip", "knee")}
    if source.segments == "winter":
        return tuple(segment_motion(points[a], points[b], winter_segment(name, source.mass_kg), rate,
                                    name=f"{name}_{side}") for name, (a, b) in lines.items())
    if "heel" not in points:
        raise _fail(source, source.kinematics, "segments", "gait2d segments need the heel marker "
                                                           "(the markers path)")
    body = scale_body(source.height_m, source.mass_kg)
    out = []
    for name, (a, b) in lines.items():
        seg = getattr(body, name)
        inertia = SegmentInertia(seg.mass_kg, -seg.com_y_m / seg.length_m,
                                 float(np.sqrt(seg.inertia_kgm2 / seg.mass_kg)) / seg.length_m)
        com = None
        if name == "foot":  # the foot frame: origin at the ankle, x axis along heel -> toe
            local = np.arctan2(body.toe_y_m - body.heel_y_m, body.toe_x_m - body.heel_x_m)
            phi = segment_angle(points["heel"], points["toe"]) - local
            com = points["ankle"] + np.column_stack([np.cos(phi) * seg.com_x_m - np.sin(phi) * seg.com_y_m,
                                                     np.sin(phi) * seg.com_x_m + np.cos(phi) * seg.com_y_m])
        out.append(segment_motion(points[a], points[b], inertia, rate, com=com, length_m=seg.length_m,
                                  name=f"{name}_{side}"))
    return tuple(out)


def trial_dynamics(source: TrialSource) -> TrialDynamics:
    """Angles, velocities and Winter's joint moments of both sides over the trial (module docstring);
    LabDataError (with file, field and trial) for bad data."""
    try:
        if source.kinematics is not None:
            from_c3d = None
            time, rate, landmarks, angles, velocities, gaps = _ik_kinematics(source)
        else:
            if source.markers is None:
                raise _fail(source, None, "markers", "a trial needs markers or an inverse-kinematics file")
            markers, from_c3d = _read_markers(source)
            time, rate, landmarks, angles, velocities, gaps = _marker_kinematics(source, markers)
        plates = _plates(source, from_c3d)
    except LabDataError as exc:
        raise exc.in_trial(source.name, source.markers or source.kinematics) from None
    inside = (time >= plates.time_s[0]) & (time <= plates.time_s[-1])
    if inside.sum() < 3:
        raise _fail(source, source.forces or source.markers, "time",
                    "the force plates do not cover the kinematic samples")
    sides, strikes = {}, {}
    for s in SIDES:
        loads, ground = _sagittal_load(source, plates, s)
        resampled = np.column_stack([np.interp(time[inside], plates.time_s, loads[:, k]) for k in range(3)])
        grf = resampled[:, :2]
        # x_cop enters the moments only as x_cop F_y, which equals the moment about the origin plus
        # ground F_x for any F_y != 0; no threshold is needed (or wanted: 20 N at the heel is 20 N m
        # at the hip)
        vertical = grf[:, 1]
        pushes = np.abs(vertical) > 1e-9
        cop_x = np.where(pushes, (resampled[:, 2] + ground * resampled[:, 0]) / np.where(pushes, vertical, 1.0), 0.0)
        points = {k: v[inside] for k, v in landmarks[s].items()}
        try:
            foot, shank, thigh = _leg_segments(source, points, rate, s)
            loads_id = leg_inverse_dynamics(foot, shank, thigh, grf, cop_x, cop_y=ground,
                                            gravity_m_per_s2=source.gravity_m_per_s2)
            events = foot_events(loads[:, 1], plates.rate_hz,
                                 source.contact_threshold_n, start_s=float(plates.time_s[0]),
                                 name=f"plate {source.plates[s]} vertical force")
        except LabDataError as exc:
            raise exc.in_trial(source.name, source.forces or source.markers) from None
        sides[s] = SideSignals(angles={j: angles[s][j][inside] for j in JOINTS},
                               velocities={j: velocities[s][j][inside] for j in JOINTS},
                               moments={j: getattr(loads_id, j).moment for j in JOINTS}, grf=grf)
        strikes[s] = events.heel_strike_s
    return TrialDynamics(time[inside], rate, sides, strikes, gaps)


@dataclass(frozen=True)
class TrialCycle:
    """The average cycle of a trial (cycles.AverageCycle of one leg: angles, velocities, moments,
    grf_x, grf_y), the MeasuredCycle of both legs for the muscle-state problem (the left leg half a
    cycle after the right), the cycles used per side and the refused ones."""

    average: cycle_cuts.AverageCycle
    measured: MeasuredCycle
    used: dict
    skipped: list


def average_cycle(source: TrialSource, dynamics: TrialDynamics, speed_m_per_s: float,
                  n_points: int = cycle_cuts.N_POINTS) -> TrialCycle:
    """Cycles from heel strike to heel strike of each foot, resampled and averaged over both sides; a
    cycle touching an unfilled gap of one of its side's markers is refused (the other side's stay)."""
    per_side, skipped = {}, []
    for s in SIDES:
        side = dynamics.sides[s]
        signals = {**{f"angle_{j}": side.angles[j] for j in JOINTS},
                   **{f"velocity_{j}": side.velocities[j] for j in JOINTS},
                   **{f"moment_{j}": side.moments[j] for j in JOINTS},
                   "grf_x": side.grf[:, 0], "grf_y": side.grf[:, 1]}
        own = {source.marker_names.get(f"{lm}_{s}") for lm in LANDMARKS}  # a gap refuses its side only
        gaps = {marker: spans for marker, spans in dynamics.long_gaps.items() if marker in own}
        try:
            cut = cycle_cuts.cut_cycles(dynamics.time_s, dynamics.heel_strikes_s[s], signals,
                                        long_gaps=gaps, n_points=n_points)
        except LabDataError as exc:
            raise exc.in_trial(source.name, source.forces or source.markers) from None
        per_side[s] = cut.cycles
        skipped += [f"side {s}: {c.reason}" for c in cut.skipped]
    if not per_side["r"] and not per_side["l"]:
        reasons = "; ".join(skipped) or "fewer than two heel strikes of either foot on its plate"
        raise _fail(source, source.forces or source.markers, "cycle", f"no complete gait cycle ({reasons})")
    average = cycle_cuts.average_sides(per_side["r"], per_side["l"])
    half = n_points // 2
    rows = {kind: np.vstack([average.mean[f"{kind}_{j}"] for j in JOINTS]) for kind in ("angle", "velocity", "moment")}
    # layout.JOINTS order: right hip, knee, ankle, then left; the left leg is half a cycle later
    assert layout.JOINTS == tuple(f"{j}_{s}" for s in SIDES for j in JOINTS)
    both = {kind: np.vstack([v, np.roll(v, half, axis=1)]) for kind, v in rows.items()}
    measured = MeasuredCycle(angles_rad=both["angle"], velocities_rad_per_s=both["velocity"],
                             moments_nm=both["moment"], duration_s=average.duration_s,
                             speed_m_per_s=speed_m_per_s)
    return TrialCycle(average, measured, {s: len(per_side[s]) for s in SIDES}, skipped)
