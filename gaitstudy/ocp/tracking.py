"""Tracking targets at the collocation points: Winter's normal-walking data (shipped in gaitstudy/data)
for the planar model, the 3D reference (:func:`gait3d_data`) for the 3D model.

Ten signals, in TRACKED order: right and left hip, knee, ankle angle (rad, model convention: knee
flexion negative) and right and left horizontal and vertical GRF (body weights).  The left signals of
the data are the right ones shifted by half a cycle.  Each signal is resampled with a periodic cubic
spline; standard deviations are floored at 2 deg and 0.02 BW (as the gait2d optimiser does).
Cycle duration 1.1396 +- 0.05 s at 1.325 m/s (winter_normal_scalars.csv).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

from .periodic_spline import periodic_cubic

TRACKED = ("hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l", "knee_angle_l",
           "ankle_angle_l", "GRF_x_r", "GRF_y_r", "GRF_x_l", "GRF_y_l")
ANGLE_SD_FLOOR_RAD = np.radians(2.0)
GRF_SD_FLOOR_BW = 0.02


@dataclass(frozen=True)
class TrackingData:
    """Targets at given cycle phases (fractions of a gait cycle from right heel strike)."""

    phases: np.ndarray          # (n,)
    mean: np.ndarray            # (n, 10) in TRACKED order
    sd: np.ndarray              # (n, 10)
    duration_s: float
    duration_sd_s: float
    speed_m_per_s: float


@lru_cache(maxsize=1)
def _tables() -> tuple[dict, dict]:
    """Winter's cycle table (column -> values over the cycle) and scalars (variable -> {mean, sd}),
    read with the csv module: pandas would add 0.2-0.3 s to the start of every worker."""
    data = resources.files("gaitstudy") / "data"
    with (data / "winter_normal_walking.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    cycle = {column: np.array([float(row[column]) for row in rows]) for column in rows[0]}
    with (data / "winter_normal_scalars.csv").open() as fh:
        scalars = {row["variable"]: {k: float(v) for k, v in row.items() if k in ("mean", "sd") and v}
                   for row in csv.DictReader(fh)}
    return cycle, scalars


def _unit(signal: str) -> str:
    return "BW" if signal.startswith("GRF") else "rad"


def winter_data(phases) -> TrackingData:
    """Winter's data at cycle phases ``phases`` (any real numbers; periodic with period 1)."""
    cycle, scalars = _tables()
    phases = np.asarray(phases, dtype=float)
    grid = np.append(cycle["pct_gait_cycle"] / 100.0, 1.0)
    mean, sd = [], []
    for name in TRACKED:
        for column, out in ((f"{name}_mean_{_unit(name)}", mean), (f"{name}_sd_{_unit(name)}", sd)):
            values = cycle[column]
            out.append(periodic_cubic(grid, np.append(values, values[0]), np.mod(phases, 1.0)))
    floors = np.array([GRF_SD_FLOOR_BW if n.startswith("GRF") else ANGLE_SD_FLOOR_RAD for n in TRACKED])
    return TrackingData(
        phases=phases,
        mean=np.column_stack(mean),
        sd=np.maximum(np.column_stack(sd), floors),
        duration_s=scalars["dur"]["mean"],
        duration_sd_s=scalars["dur"]["sd"],
        speed_m_per_s=scalars["speed"]["mean"],
    )


def reference_data(name: str, phases) -> TrackingData:
    """The tracking reference ``name`` of a model's `CollocationSpec` at cycle phases ``phases``:
    winter (:func:`winter_data`) or gait3d (`model.osim.reference_gait3d`, the 3D model's 17 angles
    and 6 GRF components)."""
    if name == "winter":
        return winter_data(phases)
    if name == "gait3d":
        return gait3d_data(phases)
    raise ValueError(f"no tracking reference {name!r} (winter, gait3d)")


def gait3d_data(phases) -> TrackingData:
    """The 3D reference (`model.osim.reference_gait3d`) at ``phases``: 17 angles then 6 GRF
    components (its order), their SDs; the duration's SD is Winter's (0.05 s: one subject's two
    strides give no usable spread)."""
    from ..model.osim.reference_gait3d import shipped_reference
    ref = shipped_reference().at(phases)
    return TrackingData(
        phases=np.asarray(phases, dtype=float),
        mean=np.vstack([ref.angles_mean_rad, ref.grf_mean_bw]).T,
        sd=np.vstack([ref.angles_sd_rad, ref.grf_sd_bw]).T,
        duration_s=ref.duration_s,
        duration_sd_s=_tables()[1]["dur"]["sd"],
        speed_m_per_s=ref.speed_m_per_s,
    )
