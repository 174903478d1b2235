"""Chapter IV's 3D gait figures (dissertation section 4.3, figures 16-25) of a gait3d study.

Two figure types, drawn for each comparison the study's conditions allow:
  legs  (figures 16, 18, 20, 22, 24)  joint angles (deg) and joint moments (N m/(kg m)) of hip flexion,
        adduction and rotation, knee, ankle, subtalar and mtp of the prosthesis and the intact leg,
        and the ground reaction forces (BW, 3 ground-axis components per foot)
  upper (figures 17, 19, 21, 23, 25)  hip and knee reaction loads of both legs (resultant force N/kg,
        knee abduction moment N m/(kg m)), lumbar extension, bending and rotation and the five arm
        coordinates of each arm (angles deg, moments N m/(kg m))
Comparisons: ABLE against TTA in the reference alignment (16/17); the reference against each
alignment family of Table III the study has: FLE/EXT (18/19), ADD/ABD (20/21), MTR/LTR (22/23),
INR/EXR (24/25).  A condition's role comes from its factor levels (a level REF, FLE1, ... names its
alignment); a condition whose trajectories have no prosthesis is ABLE, and a prosthesis condition
without an alignment level (a study with no alignment factor) is the reference.

Per condition the curves are the mean over its subjects (one successful job each; the lowest
objective of a subject's successful replicates) with ± 1 SD (ddof 1) shaded where there are two or
more, over the gait cycle from heel strike of the prosthesis side (right for able-bodied models),
on the 0-100 % grid of cycles.GRID for every curve, the intact side included, as the dissertation's
captions say ("starting at heel strike of the prosthesis side").  The heel strike is the upward
crossing of HEEL_STRIKE_BW by that foot's vertical GRF (gaitstudy.lab.events.foot_events, on the
periodic cycle repeated three times; several crossings: the one that starts the longest stance);
a job without one is drawn from its phase 0 (the reference data's right heel strike) with a note.

Normalisations (/work/shared/seed/000_ac319f1c1c328c56.txt, section 4.2.3, line 913: "All forces were
normalized to weight in kg, and the joint moments were normalized to height (m) and weight (kg) of the
subjects"; line 919, figure 16: "The joint moments were normalized to the height and weight of the
subjects. The ground reaction forces were normalized to weight"; line 929, figure 17: "The joint and
reaction moments were normalized to height and weight ..., the reaction forces were normalized to
weight"; the captions, lines 938 and 943: "starting at heel strike of the prosthesis side"):
joint moments and reaction moments / (mass x height), reaction forces / mass (N/kg, Table IV's
"N/BW"), GRFs / body weight (BW = mass x g, signal_grf_bw, the unit of the tracked data).  Mass and
height are the trajectory header's model.mass_kg and model.height_m.

Row layouts (docs/results-format.md, "3D gait"; the coordinate order of gaitstudy.model.osim.gait3d.
Gait3D.coordinates, which the report does not import and the trajectory header does not hold; a
test checks they agree): X[0:33] = q in COORDINATES order, signal_joint_angles = COORDINATES[6:],
signal_joint_moments = COORDINATES (pelvis rows 0), signal_grf_bw = R Fx Fy Fz, L Fx Fy Fz (ground axes
x forward, y up, z right), signal_<hip|knee>_load_femur_<s> = [F xyz (N), M xyz (N m)] in femur axes,
signal_<hip|knee>_force_per_kg_<s> and signal_knee_abduction_moment_per_kg_m_<s> one row each.
Signs are the model's (OpenSim) coordinate signs; each panel title names the positive direction and
a moment is positive when it acts in that direction.

Files per figure: figures/gait3d_figure<k>.png and .csv (columns CSV_COLUMNS: per condition,
quantity and % of the cycle the mean and SD over subjects and their number; the upper figures' CSV
also holds the femur-axis components of the hip and knee loads, row 'extra').
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..lab.errors import LabDataError
from ..lab.events import foot_events
from .cycles import GRID, mean_sd
from .figures import DPI, _new_figure
from .results import ReportError, StudyResults, Trajectory, load_trajectory

COORDINATES = (
    "pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz",
    "hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r", "ankle_angle_r",
    "subtalar_angle_r", "mtp_angle_r",
    "hip_flexion_l", "hip_adduction_l", "hip_rotation_l", "knee_angle_l", "ankle_angle_l",
    "subtalar_angle_l", "mtp_angle_l",
    "lumbar_extension", "lumbar_bending", "lumbar_rotation",
    "arm_flex_r", "arm_add_r", "arm_rot_r", "elbow_flex_r", "pro_sup_r",
    "arm_flex_l", "arm_add_l", "arm_rot_l", "elbow_flex_l", "pro_sup_l",
)
ANGLE_COORDINATES = COORDINATES[6:]  # rows of signal_joint_angles
HEEL_STRIKE_BW = 0.05
MIN_PHASE = 0.05  # shortest stance or swing (fraction of the cycle) foot_events keeps

#: (coordinate without side suffix, positive direction) per panel; the signs follow the joint axes of
#: the Hamner model file (x forward, y up, z right; left-side axes mirrored)
LEG = (("hip_flexion", "hip flexion"), ("hip_adduction", "hip adduction"),
       ("hip_rotation", "hip internal rotation"), ("knee_angle", "knee extension"),
       ("ankle_angle", "ankle dorsiflexion"), ("subtalar_angle", "subtalar inversion"),
       ("mtp_angle", "mtp (toe) extension"))
LUMBAR = (("lumbar_extension", "lumbar extension"), ("lumbar_bending", "lumbar bending to the right"),
          ("lumbar_rotation", "lumbar rotation to the left"))
ARM = (("arm_flex", "shoulder flexion"), ("arm_add", "shoulder adduction"),
       ("arm_rot", "shoulder internal rotation"), ("elbow_flex", "elbow flexion"), ("pro_sup", "pronation"))
GRF_AXES = (("x", 0, "GRF forward"), ("y", 1, "GRF up"), ("z", 2, "GRF to the right"))
LOADS = (("hip_force", "hip reaction force |F|", "N/kg"), ("knee_force", "knee reaction force |F|", "N/kg"),
         ("knee_abduction_moment", "knee abduction (valgus) moment", "N m/(kg m)"))
EXTRA = tuple((f"{joint}_load_femur", i, f"{joint} load {part} (femur axes)",
               "N/kg" if i < 3 else "N m/(kg m)")
              for joint in ("hip", "knee") for i, part in enumerate(("Fx", "Fy", "Fz", "Mx", "My", "Mz")))

ANGLE_UNIT, MOMENT_UNIT = "deg", "N m/(kg m)"
ALIGNMENT = re.compile(r"(REF|FLE|EXT|ADD|ABD|MTR|LTR|INR|EXR)(\d*)")
#: (name, prefixes in the text's order, description, figure numbers)
FAMILIES = (("sagittal", ("FLE", "EXT"), "sagittal plane rotational alignment change (flexion FLE, extension EXT)",
             (18, 19)),
            ("frontal_rotation", ("ADD", "ABD"), "frontal plane rotational alignment change (adduction ADD, "
             "abduction ABD)", (20, 21)),
            ("frontal_translation", ("MTR", "LTR"), "frontal plane translational alignment change (medial "
             "MTR, lateral LTR)", (22, 23)),
            ("transverse", ("INR", "EXR"), "transverse plane rotational alignment change (internal INR, "
             "external EXR rotation)", (24, 25)))
CSV_COLUMNS = ("figure", "condition", "row", "quantity", "side", "coordinate", "unit", "n_subjects",
               "pct_gait_cycle", "mean", "sd")
SIDE_NAMES = ("prosthesis", "intact")
XLABEL = "% gait cycle from prosthesis-side heel strike"


@dataclass(frozen=True)
class Panel:
    """One axes: ``kind`` angle | moment | grf | load | extra, the coordinate (or GRF axis, load
    name) without side suffix, ``side`` prosthesis | intact | None (lumbar), its title and unit;
    ``row`` for extra: the row of the femur-axis load signal."""

    kind: str
    name: str
    side: str | None
    title: str
    unit: str
    row: int = 0


@dataclass
class Job3D:
    """A successful gait3d job read for the figures: its curves start at ``heel_strike`` (phase)."""

    job_id: str
    condition: str
    subject: object
    traj: Trajectory
    prosthesis: str          # 'r' or 'l' (right for able-bodied)
    intact: str
    heel_strike: float
    heel_strike_found: bool

    @property
    def mass(self) -> float:
        return self.traj.mass_kg

    @property
    def height(self) -> float:
        return float(self.traj.header["model"]["height_m"])

    def side(self, panel_side: str | None) -> str:
        """The side letter of a panel's side ('prosthesis', 'intact'; '' for None, the lumbar panels)."""
        return {"prosthesis": self.prosthesis, "intact": self.intact, None: ""}[panel_side]


