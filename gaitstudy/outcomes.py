"""Scalar measures of a gait Solution (definitions and units: docs/results-format.md, Gait outcomes).

  within_sd:        per tracked signal, the fraction of collocation points where |s - mean| <= SD of
                    Winter's data (the acceptance measure of chapter III's able-bodied gait)
  asymmetry:        eq 3.3 joint-moment asymmetry of hip and knee (N^2 m^2 s), and its RMS form (N m)
  peak values:      joint angles (deg), joint moments per direction (N m/kg, N m/(kg m)), joint contact
                    forces (BW), per joint and side
  metabolic cost:   every original model of appendix A, W/kg and J/kg/m
  gait events:      heel strike / toe off where the vertical GRF crosses CONTACT_THRESHOLD_BW; step
                    length, stance fraction and cadence per side
  prosthetic ankle: work absorbed and returned per cycle (J/kg)
  co-contraction:   eq 6.34 of the vasti and hamstrings over the first 40 % of each side's cycle

Side-resolved measures use the whole gait cycle: a half-cycle solution is unfolded first (the second
half is the first with left and right swapped and horizontal positions moved forward by speed T / 2).
Peaks are taken over the collocation points; signal times are phase * T (Solution.phases).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from . import metabolics
from .model import layout
from .model.joint_loads import JOINT_LOAD_NAMES
from .ocp import objectives
from .ocp.nlp import metabolic_properties
from .ocp.solution import Solution
from .ocp.tracking import TRACKED, winter_data

#: A foot is in stance while its vertical GRF exceeds this (BW; 0.02 BW is about 15 N at 75 kg, the
#: order of force-plate thresholds; the contact model's swing force is below 0.001 BW).
CONTACT_THRESHOLD_BW = 0.02
#: Eq 6.34 is evaluated over this fraction of each side's cycle from its heel strike (section 6.6.1).
COCONTRACTION_WINDOW = 0.4
#: The study's primary metabolic outcome is cost_of_transport_<this>_j_per_kg_m (docs/results-format.md).
PRIMARY_METABOLIC_MODEL = "umberger"
#: Positive and negative moment directions per joint (a positive moment increases the joint angle).
MOMENT_DIRECTIONS = {"hip": ("flexor", "extensor"), "knee": ("extensor", "flexor"),
                     "ankle": ("dorsiflexor", "plantarflexor")}
SIDE_SUFFIX = {"right": "r", "left": "l"}


def tracked_signals(sol: Solution) -> np.ndarray:
    """(10, N) joint angles (rad) and GRFs (BW) in tracking.TRACKED order at the collocation points."""
    return np.vstack([sol.signals["joint_angles"], sol.signals["grf_bw"]])


def within_sd(sol: Solution) -> dict[str, float]:
    """Fraction of points within one SD of Winter's mean, per signal, and the duration check."""
    data = winter_data(sol.phases)
    inside = np.abs(tracked_signals(sol) - data.mean.T) <= data.sd.T
    out = {name: float(inside[i].mean()) for i, name in enumerate(TRACKED)}
    out["duration"] = float(abs(sol.T - data.duration_s) <= data.duration_sd_s)
    return out


def worst_within_sd(sol: Solution) -> tuple[str, float]:
    """The tracked signal with the lowest fraction of points within one SD of Winter's mean
    (:func:`within_sd`, the duration check left out), and that fraction."""
    fractions = {k: v for k, v in within_sd(sol).items() if k != "duration"}
    worst = min(fractions, key=fractions.get)
    return worst, fractions[worst]


def asymmetry(sol: Solution) -> float:
    """Eq 3.3 for a full cycle with an even number of points (objectives.asymmetry on the signals)."""
    return float(objectives.asymmetry(ca.DM(sol.signals["joint_moments"]), sol.T / sol.nodes))


def asymmetry_rms(sol: Solution) -> float:
    """RMS hip/knee moment difference (N m) = sqrt(J2 / T), J2 of eq 3.3: the root of the mean over the
    cycle and the two joints of (M_r(t) - M_l(t + T/2))^2."""
    return float(np.sqrt(asymmetry(sol) / sol.T))


def peak_joint_contact_forces(sol: Solution) -> dict[str, float]:
    """Peak hip and knee joint contact force per side (BW)."""
    return {f"peak_jcf_{name}_bw": float(sol.signals["joint_contact_forces_bw"][i].max())
            for i, name in enumerate(JOINT_LOAD_NAMES)}


@dataclass(frozen=True)
class Cycle:
    """Signals over one whole gait cycle: phases (N,) as fractions, T (s), signals (rows, N)."""

    phases: np.ndarray
    T: float
    signals: dict

    @property
    def times(self) -> np.ndarray:
        return self.phases * self.T


