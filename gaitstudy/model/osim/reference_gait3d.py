"""The tracking reference of chapter IV's 3D gait problem (eq 4.14b): 17 joint angles and the 6
ground-reaction-force components over one gait cycle, read from ``gaitstudy/data/gait3d_reference.csv``
and its ``.yaml`` (made by ``tools/gait3d_reference/make_gait3d_reference.py``).

What the dissertation says (``/work/shared/seed/000_ac319f1c1c328c56.txt``, section 4.2.2):
  line 869: "In this work, 17 joint angles and 6 ground reaction forces were tracked from Lin and
  Pandy [25]. However, no data was available for the arms."
  eq 4.14b (lines 875-877): J_tra = 1/(N_track + 1) [ 1/T sum_k int_0^T ((x_k(t) - x_k,meas(t)) /
  sigma_k(t))^2 dt + ((T - T_meas) / sigma_T)^2 ], line 885: "x_k(meas) was the measured joint angles
  and ground reaction forces"; the GRFs are "normalized to weight" (line 919), i.e. in body weights.
  line 1153: "Since no information was available on the standard deviation, it was assumed to be
  0.1 rad for all degrees of freedom."
The text never lists the 17 angles.  They are inferred from the state indices of eqs 4.14d-e
(x_34, x_35 the pelvis tilt and list velocities, x_54, x_55 the lumbar extension and bending
velocities, x_25, x_30 the shoulder adduction angles), which put the 33 coordinates in the order of
``Gait3D().coordinates``: q1-q6 pelvis, q7-q20 the two legs (hip flexion, adduction, rotation,
knee, ankle, subtalar, mtp), q21-q23 lumbar, q24-q33 arms.  17 = the 20 coordinates before the
lumbar joint less the 3 pelvis translations: ``TRACKED_ANGLES`` below, the lumbar and arm angles
untracked (the arms had no data; the trunk has its own term, eq 4.14d).  This is an inference, not
the text's list.

Here the data are not Lin and Pandy's but OpenSim's Gait2392 example trial (one subject on a
treadmill); see the data README.  Arrays are (signal, 100) at cycle fractions k/100, k = 0..99,
from right heel strike; angles in rad (OpenSim's coordinate signs), GRF in BW = m |g| along
OpenSim's ground axes (x forward, y up, z right), the force of the ground on the foot.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

#: the 17 tracked joint angles (module doc), in Gait3D's coordinate order
TRACKED_ANGLES = (
    "pelvis_tilt", "pelvis_list", "pelvis_rotation",
    "hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r", "ankle_angle_r",
    "subtalar_angle_r", "mtp_angle_r",
    "hip_flexion_l", "hip_adduction_l", "hip_rotation_l", "knee_angle_l", "ankle_angle_l",
    "subtalar_angle_l", "mtp_angle_l",
)
#: the 6 GRF components: grf_<side>_<OpenSim ground axis>
GRF_NAMES = ("grf_r_x", "grf_r_y", "grf_r_z", "grf_l_x", "grf_l_y", "grf_l_z")
DEFAULT_PATH = Path(__file__).resolve().parents[2] / "data" / "gait3d_reference.csv"
SCALARS = ("duration_s", "speed_m_per_s", "mass_kg")


@dataclass(frozen=True, eq=False)
class Gait3DReference:
    """Mean and SD of the tracked signals at ``cycle_fraction`` (n,): angles (17, n) in rad, GRF
    (6, n) in BW; the cycle duration (s), walking speed (m/s) and the subject's mass (kg)."""

    cycle_fraction: np.ndarray
    angle_names: tuple[str, ...]
    angles_mean_rad: np.ndarray
    angles_sd_rad: np.ndarray
    grf_names: tuple[str, ...]
    grf_mean_bw: np.ndarray
    grf_sd_bw: np.ndarray
    duration_s: float
    speed_m_per_s: float
    mass_kg: float

    def at(self, fractions) -> "Gait3DReference":
        """The reference at cycle ``fractions`` (any reals, taken modulo 1) by periodic linear
        interpolation of means and SDs, e.g. ``at(np.arange(N) / N)`` for N collocation points."""
        f = np.mod(np.asarray(fractions, dtype=float).ravel(), 1.0)

        def interp(rows: np.ndarray) -> np.ndarray:
            return np.array([np.interp(f, self.cycle_fraction, row, period=1.0) for row in rows])

        return Gait3DReference(f, self.angle_names, interp(self.angles_mean_rad),
                               interp(self.angles_sd_rad), self.grf_names, interp(self.grf_mean_bw),
                               interp(self.grf_sd_bw), self.duration_s, self.speed_m_per_s, self.mass_kg)


def _column(table: pd.DataFrame, path: Path, name: str, sd: bool) -> np.ndarray:
    if name not in table.columns:
        raise ValueError(f"{path}: column {name!r} is missing")
    values = pd.to_numeric(table[name], errors="coerce").to_numpy(dtype=float)
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{path}: column {name!r} has missing or non-finite values "
                         f"(row {int(np.flatnonzero(~np.isfinite(values))[0]) + 1})")
    if sd and not np.all(values > 0):
        raise ValueError(f"{path}: column {name!r}: standard deviations must be positive "
                         f"(row {int(np.flatnonzero(~(values > 0))[0]) + 1})")
    return values


def _scalars(path: Path) -> dict[str, float]:
    try:
        meta = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f"{path}: cannot read: {exc}") from None
    out = {}
    for key in SCALARS:
        value = meta.get(key) if isinstance(meta, dict) else None
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not value > 0:
            raise ValueError(f"{path}: key {key!r} must be a positive number, got {value!r}")
        out[key] = float(value)
    return out


@lru_cache(maxsize=1)
def shipped_reference() -> Gait3DReference:
    """The shipped reference (DEFAULT_PATH), read once per process: every solve's NLP parameters and
    every job's outcomes read it."""
    return load_gait3d_reference()


def load_gait3d_reference(path: str | Path | None = None) -> Gait3DReference:
    """Read the reference CSV at ``path`` (default: the shipped one) and the ``.yaml`` beside it.
    Refuses (ValueError naming the file and column) a missing or non-finite column, a non-positive
    SD and cycle fractions that do not increase within [0, 1)."""
    path = DEFAULT_PATH if path is None else Path(path)
    try:
        table = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise ValueError(f"{path}: cannot read: {exc}") from None
    fraction = _column(table, path, "cycle_fraction", sd=False)
    if len(fraction) < 2 or fraction[0] < 0 or fraction[-1] >= 1 or not np.all(np.diff(fraction) > 0):
        raise ValueError(f"{path}: column 'cycle_fraction' must increase within [0, 1)")

    def block(names: tuple[str, ...], unit: str) -> tuple[np.ndarray, np.ndarray]:
        mean = np.array([_column(table, path, f"{n}_mean_{unit}", sd=False) for n in names])
        sd = np.array([_column(table, path, f"{n}_sd_{unit}", sd=True) for n in names])
        return mean, sd

    angles_mean, angles_sd = block(TRACKED_ANGLES, "deg")
    grf_mean, grf_sd = block(GRF_NAMES, "bw")
    return Gait3DReference(fraction, TRACKED_ANGLES, np.deg2rad(angles_mean), np.deg2rad(angles_sd),
                           GRF_NAMES, grf_mean, grf_sd, **_scalars(path.with_suffix(".yaml")))
