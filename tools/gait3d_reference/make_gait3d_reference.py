"""Make gaitstudy/data/gait3d_reference.csv and .yaml, the tracking reference of chapter IV's 3D gait
problem (eq 4.14b; the 17 angles and 6 GRF components are in gaitstudy/model/osim/reference_gait3d.py),
from OpenSim's Gait2392 example trial (opensim-org/opensim-models @ 20a888b9655e, copied unchanged to
/work/shared/models/gait2392_walk/).

The trial is treadmill walking (pelvis_tx stays within 0.58-0.62 m; the stance foot moves backwards at
the belt speed) with one plate per belt: ``ground_*`` under the right foot, ``1_ground_*`` under the
left (from the ExternalLoads .xml, calcn_r / calcn_l).  Plates and markers span 0-2.5 s, the
inverse kinematics (IK) 0.5-4.0 s, on the same clock.

1. Events: heel strike / toe-off where a plate's vertical force crosses THRESHOLD_N (lab.events).
   Right strikes on the plates: 0.618 and 1.852 s, so the plates hold ONE right cycle, in which both
   plates record the whole time: the GRF have one stride per foot.
2. The IK runs past the plates to 4.0 s; its next right strike is taken from the kinematics: the
   terminal-swing knee-extension peak (first maximum of knee_angle after the swing flexion minimum
   below SWING_KNEE_DEG, refined by a parabola) plus the mean lag from that peak to the plate strike,
   measured at every plate strike with a peak before it (both feet pooled).  So the angles have two
   right cycles (plate-plate, plate-kinematic).
3. Each cycle is resampled linearly at fractions k/100, k = 0..99 (lab.cycles); mean over the cycles
   and sample SD (ddof 1) where there are two or more (lab.cycles.average_sides with no left cycles).
   SD = max(between-stride SD, floor): ANGLE_SD_FLOOR_RAD = 0.1 rad, the SD the dissertation assumed
   for all degrees of freedom (line 1153), GRF_SD_FLOOR_BW = 0.05 BW, the smallest SD in Winter's
   GRF data (gaitstudy/data/winter_normal_walking.csv); where there is one stride, SD = floor.
4. GRF in BW = m |g|: m the sum of subject01.osim's body masses, g its gravity (9.80665 m/s^2, as the
   3D model's contact takes BW = m |g|); components along OpenSim's ground axes (x forward, y up,
   z right) as the file gives them, the force of the ground on the foot.
5. Direction: the stance-foot markers move along -x (checked), i.e. the subject walks along +x
   relative to the belt; nothing is transformed.  Speed = belt speed + pelvis drift: the belt speed
   is minus the mean x velocity (least-squares slope) of the six foot markers of the stance foot
   over 20-60 % of every complete plate stance in the marker record; the drift is the change of
   pelvis_tx over the angle cycles divided by their duration.  Duration = mean of the angle cycles.
6. Height: the Top.Head marker above the plate surface (median COP y) in the static trial, which
   includes the marker's radius.

Run:  .venv/bin/python tools/gait3d_reference/make_gait3d_reference.py [--source DIR] [--out DIR]
"""

from __future__ import annotations

import argparse
import hashlib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from gaitstudy.lab.cycles import N_POINTS, average_sides, cut_cycles
from gaitstudy.lab.events import foot_events
from gaitstudy.lab.forceplates import plates_from_mot
from gaitstudy.lab.sto import read_sto
from gaitstudy.lab.trc import read_trc
from gaitstudy.model.osim.reference_gait3d import GRF_NAMES, TRACKED_ANGLES

ROOT = Path(__file__).resolve().parents[2]
SOURCE = Path("/work/shared/models/gait2392_walk")
OUT = ROOT / "gaitstudy" / "data"
SCRIPT = "tools/gait3d_reference/make_gait3d_reference.py"
FILES = {"ik": "subject01_walk1_ik.mot", "grf": "subject01_walk1_grf.mot",
         "loads": "subject01_walk1_grf.xml", "model": "subject01.osim",
         "markers": "subject01_walk1.trc", "static": "subject01_static.trc"}