def mirror_signal(name: str, value: np.ndarray, d: float) -> np.ndarray:
    """``value`` with left and right swapped (horizontal contact positions moved forward by d)."""
    rows = value.shape[0]
    if name == "contact_positions":
        out = value[np.r_[4:8, 0:4]].copy()
        out[0::2] += d
        return out
    n_leg = rows // 2
    return value[np.r_[n_leg:rows, 0:n_leg]]


def full_cycle(sol: Solution) -> Cycle:
    """The solution's signals over the whole cycle (a half cycle unfolded, see the module docstring)."""
    if sol.problem["cycle"] == "full":
        return Cycle(sol.phases, sol.T, dict(sol.signals))
    d = sol.speed_m_per_s * sol.T / 2.0
    names = ("joint_angles", "joint_velocities", "joint_moments", "grf_bw", "controls",
             "contact_positions")
    signals = {k: np.hstack([sol.signals[k], mirror_signal(k, sol.signals[k], d)])
               for k in names if k in sol.signals}
    return Cycle(np.concatenate([sol.phases, sol.phases + 0.5]), sol.T, signals)


def peak_joint_angles(cyc: Cycle) -> dict[str, float]:
    """Signed extremes (deg, model convention: hip flexion +, knee flexion -, ankle dorsiflexion +):
    hip flexion = max hip angle, hip extension = min hip angle, knee flexion = min knee angle,
    ankle dorsiflexion = max and plantarflexion = min ankle angle, per side."""
    deg = np.degrees(cyc.signals["joint_angles"])
    out = {}
    for side, s in SIDE_SUFFIX.items():
        hip, knee, ankle = (deg[layout.joint_index(side, j)] for j in ("hip", "knee", "ankle"))
        out.update({f"peak_hip_flexion_{s}_deg": hip.max(), f"peak_hip_extension_{s}_deg": hip.min(),
                    f"peak_knee_flexion_{s}_deg": knee.min(),
                    f"peak_ankle_dorsiflexion_{s}_deg": ankle.max(),
                    f"peak_ankle_plantarflexion_{s}_deg": ankle.min()})
    return {k: float(v) for k, v in out.items()}


def peak_joint_moments(cyc: Cycle, mass_kg: float, height_m: float) -> dict[str, float]:
    """Largest moment in each direction (MOMENT_DIRECTIONS): max(M) for the positive and max(-M) for
    the negative direction, per joint and side, over body mass (N m/kg) and mass times height
    (N m/(kg m)); negative when the direction never occurs."""
    moments = cyc.signals["joint_moments"]
    out = {}
    for side, s in SIDE_SUFFIX.items():
        for joint, directions in MOMENT_DIRECTIONS.items():
            m = moments[layout.joint_index(side, joint)]
            for sign, direction in zip((1.0, -1.0), directions):
                peak = float((sign * m).max())
                stem = f"peak_{joint}_{direction}_moment_{s}"
                out[f"{stem}_nm_per_kg"] = peak / mass_kg
                out[f"{stem}_nm_per_kg_m"] = peak / (mass_kg * height_m)
    return out


def crossings(times: np.ndarray, values: np.ndarray, level: float, period: float) -> tuple[np.ndarray, np.ndarray]:
    """Times where the periodic piecewise-linear ``values`` crosses ``level`` upward and downward
    (linear interpolation between neighbouring samples, the last joined to the first one period on)."""
    t = np.append(times, times[0] + period)
    v = np.append(values, values[0]) - level
    a, b = v[:-1], v[1:]
    up = (a <= 0) & (b > 0)
    down = (a > 0) & (b <= 0)

    def at(mask):
        frac = a[mask] / (a[mask] - b[mask])
        return np.mod(t[:-1][mask] + frac * (t[1:][mask] - t[:-1][mask]), period)

    return at(up), at(down)


@dataclass(frozen=True)
class Stance:
    """One foot's contact over the cycle: heel strike (s) at the start of its longest contact, the
    toe off ending it, and the total time in contact (s)."""

    heel_strike_s: float
    toe_off_s: float
    contact_s: float


def stance(cyc: Cycle, side: str) -> Stance | None:
    """Contact of ``side`` from its vertical GRF (CONTACT_THRESHOLD_BW); None without exactly
    alternating contact (always or never above the threshold)."""
    fy = cyc.signals["grf_bw"][1 if side == "right" else 3]
    up, down = crossings(cyc.times, fy, CONTACT_THRESHOLD_BW, cyc.T)
    if len(up) == 0 or len(up) != len(down):
        return None
    up = np.sort(up)
    ends = np.array([down[np.argmin(np.mod(down - u, cyc.T))] for u in up])
    lengths = np.mod(ends - up, cyc.T)
    k = int(np.argmax(lengths))
    return Stance(float(up[k]), float(ends[k]), float(lengths.sum()))


