"""Noisy multi-cycle walks (task noisy_gait) and their figures (sections 6.5-6.6).

A walk file (docs/results-format.md, "Noisy gait") holds ``curve_phase`` (101 phases of a cycle) and
``curve_<name>`` arrays (intervals, sides, rows, 101): one curve per simulated interval over each
side's own cycle (sides: the leg of a half-cycle walk, or right and left of full cycles), for
heel_height_m, toe_height_m, joint_angles (rad), joint_moments (N m) and controls.
Figures (curves per condition: mean over the intervals of all its walks, ± SD over them shaded):
  ``clearance_figure``  heel and toe height (mm) over the cycle, one line per condition (figure 44)
  ``walk_figure``       hip, knee and ankle angle (deg) and moment (N m) per side (figure 47)
  ``thigh_figure``      vasti and hamstrings excitations of each side (figures 48-49; muscle-driven)
Convergence over the number of simulated intervals N_s (figure 45), for studies whose jobs walk more
than one N_s: ``convergence_table`` per (N_s, amplitude) over the successful replicates, and
``convergence_figure`` (objective and swing clearance against N_s, one line per amplitude).  As in
figure 45 the clearance of a walk is the mean over its swings of each swing's lowest point.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .cycles import LEG_MUSCLES
from .figures import DPI, _new_figure
from .results import ReportError, StudyResults

SIDE_NAMES = ("right", "left")
JOINT_NAMES = ("hip", "knee", "ankle")


@dataclass(frozen=True)
class Walk:
    path: Path
    header: dict
    phase: np.ndarray
    curves: dict        # name -> (intervals, sides, rows, len(phase))


def load_walk(path: str | Path) -> Walk:
    """A noisy_gait trajectory file; ReportError names the file when it is not one."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            if "curve_phase" not in data.files or "header" not in data.files:
                raise ReportError(f"{path}: no curve_phase or header (not a noisy_gait trajectory file)")
            curves = {k[len("curve_"):]: np.asarray(data[k], float) for k in data.files
                      if k.startswith("curve_") and k != "curve_phase"}
            return Walk(path, json.loads(str(data["header"])), np.asarray(data["curve_phase"], float), curves)
    except ReportError:
        raise
    except (OSError, ValueError, EOFError) as exc:
        raise ReportError(f"{path}: cannot read the trajectory file ({exc})") from None


CLEARANCES = ("swing_clearance_m_mean", "swing_clearance_m_min")