THRESHOLD_N = 20.0
SWING_KNEE_DEG = -40.0
MAX_LAG_S = 0.1
ANGLE_SD_FLOOR_RAD = 0.1
GRF_SD_FLOOR_BW = 0.05
FOOT_MARKERS = ("Heel", "Midfoot.Sup", "Midfoot.Lat", "Toe.Tip", "Toe.Lat", "Toe.Med")
STANCE_WINDOW = (0.2, 0.6)
BODY_OF_SIDE = {"r": "calcn_r", "l": "calcn_l"}


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def plate_prefixes(loads: Path) -> dict[str, str]:
    """{side: GRF column prefix} from the ExternalForce entries (applied_to_body, force_identifier)."""
    found = {}
    for force in ET.parse(loads).getroot().iter("ExternalForce"):
        body = force.findtext("applied_to_body", "").strip()
        identifier = force.findtext("force_identifier", "").strip()
        found[body] = identifier.removesuffix("force_v")
    missing = [b for b in BODY_OF_SIDE.values() if b not in found]
    if missing:
        raise SystemExit(f"{loads}: no ExternalForce applied to {', '.join(missing)}")
    return {side: found[body] for side, body in BODY_OF_SIDE.items()}


def mass_and_gravity(model: Path) -> tuple[float, float]:
    """Sum of the Body masses (kg) and |gravity| (m/s^2) of an .osim file."""
    root = ET.parse(model).getroot()
    mass = sum(float(body.findtext("mass")) for body in root.iter("Body"))
    gravity = np.linalg.norm([float(v) for v in root.find(".//gravity").text.split()])
    return mass, float(gravity)


def terminal_swing_peaks(time: np.ndarray, knee_deg: np.ndarray) -> np.ndarray:
    """Times (s) of the first knee_angle maximum after each swing flexion minimum (< SWING_KNEE_DEG),
    at the vertex of the parabola through the three samples around it."""
    i = np.arange(1, len(knee_deg) - 1)
    maxima = i[(knee_deg[i] >= knee_deg[i - 1]) & (knee_deg[i] > knee_deg[i + 1])]
    minima = i[(knee_deg[i] <= knee_deg[i - 1]) & (knee_deg[i] < knee_deg[i + 1])
               & (knee_deg[i] < SWING_KNEE_DEG)]
    peaks = []
    for j in minima:
        after = maxima[maxima > j]
        if len(after):
            m = after[0]
            a, b, c = knee_deg[m - 1], knee_deg[m], knee_deg[m + 1]
            peaks.append(time[m] + 0.5 * (a - c) / (a - 2 * b + c) * (time[m + 1] - time[m]))
    return np.array(peaks)


def knee_lags(peaks: dict[str, np.ndarray], strikes: dict[str, np.ndarray]) -> list[float]:
    """Plate strike minus the latest terminal-swing peak of that leg within MAX_LAG_S before it."""
    lags = []
    for side, times in strikes.items():
        for strike in times:
            before = peaks[side][(peaks[side] < strike) & (peaks[side] > strike - MAX_LAG_S)]
            if len(before):
                lags.append(float(strike - before[-1]))
    return lags


def belt_speed(markers, stances: list[tuple[str, float, float]]) -> tuple[float, float]:
    """Minus the mean x velocity and the mean z velocity (m/s) of the stance foot's markers over
    STANCE_WINDOW of each (side, heel strike, toe-off) stance (least-squares slopes)."""
    vx, vz = [], []
    for side, on, off in stances:
        t0, t1 = (on + w * (off - on) for w in STANCE_WINDOW)
        inside = (markers.time_s >= t0) & (markers.time_s <= t1)
        for name in FOOT_MARKERS:
            xyz = markers.marker(f"{side.upper()}.{name}")[inside]
            vx.append(np.polyfit(markers.time_s[inside], xyz[:, 0], 1)[0])
            vz.append(np.polyfit(markers.time_s[inside], xyz[:, 2], 1)[0])
    return -float(np.mean(vx)), float(np.mean(vz))