def gait_events(cyc: Cycle, speed_m_per_s: float) -> dict[str, float]:
    """Per side s (o the other side), from the heel strikes HS_s of ``stance``:
    stance fraction = contact time / T; step time = (HS_s - HS_o) mod T; cadence = 60 / step time
    (steps/min); step length = heel x of s minus heel x of o at HS_s (m, contact_positions, linear
    interpolation in time).  Empty when a foot has no alternating contact."""
    events = {side: stance(cyc, side) for side in SIDE_SUFFIX}
    if any(e is None for e in events.values()):
        return {}
    heel_x = {"right": cyc.signals["contact_positions"][0], "left": cyc.signals["contact_positions"][4]}
    t = cyc.times
    out = {}
    for side, other in (("right", "left"), ("left", "right")):
        s = SIDE_SUFFIX[side]
        hs, hs_other = events[side].heel_strike_s, events[other].heel_strike_s
        step_s = (hs - hs_other) % cyc.T
        # heel x is not periodic (it moves forward by speed * T per cycle): interpolate within the
        # sampled cycle [t_0, t_0 + T]
        hs = t[0] + (hs - t[0]) % cyc.T
        t_ext = np.append(t, t[0] + cyc.T)
        x_at = {k: np.interp(hs, t_ext, np.append(v, v[0] + speed_m_per_s * cyc.T)) for k, v in heel_x.items()}
        out[f"stance_fraction_{s}"] = events[side].contact_s / cyc.T
        out[f"cadence_{s}_steps_per_min"] = 60.0 / step_s
        out[f"step_length_{s}_m"] = float(x_at[side] - x_at[other])
    return out


def prosthetic_ankle_work(cyc: Cycle, side: str, mass_kg: float, step_s: float) -> dict[str, float]:
    """Work of the prosthetic ankle per cycle (J/kg) from its power P = M phidot (joint moment times
    ankle angular velocity) by the rectangle rule, h = step_s: absorbed = -h sum min(P, 0) / m,
    returned = h sum max(P, 0) / m (both >= 0)."""
    i = layout.joint_index(side, "ankle")
    power = cyc.signals["joint_moments"][i] * cyc.signals["joint_velocities"][i]
    return {"prosthetic_ankle_work_absorbed_j_per_kg": float(-step_s * np.minimum(power, 0).sum() / mass_kg),
            "prosthetic_ankle_work_returned_j_per_kg": float(step_s * np.maximum(power, 0).sum() / mass_kg)}


def cocontraction_index(times: np.ndarray, u_ham: np.ndarray, u_vas: np.ndarray, period: float,
                        t1: float, t3: float) -> tuple[float, np.ndarray]:
    """Eq 6.34 on [t1, t3] (s) of the periodic piecewise-linear stimulations, and its crossing times:

      CI = 2 (int_[t1,t2] u_HAM dt + int_[t2,t3] u_VAS dt) / int_[t1,t3] (u_HAM + u_VAS) dt

    where [t1, t2] is where u_HAM < u_VAS and [t2, t3] where u_VAS < u_HAM; with several crossings
    t2 each such period contributes, i.e. the numerator integrates 2 min(u_HAM, u_VAS).  The crossings
    t2 (where u_HAM - u_VAS changes sign) are located by linear interpolation between samples, and the
    integrals are exact for the interpolants."""
    knots = np.unique(np.concatenate([[t1, t3], np.mod(times - t1, period) + t1]))
    knots = knots[(knots >= t1) & (knots <= t3)]

    def value(u, t):
        return np.interp(t, times, u, period=period)

    d = value(u_ham, knots) - value(u_vas, knots)
    cross = [t for t, before, at, after in zip(knots[1:-1], d[:-2], d[1:-1], d[2:])
             if at == 0 and before * after < 0]
    for a, b, da, db in zip(knots[:-1], knots[1:], d[:-1], d[1:]):
        if da * db < 0:
            cross.append(a + da / (da - db) * (b - a))
    cross.sort()
    pieces = np.unique(np.concatenate([knots, cross]))
    ham, vas = value(u_ham, pieces), value(u_vas, pieces)
    width = np.diff(pieces)
    lower = np.minimum(ham, vas)
    numerator = 2.0 * np.sum(width * (lower[:-1] + lower[1:]) / 2.0)
    denominator = np.sum(width * (ham[:-1] + ham[1:] + vas[:-1] + vas[1:]) / 2.0)
    return float(numerator / denominator), np.array(cross)