@dataclass(frozen=True)
class Made:
    """A written figure: its number, title, caption and files."""

    number: int
    title: str
    caption: str
    png: Path
    csv: Path


@dataclass
class Figures3D:
    made: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    heel_strikes: pd.DataFrame = field(default_factory=pd.DataFrame)


def _side_letter(side) -> str | None:
    if side in (None, ""):
        return None
    side = str(side).lower()
    if side in ("r", "right"):
        return "r"
    if side in ("l", "left"):
        return "l"
    raise ReportError(f"unknown prosthesis side {side!r}")


def heel_strike(traj: Trajectory, side: str) -> float | None:
    """Phase (fraction of the cycle, [0, 1)) of the heel strike of foot ``side`` ('r'/'l'): the
    upward crossing of HEEL_STRIKE_BW by its vertical GRF (module docstring); None without one."""
    fy = traj.signals["grf_bw"][1 if side == "r" else 4]
    n = fy.size
    start = float(traj.signal_phases[0])
    try:
        events = foot_events(np.tile(fy, 3), float(n), HEEL_STRIKE_BW, min_contact_s=MIN_PHASE,
                             min_swing_s=MIN_PHASE, start_s=start - 1.0, name=f"vertical GRF {side} (BW)")
    except LabDataError:
        return None
    strikes = [t for t in events.heel_strike_s if start <= t < start + 1.0]
    if not strikes:
        return None

    def stance(t: float) -> float:
        later = events.toe_off_s[events.toe_off_s > t]
        return float(later[0] - t) if later.size else 0.0

    return float(max(strikes, key=stance) % 1.0)