def mean_and_sd(cycles, names: tuple[str, ...], floor: float):
    """(mean, SD with the floor) arrays (len(names), N_POINTS) over the cycles."""
    average = average_sides(cycles, [])
    mean = np.array([average.mean[n] for n in names])
    sd = np.fmax(np.array([average.sd[n] for n in names]), floor)
    return mean, sd


def main(argv: list[str] | None = None) -> tuple[Path, Path]:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--source", type=Path, default=SOURCE, help="folder of the trial's files")
    parser.add_argument("--out", type=Path, default=OUT, help="folder to write the CSV and YAML into")
    args = parser.parse_args(argv)
    src = {key: args.source / name for key, name in FILES.items()}

    ik = read_sto(src["ik"])
    if not ik.attrs["in_degrees"]:
        raise SystemExit(f"{src['ik']}: expected angles in degrees (inDegrees=yes)")
    prefixes = plate_prefixes(src["loads"])
    plates = plates_from_mot(read_sto(src["grf"]), prefixes=[prefixes["r"], prefixes["l"]])
    force = {"r": plates.plates[0].force_n, "l": plates.plates[1].force_n}
    mass_kg, gravity = mass_and_gravity(src["model"])
    body_weight_n = mass_kg * gravity

    events = {side: foot_events(f[:, 1], plates.rate_hz, THRESHOLD_N, start_s=plates.time_s[0],
                                name=f"{side} plate vertical force") for side, f in force.items()}
    strikes = {side: e.heel_strike_s for side, e in events.items()}

    ik_time = ik["time"].to_numpy()
    peaks = {side: terminal_swing_peaks(ik_time, ik[f"knee_angle_{side}"].to_numpy()) for side in "rl"}
    lags = knee_lags(peaks, strikes)
    if not lags:
        raise SystemExit("no plate heel strike has a terminal-swing knee peak before it")
    lag = float(np.mean(lags))
    kinematic = peaks["r"][peaks["r"] + lag > plates.time_s[-1]] + lag
    right_strikes = np.concatenate([strikes["r"], kinematic])

    angle_cycles = cut_cycles(ik_time, right_strikes, {n: ik[n].to_numpy() for n in TRACKED_ANGLES})
    grf = {f"grf_{side}_{axis}": force[side][:, k] / body_weight_n
           for side in "rl" for k, axis in enumerate("xyz")}
    grf_cycles = cut_cycles(plates.time_s, strikes["r"], grf)
    if not angle_cycles.cycles or not grf_cycles.cycles:
        raise SystemExit("no complete right cycle for the angles or the GRF")
    angles_mean, angles_sd = mean_and_sd(angle_cycles.cycles, TRACKED_ANGLES,
                                         np.rad2deg(ANGLE_SD_FLOOR_RAD))
    grf_mean, grf_sd = mean_and_sd(grf_cycles.cycles, GRF_NAMES, GRF_SD_FLOOR_BW)

    markers = read_trc(src["markers"])
    stances = [(side, on, off) for side, e in events.items() for on in e.heel_strike_s
               for off in e.toe_off_s[e.toe_off_s > on][:1] if off <= markers.time_s[-1]]
    belt, sideways = belt_speed(markers, stances)
    if not (belt > 0 and abs(sideways) < 0.1 * belt):
        raise SystemExit(f"the stance foot moves at ({-belt:.3f}, {sideways:.3f}) m/s in x, z: the subject "
                         "does not walk along +x; transform the data first")
    last = angle_cycles.cycles[-1]
    t_first, t_last = angle_cycles.cycles[0].start_s, last.start_s + last.duration_s
    tx = np.interp([t_first, t_last], ik_time, ik["pelvis_tx"].to_numpy())
    drift = float((tx[1] - tx[0]) / (t_last - t_first))
    durations = [c.duration_s for c in angle_cycles.cycles]
    loaded = np.concatenate([p.cop_m[p.force_n[:, 1] > THRESHOLD_N, 1] for p in plates.plates])
    height_m = float(np.mean(read_trc(src["static"]).marker("Top.Head")[:, 1]) - np.median(loaded))

    columns = {"cycle_fraction": np.arange(N_POINTS) / N_POINTS}
    for names, mean, sd, unit in ((TRACKED_ANGLES, angles_mean, angles_sd, "deg"),
                                  (GRF_NAMES, grf_mean, grf_sd, "bw")):
        for k, name in enumerate(names):
            columns[f"{name}_mean_{unit}"] = mean[k]
            columns[f"{name}_sd_{unit}"] = sd[k]
    args.out.mkdir(parents=True, exist_ok=True)
    csv_path, yaml_path = args.out / "gait3d_reference.csv", args.out / "gait3d_reference.yaml"
    pd.DataFrame(columns).to_csv(csv_path, index=False, float_format="%.10g")

    def r(x: float, digits: int = 6) -> float:
        return round(float(x), digits)

    def spans(cycles) -> list[dict]:
        return [{"start_s": r(c.start_s, 4), "duration_s": r(c.duration_s, 4)} for c in cycles]

    meta = {
        "description": "tracking reference of the 3D gait problem (eq 4.14b): 17 joint angles (deg) and "
                       "6 GRF components (BW) over one right-heel-strike cycle, 100 points; see "
                       "gaitstudy/model/osim/reference_gait3d.py and gaitstudy/data/README.md",
        "script": SCRIPT,
        "duration_s": r(np.mean(durations)),
        "speed_m_per_s": r(belt + drift, 4),
        "mass_kg": r(mass_kg),
        "height_m": r(height_m, 3),
        "gravity_m_per_s2": r(gravity, 5),
        "body_weight_n": r(body_weight_n, 3),
        "treadmill": {"belt_speed_m_per_s": r(belt, 4), "pelvis_drift_m_per_s": r(drift, 4),
                      "stances_used": [f"{s} {on:.3f}-{off:.3f} s" for s, on, off in stances]},
        "cycles": {
            "angles": spans(angle_cycles.cycles),
            "grf": spans(grf_cycles.cycles),
            "right_heel_strikes_plate_s": [r(t, 4) for t in strikes["r"]],
            "right_heel_strikes_kinematic_s": [r(t, 4) for t in kinematic],
            "left_heel_strikes_plate_s": [r(t, 4) for t in strikes["l"]],
            "threshold_n": THRESHOLD_N,
            "knee_peak_to_strike_lag_s": r(lag, 4),
            "knee_peak_to_strike_lags_s": [r(x, 4) for x in lags],
        },
        "strides": {"angles": len(angle_cycles.cycles), "grf": len(grf_cycles.cycles)},
        "sd_rule": f"max(sample SD between strides (ddof 1), floor); floor {ANGLE_SD_FLOOR_RAD} rad "
                   f"({np.rad2deg(ANGLE_SD_FLOOR_RAD):.4f} deg) for angles (dissertation line 1153), "
                   f"{GRF_SD_FLOOR_BW} BW for GRF (smallest SD in Winter's GRF data); "
                   "one stride: the floor",
        "sources": [{"file": name, "sha256": sha256(src[key])} for key, name in FILES.items()],
        "origin": "opensim-org/opensim-models @ 20a888b9655e, the Gait2392 example (subject01), copied "
                  "unchanged to /work/shared/models/gait2392_walk/",
    }
    yaml_path.write_text(yaml.safe_dump(meta, sort_keys=False, width=100))
    print(f"{csv_path}\n{yaml_path}\nstrides: angles {len(angle_cycles.cycles)}, "
          f"GRF {len(grf_cycles.cycles)}; duration {meta['duration_s']} s, "
          f"speed {meta['speed_m_per_s']} m/s, mass {meta['mass_kg']} kg")
    return csv_path, yaml_path


if __name__ == "__main__":
    main()