def cocontraction(cyc: Cycle) -> dict[str, float]:
    """Eq 6.34 (%) of the vasti and hamstrings stimulations (controls) per side over
    [HS, HS + COCONTRACTION_WINDOW T] from the side's heel strike; empty for torque-driven models or
    without alternating contact."""
    controls = cyc.signals.get("controls")
    if controls is None or controls.shape[0] != layout.NM:
        return {}
    out = {}
    for side, s in SIDE_SUFFIX.items():
        contact = stance(cyc, side)
        if contact is None:
            return {}
        ham = controls[layout.MUSCLES.index(f"hamstrings_{s}")]
        vas = controls[layout.MUSCLES.index(f"vasti_{s}")]
        t1 = contact.heel_strike_s
        ci, _ = cocontraction_index(cyc.times, ham, vas, cyc.T, t1, t1 + COCONTRACTION_WINDOW * cyc.T)
        out[f"cocontraction_vas_ham_{s}_pct"] = 100.0 * ci
    return out


def muscle_power(sol: Solution) -> dict[str, float]:
    """Contractile-element power P = -F_ce v_ce (W, positive when shortening) summed over the muscles
    and averaged over the points (the cycle mean; a half cycle's equals the full cycle's by
    symmetry), per kg body mass (W/kg): net, positive part and negative part.  Walking on level ground
    at a steady speed dissipates energy (contact and joint damping), so the net is positive for a
    resolved gait; a negative net shows a solution drawing energy from the discretisation error of an
    unresolved fast motion (the solutions chapter V rejects: "the knee and ankle accelerated very
    quickly")."""
    if "ce_forces" not in sol.signals:
        return {}
    power = -np.asarray(sol.signals["ce_forces"]) * np.asarray(sol.signals["vce_m_per_s"])
    mass = sol.model["mass_kg"]
    return {"ce_power_net_w_per_kg": float(power.sum(axis=0).mean() / mass),
            "ce_power_positive_w_per_kg": float(np.clip(power, 0, None).sum(axis=0).mean() / mass),
            "ce_power_negative_w_per_kg": float(np.clip(power, None, 0).sum(axis=0).mean() / mass)}


def peak_joint_velocity(sol: Solution) -> dict[str, float]:
    """The largest joint angular velocity over the joints and points (rad/s): with the step h, a
    value v means a joint turns about v h rad between points (a resolution check of the grid)."""
    return {"peak_joint_velocity_rad_per_s": float(np.abs(sol.signals["joint_velocities"]).max())}


def cycle_metabolic_summaries(signals: dict, model_p, mass_kg: float, step_s: float,
                              speed_m_per_s: float) -> dict[str, metabolics.MetabolicSummary]:
    """Per model (the six muscle models of appendix A and Kim & Roberts) the summary of one cycle:
    mean rate (W/kg, without basal rate), cost of transport (J/kg/m, eq 5.1) and its hip, knee and
    ankle shares (figure 29: muscles spanning several joints split by the ratio of their moment arms;
    Kim's joints by name), by the rectangle rule over the collocation points of step ``step_s``.

    ``signals`` (rows, points): controls, activations, lce_m, vce_m_per_s, ce_forces, force_length
    (16 muscles) and joint_moments, joint_velocities (layout.JOINTS).  Muscle properties come from the
    model vector p (subject factors; muscles removed by a prosthesis have Fmax 0 and are left out);
    fast-twitch fractions from Table I.
    """
    props, present = metabolic_properties(model_p)
    columns = {k: signals[v][present].T for k, v in (("u", "controls"), ("a", "activations"),
                                                       ("lce", "lce_m"), ("vce", "vce_m_per_s"),
                                                       ("fce", "ce_forces"), ("fl", "force_length"))}
    sample = metabolics.MuscleSample(**columns)
    joints = {g: np.array([name.startswith(g) for name in layout.JOINTS], dtype=float)
              for g in ("hip", "knee", "ankle")}
    out = metabolics.muscle_model_summaries(sample, props, mass_kg, step_s, speed_m_per_s)
    kim = metabolics.original.kim(signals["joint_moments"].T, signals["joint_velocities"].T)
    out["kim"] = metabolics.summarize(kim, mass_kg, names=layout.JOINTS, dt=step_s, speed=speed_m_per_s,
                                      groups=joints)
    return out


def metabolic_costs(sol: Solution) -> dict[str, float]:
    """Metabolic rate (W/kg) and cost of transport (J/kg/m) of every original model (appendix A),
    without basal rate, from the signals at the collocation points (:func:`cycle_metabolic_summaries`)."""
    if "activations" not in sol.signals:
        return {}
    summaries = cycle_metabolic_summaries(sol.signals, sol.model_p, sol.model["mass_kg"], sol.step_s,
                                          sol.speed_m_per_s)
    out = {}
    for name, summary in summaries.items():
        out[f"metabolic_rate_{name}_w_per_kg"] = summary.total
        out[f"cost_of_transport_{name}_j_per_kg_m"] = summary.cost_of_transport
    return out