def walk_header(path: str | Path) -> dict:
    """The header of a noisy_gait trajectory file (without its arrays)."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            return json.loads(str(data["header"]))
    except (OSError, ValueError, EOFError, KeyError) as exc:
        raise ReportError(f"{path}: cannot read the header of the trajectory file ({exc})") from None


def walk_rows(results: StudyResults) -> tuple[pd.DataFrame, list[str]]:
    """The successful jobs with their N_s (``cycles``) and noise amplitude (``amplitude_nm``), read
    from each trajectory header, beside objective and swing_clearance_m_mean / _min; unreadable files
    are left out with a note."""
    ok = results.table[results.table["state"] == "ok"]
    rows, problems = [], []
    for r in ok.itertuples():
        path = results.trajectory_path(r.job_id)
        try:
            header = walk_header(path)
            cycles, amplitude = int(header["cycles"]), float(header["options"]["noise"]["amplitude_nm"])
        except ReportError as exc:
            problems.append(str(exc))
            continue
        except (KeyError, TypeError, ValueError) as exc:
            problems.append(f"{path}: no cycles or noise amplitude in the header ({exc!r})")
            continue
        rows.append({"job_id": r.job_id, "cycles": cycles, "amplitude_nm": amplitude, "objective": float(r.objective),
                     **{c: float(getattr(r, c, np.nan)) for c in CLEARANCES}})
    notes = [f"{len(problems)} trajectory file(s) unreadable, left out: " + "; ".join(problems[:3])] if problems else []
    return pd.DataFrame(rows, columns=["job_id", "cycles", "amplitude_nm", "objective", *CLEARANCES]), notes


def convergence_table(rows: pd.DataFrame) -> pd.DataFrame:
    """Per (cycles, amplitude_nm), sorted: successful replicates, the best (lowest) objective, mean and
    SD of the objective over them, the best job's swing clearance (mm; mean over its swings as in
    figure 45, and its lowest swing), and the lowest swing over all replicates (mm)."""
    out = []
    for (cycles, amplitude), group in rows.groupby(["cycles", "amplitude_nm"], sort=True):
        best = group.loc[group["objective"].idxmin()]
        out.append({"cycles": cycles, "amplitude_nm": amplitude, "successful": len(group),
                    "best_objective": best["objective"], "mean_objective": group["objective"].mean(),
                    "sd_objective": group["objective"].std(ddof=1) if len(group) > 1 else np.nan,
                    "best_mean_clearance_mm": 1e3 * best["swing_clearance_m_mean"],
                    "best_min_clearance_mm": 1e3 * best["swing_clearance_m_min"],
                    "min_clearance_mm": 1e3 * group["swing_clearance_m_min"].min(),
                    "best_job_id": best["job_id"]})
    return pd.DataFrame(out, columns=["cycles", "amplitude_nm", "successful", "best_objective", "mean_objective",
                                      "sd_objective", "best_mean_clearance_mm", "best_min_clearance_mm",
                                      "min_clearance_mm", "best_job_id"])


def convergence_figure(rows: pd.DataFrame, table: pd.DataFrame, path: Path) -> tuple[Path | None, list[str]]:
    """Objective (left) and swing clearance in mm (right: mean over the swings of each swing's lowest
    point) against N_s, one colour per noise amplitude: every successful replicate a dot, the best
    replicate joined by a line."""
    if rows["cycles"].nunique() < 2:
        return None, ["convergence over the cycles: the jobs walk one number of cycles"]
    fig = _new_figure((10, 3.6))
    axes = fig.subplots(1, 2).ravel()
    for k, (amplitude, best) in enumerate(table.groupby("amplitude_nm", sort=True)):
        every = rows[rows["amplitude_nm"] == amplitude]
        color = f"C{k % 10}"
        for ax, column, best_column, scale in ((axes[0], "objective", "best_objective", 1.0),
                                               (axes[1], "swing_clearance_m_mean", "best_mean_clearance_mm", 1e3)):
            ax.plot(every["cycles"], scale * every[column], ".", color=color, alpha=0.4)
            ax.plot(best["cycles"], best[best_column], "o-", color=color, label=f"{amplitude:g} N m")
    axes[0].set_ylabel("objective", fontsize="small")
    axes[1].set_ylabel("swing clearance (mm), mean of the swings' lowest", fontsize="small")
    ticks = sorted(rows["cycles"].unique())
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xticks(ticks, [str(c) for c in ticks])
        ax.set_xlabel("simulated intervals N_s")
    return _save(fig, axes, path), []


def pooled(walks: list[Walk], name: str) -> np.ndarray:
    """The curves of ``name`` of all walks stacked over their intervals (intervals, sides, rows, n)."""
    return np.concatenate([w.curves[name] for w in walks], axis=0)


def _band(ax, phase, curves, color, label, scale=1.0):
    mean = curves.mean(axis=0) * scale
    sd = (curves.std(axis=0, ddof=1) if curves.shape[0] > 1 else np.zeros_like(mean)) * abs(scale)
    ax.plot(100 * phase, mean, color=color, linewidth=1.2, label=label)
    ax.fill_between(100 * phase, mean - sd, mean + sd, color=color, alpha=0.2, linewidth=0)


def _save(fig, axes, path: Path) -> Path:
    for ax in axes:
        ax.grid(True, linewidth=0.3)
    axes[0].legend(fontsize="x-small", ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    return path


def clearance_figure(groups: dict[str, list[Walk]], path: Path) -> tuple[Path | None, list[str]]:
    """Heel (left panel) and toe (right) height over the cycle of the first side, per condition."""
    if not groups:
        return None, ["foot clearance: no walks"]
    fig = _new_figure((10, 3.6))
    axes = fig.subplots(1, 2).ravel()
    for k, (condition, walks) in enumerate(groups.items()):
        for ax, name in zip(axes, ("heel_height_m", "toe_height_m")):
            _band(ax, walks[0].phase, pooled(walks, name)[:, 0, 0], f"C{k % 10}", condition, 1000.0)
    for ax, title in zip(axes, ("heel", "toe")):
        ax.set_title(f"{title} height (mm)", fontsize="small")
        ax.set_xlabel("gait cycle (%)")
    return _save(fig, axes, path), []


def walk_figure(groups: dict[str, list[Walk]], path: Path) -> tuple[Path | None, list[str]]:
    """Joint angles (deg) and moments (N m), mean ± SD over the intervals, one column per side."""
    if not groups:
        return None, ["walk curves: no walks"]
    n_sides = next(iter(groups.values()))[0].curves["joint_angles"].shape[1]
    fig = _new_figure((5 * n_sides, 12))
    axes = fig.subplots(6, n_sides, squeeze=False)
    for k, (condition, walks) in enumerate(groups.items()):
        for name, offset, scale in (("joint_angles", 0, np.degrees(1.0)), ("joint_moments", 3, 1.0)):
            curves = pooled(walks, name)
            for side in range(min(n_sides, curves.shape[1])):
                for j in range(3):
                    _band(axes[offset + j, side], walks[0].phase, curves[:, side, j], f"C{k % 10}", condition, scale)
    for side in range(n_sides):
        for j, joint in enumerate(JOINT_NAMES):
            axes[j, side].set_ylabel(f"{joint} angle (deg)", fontsize="small")
            axes[3 + j, side].set_ylabel(f"{joint} moment (N m)", fontsize="small")
        axes[0, side].set_title(SIDE_NAMES[side] if n_sides > 1 else "leg", fontsize="small")
        axes[-1, side].set_xlabel("gait cycle (%)")
    return _save(fig, list(axes.ravel()), path), []


def thigh_figure(groups: dict[str, list[Walk]], path: Path) -> tuple[Path | None, list[str]]:
    """Vasti and hamstrings excitations, mean ± SD over the intervals, per side (muscle-driven walks)."""
    muscle = {k: v for k, v in groups.items() if v[0].curves["controls"].shape[2] == len(LEG_MUSCLES)}
    if not muscle:
        return None, ["thigh excitations: no muscle-driven walks"]
    n_sides = next(iter(muscle.values()))[0].curves["controls"].shape[1]
    fig = _new_figure((5 * n_sides, 6))
    axes = fig.subplots(2, n_sides, squeeze=False)
    rows = {name: LEG_MUSCLES.index(name) for name in ("vasti", "hamstrings")}
    for k, (condition, walks) in enumerate(muscle.items()):
        curves = pooled(walks, "controls")
        for side in range(n_sides):
            for i, (name, row) in enumerate(rows.items()):
                _band(axes[i, side], walks[0].phase, curves[:, side, row], f"C{k % 10}", condition)
    for side in range(n_sides):
        for i, name in enumerate(rows):
            axes[i, side].set_ylabel(f"{name} excitation", fontsize="small")
        axes[0, side].set_title(SIDE_NAMES[side], fontsize="small")
        axes[-1, side].set_xlabel("gait cycle (%)")
    return _save(fig, list(axes.ravel()), path), []


WALK_FIGURES = {"foot_clearance": clearance_figure, "walk_curves": walk_figure,
                "thigh_excitations": thigh_figure}