def _raw(job: Job3D, panel: Panel) -> np.ndarray | None:
    """(N,) values of ``panel`` at the job's collocation points, normalised; None without the signal."""
    s = job.side(panel.side)
    suffix = f"_{s}" if s else ""
    signals = job.traj.signals
    if panel.kind == "angle":
        values = signals.get("joint_angles")
        return None if values is None else np.degrees(values[ANGLE_COORDINATES.index(panel.name + suffix)])
    if panel.kind == "moment":
        values = signals.get("joint_moments")
        return None if values is None else values[COORDINATES.index(panel.name + suffix)] / (job.mass * job.height)
    if panel.kind == "grf":
        values = signals.get("grf_bw")
        return None if values is None else values[(0 if s == "r" else 3) + "xyz".index(panel.name)]
    if panel.kind == "load":
        unit = "per_kg_m" if panel.name == "knee_abduction_moment" else "per_kg"
        values = signals.get(f"{panel.name}_{unit}{suffix}")
        return None if values is None else values[0]
    values = signals.get(f"{panel.name}{suffix}")  # extra: femur-axis load components
    if values is None:
        return None
    return values[panel.row] / (job.mass if panel.row < 3 else job.mass * job.height)


def _coordinate(job: Job3D, panel: Panel) -> str:
    s = job.side(panel.side)
    if panel.kind == "grf":
        return f"grf_{s}_{panel.name}"
    if panel.kind == "extra":
        return f"{panel.name}_{s}[{panel.row}]"
    return panel.name + (f"_{s}" if s else "")


def curve(job: Job3D, panel: Panel) -> np.ndarray | None:
    """``panel``'s values of ``job`` on GRID, phase 0 at the job's prosthesis-side heel strike
    (periodic linear interpolation); None without the signal."""
    raw = _raw(job, panel)
    if raw is None:
        return None
    return np.interp(GRID + job.heel_strike, job.traj.signal_phases, raw, period=1.0)


def _leg_rows() -> list[tuple[str, list[Panel]]]:
    rows = []
    for kind, unit, what in (("angle", ANGLE_UNIT, "angles"), ("moment", MOMENT_UNIT, "moments")):
        for side in SIDE_NAMES:
            rows.append((f"{side} side\n{what} ({unit})",
                         [Panel(kind, name, side, title, unit) for name, title in LEG]))
    for side in SIDE_NAMES:
        rows.append((f"{side} side\nGRF (BW)",
                     [Panel("grf", axis, side, title, "BW") for axis, _, title in GRF_AXES]))
    return rows


def _upper_rows() -> list[tuple[str, list[Panel]]]:
    rows = [(f"{side} side\nreaction loads", [Panel("load", name, side, title, unit) for name, title, unit in LOADS])
            for side in SIDE_NAMES]
    for kind, unit, what in (("angle", ANGLE_UNIT, "angles"), ("moment", MOMENT_UNIT, "moments")):
        rows.append((f"lumbar\n{what} ({unit})", [Panel(kind, name, None, title, unit) for name, title in LUMBAR]))
        rows += [(f"{side} side arm\n{what} ({unit})", [Panel(kind, name, side, title, unit) for name, title in ARM])
                 for side in SIDE_NAMES]
    return rows


def _extra_panels() -> list[Panel]:
    return [Panel("extra", name, side, title, unit, row) for side in SIDE_NAMES for name, row, title, unit in EXTRA]


LEG_ROWS = _leg_rows()
UPPER_ROWS = _upper_rows()


# ----------------------------------------------------------------------------------------------
# jobs and conditions
# ----------------------------------------------------------------------------------------------


def _levels(results: StudyResults, condition: str) -> list[str]:
    """The factor levels of ``condition`` (its rows' factor columns, else its name split at '/')."""
    rows = results.table[results.table["condition"] == condition]
    found = []
    for factor in results.factors:
        if factor in rows.columns:
            found += [str(v) for v in rows[factor].dropna().unique()]
    return found or str(condition).split("/")


def alignment_code(results: StudyResults, condition: str) -> str | None:
    """The Table III alignment level (REF, FLE1, ...) among the condition's factor levels, or None."""
    for level in _levels(results, condition):
        if ALIGNMENT.fullmatch(level.strip().upper()):
            return level.strip().upper()
    return None


def load_jobs(results: StudyResults) -> tuple[dict[str, list[Job3D]], list[str]]:
    """condition -> its successful jobs (one per subject) with their heel strikes; notes on every job
    left out (not successful, unreadable, half cycle) and on conditions without a successful job."""
    table = results.table
    notes, groups = [], {}
    for condition in results.conditions():
        rows = table[table["condition"] == condition]
        ok = rows[rows["state"] == "ok"]
        failed, missing = int((rows["state"] == "failed").sum()), int((rows["state"] == "missing").sum())
        if ok.empty:
            notes.append(f"condition {condition}: no successful job ({failed} failed, {missing} missing), "
                         "not in the 3D figures")
            continue
        if failed or missing:
            notes.append(f"condition {condition}: {failed + missing} of {len(rows)} job(s) left out of its mean "
                         f"(not successful: {failed} failed, {missing} missing)")
        if results.replicated:
            ok = ok.sort_values("objective", kind="mergesort")
            keep = ok["subject"].isna() | ~ok.duplicated("subject")
            if (~keep).any():
                notes.append(f"condition {condition}: per subject the successful replicate with the lowest "
                             f"objective ({int((~keep).sum())} other replicate(s) not drawn)")
            ok = ok[keep]
        loaded = []
        for r in ok.itertuples():
            try:
                traj = load_trajectory(results.trajectory_path(r.job_id))
                prosthesis = _side_letter(traj.prosthesis_side)
            except ReportError as exc:
                notes.append(f"job {r.job_id} ({condition}) left out: {exc}")
                continue
            if traj.cycle != "full" or "grf_bw" not in traj.signals or traj.signals["grf_bw"].shape[0] != 6:
                notes.append(f"job {r.job_id} ({condition}) left out: not a full 3D gait cycle with 6-row "
                             "signal_grf_bw")
                continue
            side = prosthesis or "r"
            phase = heel_strike(traj, side)
            if phase is None:
                notes.append(f"job {r.job_id} ({condition}): no heel strike of foot {side} found (vertical GRF "
                             f"never rises through {HEEL_STRIKE_BW:g} BW); drawn from phase 0")
            loaded.append(Job3D(r.job_id, condition, r.subject, traj, side, "l" if side == "r" else "r",
                                0.0 if phase is None else phase, phase is not None))
        if loaded:
            groups[condition] = loaded
        else:
            notes.append(f"condition {condition}: no readable trajectory, not in the 3D figures")
    return groups, notes


def comparisons(results: StudyResults, groups: dict[str, list[Job3D]]) -> tuple[list, list[str]]:
    """[(numbers (legs, upper), description, [conditions])] of the figure pairs the drawn conditions
    allow (module docstring), and notes."""
    notes, able, reference, coded = [], [], [], {}
    for condition, jobs in groups.items():
        code = alignment_code(results, condition)
        if code is None and all(j.traj.prosthesis_side in (None, "") for j in jobs):
            able.append(condition)
        elif code in (None, "REF"):
            reference.append(condition)
        else:
            prefix, level = ALIGNMENT.fullmatch(code).groups()
            coded[condition] = (prefix, int(level or 0))
    ref_name = results.reference_condition
    if len(reference) > 1:
        chosen = ref_name if ref_name in reference else reference[0]
        notes.append(f"several reference-alignment conditions ({', '.join(reference)}): {chosen} used as REF")
        reference = [chosen]
    if len(able) > 1:
        notes.append(f"several able-bodied conditions ({', '.join(able)}): {able[0]} used as ABLE")
        able = able[:1]
    out = []
    if able or reference:
        out.append(((16, 17), "able-bodied gait (ABLE) and TTA gait in the reference alignment (REF)",
                    able + reference))
        if not able:
            notes.append("figures 16-17: no successful able-bodied condition; TTA (REF) alone")
        if not reference:
            notes.append("figures 16-17: no successful reference-alignment TTA condition; ABLE alone")
    else:
        notes.append("figures 16-17 not made: no successful ABLE or reference-alignment condition")
    absent = []
    for name, prefixes, description, numbers in FAMILIES:
        members = sorted((c for c in coded if coded[c][0] in prefixes),
                         key=lambda c: (prefixes.index(coded[c][0]), coded[c][1]))
        if members:
            out.append((numbers, description, reference + members))
        else:
            absent.append(f"{numbers[0]}-{numbers[1]} ({'/'.join(prefixes)})")
    if absent:
        notes.append("figures " + ", ".join(absent) + " not made: no successful condition of that alignment family")
    return out, notes


# ----------------------------------------------------------------------------------------------
# curves, CSV and drawing
# ----------------------------------------------------------------------------------------------


def condition_stats(jobs: list[Job3D], panel: Panel) -> tuple[np.ndarray, np.ndarray, int] | None:
    """Mean and SD (ddof 1; NaN for one subject) over ``jobs`` of ``panel`` on GRID, and n."""
    curves = [c for c in (curve(j, panel) for j in jobs) if c is not None]
    if not curves:
        return None
    mean, sd = mean_sd(curves)
    return mean, sd, len(curves)


def figure_frame(number: int, groups: dict[str, list[Job3D]], conditions: list[str],
                 rows: list[tuple[str, list[Panel]]], extra: list[Panel] = ()) -> tuple[pd.DataFrame, dict]:
    """The long CSV table of one figure (CSV_COLUMNS) and {(condition, panel): (mean, sd, n)}."""
    stats, parts = {}, []
    pct = 100.0 * GRID
    listed = [(label, p) for label, panels in rows for p in panels] + [("extra", p) for p in extra]
    for condition in conditions:
        for label, panel in listed:
            found = condition_stats(groups[condition], panel)
            if found is None:
                continue
            stats[(condition, panel)] = found
            mean, sd, n = found
            parts.append(pd.DataFrame({
                "figure": number, "condition": condition, "row": label.replace("\n", ", "), "quantity": panel.title,
                "side": panel.side or "", "coordinate": _coordinate(groups[condition][0], panel),
                "unit": panel.unit, "n_subjects": n, "pct_gait_cycle": pct, "mean": mean, "sd": sd}))
    frame = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=list(CSV_COLUMNS))
    return frame[list(CSV_COLUMNS)], stats


def _style(k: int, condition: str, reference: str | None) -> dict:
    if condition == reference:
        return {"color": "k", "linestyle": "-"}
    return {"color": f"C{k % 10}", "linestyle": ("-", "--", ":")[k // 10 % 3]}


def draw(path: Path, title: str, rows: list[tuple[str, list[Panel]]], conditions: list[str],
         stats: dict, counts: dict, reference: str | None) -> Path:
    """A grid with one panel row per ``rows`` entry; per condition its mean line and ± SD band."""
    ncols = max(len(panels) for _, panels in rows)
    size = (2.6 * ncols + 0.8, 1.9 * len(rows) + 1.2)
    fig = _new_figure(size)
    axes = fig.subplots(len(rows), ncols, squeeze=False, sharex=True)
    pct = 100.0 * GRID
    for r, (label, panels) in enumerate(rows):
        for c in range(ncols):
            ax = axes[r, c]
            if c >= len(panels):
                ax.set_axis_off()
                continue
            panel = panels[c]
            for k, condition in enumerate(conditions):
                found = stats.get((condition, panel))
                if found is None:
                    continue
                mean, sd, _ = found
                style = _style(k, condition, reference)
                ax.plot(pct, mean, linewidth=1.2, label=f"{condition} (n={counts[condition]})", **style)
                if np.isfinite(sd).all():
                    ax.fill_between(pct, mean - sd, mean + sd, color=style["color"], alpha=0.15, linewidth=0)
            ax.set_title(panel.title, fontsize="x-small")
            ax.tick_params(labelsize="xx-small")
            ax.locator_params(axis="y", nbins=4)
            ax.grid(True, linewidth=0.3)
            ax.set_xlim(0, 100)
            ax.set_xticks((0, 20, 40, 60, 80, 100))
            if c == 0:
                ax.set_ylabel(label, fontsize="x-small")
            if r == len(rows) - 1 or c >= len(rows[r + 1][1]):
                ax.set_xlabel(XLABEL, fontsize="xx-small")
                ax.tick_params(labelbottom=True)
    handles = {}
    for ax in axes.ravel():
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.suptitle(title, fontsize="small")
    fig.legend(list(handles.values()), list(handles), loc="upper right", fontsize="x-small", ncol=min(6, len(handles)),
               frameon=False)
    fig.subplots_adjust(left=0.75 / size[0], right=1 - 0.15 / size[0], bottom=0.5 / size[1], top=1 - 0.8 / size[1],
                        hspace=0.5, wspace=0.3)
    fig.savefig(path, dpi=DPI)
    return path


def _captions(number: int, description: str, conditions: list[str], counts: dict) -> tuple[str, str]:
    shown = ", ".join(f"{c} (n={counts[c]})" for c in conditions)
    common = (f"Mean over subjects (lines) and ± 1 SD (bands, where n > 1) of {shown}, over the gait cycle "
              "starting at heel strike of the prosthesis side (the right side for able-bodied gait; every curve, "
              "the intact side's too, on this time axis). Panel titles name the positive direction (the model's "
              "coordinate signs); a moment is positive when it acts in that direction.")
    if number % 2 == 0:
        title = f"Figure {number} analogue: joint angles, joint moments and GRFs of the legs, {description}"
        caption = (f"{common} Rows: joint angles (deg) of the prosthesis and the intact leg (hip flexion, adduction, "
                   "internal rotation, knee extension, ankle dorsiflexion, subtalar inversion, mtp extension), their "
                   "joint moments normalised to body mass and height (N m/(kg m)), and the ground reaction forces on "
                   "each foot in ground axes (x forward, y up, z to the right) normalised to body weight (BW).")
    else:
        title = (f"Figure {number} analogue: knee and hip reaction loads, lumbar and arm angles and moments, "
                 f"{description}")
        caption = (f"{common} Rows: reaction loads of the prosthesis and the intact leg (resultant hip and knee "
                   "intersegmental force per body mass, N/kg (Table IV's N/BW), and knee abduction (valgus) moment "
                   "on the tibia about the femur's x axis per body mass and height, N m/(kg m)), lumbar angles "
                   "(deg), arm angles of the prosthesis-side and intact-side arm (deg), then the same joints' "
                   "moments per body mass and height (N m/(kg m)). The loads are the total loads across the joint, "
                   "muscle forces included (gaitstudy/model/osim/joint_loads.py), not OpenSim's JointReaction "
                   "loads; the CSV also holds their femur-axis components (row 'extra': forces N/kg, moments "
                   "N m/(kg m)).")
    return title, caption


def write_figures(results: StudyResults, folder: Path) -> Figures3D:
    """The figure 16-25 analogues the study allows, written into ``folder`` (module docstring)."""
    folder.mkdir(parents=True, exist_ok=True)
    groups, notes = load_jobs(results)
    pairs, more = comparisons(results, groups)
    out = Figures3D(notes=notes + more)
    out.heel_strikes = pd.DataFrame(
        [{"job_id": j.job_id, "condition": j.condition, "subject": j.subject,
          "prosthesis_side": j.prosthesis if j.traj.prosthesis_side else f"none (ABLE: {j.prosthesis})",
          "heel_strike_pct": 100.0 * j.heel_strike, "found": j.heel_strike_found}
         for jobs in groups.values() for j in jobs],
        columns=["job_id", "condition", "subject", "prosthesis_side", "heel_strike_pct", "found"])
    for numbers, description, conditions in pairs:
        counts = {c: len(groups[c]) for c in conditions}
        reference = next((c for c in conditions if alignment_code(results, c) in (None, "REF")
                          and any(j.traj.prosthesis_side for j in groups[c])), None)
        for number, rows, extra in ((numbers[0], LEG_ROWS, ()), (numbers[1], UPPER_ROWS, _extra_panels())):
            frame, stats = figure_frame(number, groups, conditions, rows, extra)
            missing = sorted({p.title for _, panels in rows for p in panels
                              if not any((c, p) in stats for c in conditions)})
            if missing:
                out.notes.append(f"figure {number}: no data for {len(missing)} panel(s) (signal missing in the "
                                 f"trajectory files): {', '.join(missing)}")
            if frame.empty:
                out.notes.append(f"figure {number} not written: no data")
                continue
            stem = f"gait3d_figure{number}"
            csv_path = folder / f"{stem}.csv"
            frame.to_csv(csv_path, index=False)
            title, caption = _captions(number, description, conditions, counts)
            png = draw(folder / f"{stem}.png", title, rows, conditions, stats, counts, reference)
            out.made.append(Made(number, title, caption, png, csv_path))
    return out
