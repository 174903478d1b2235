"""Options of the lab_trial task (:class:`LabTrialOptions`): one lab trial through section 5.2.1
(joint angles and moments, muscle states, the seven metabolic models, the measured cost).

  data_folder: data            # folder of the trial files; relative to the study file (expand.py)
  trial:                        # usually set per level of the study's trial factor
    subject: S01                # who walked (the repeated-measures correlation groups by it)
    type: 1.3 m/s level         # trial type (figures 29-30 group by it); default "<speed> m/s <incline> %"
    height_m: 1.75
    mass_kg: 70
    speed_m_per_s: 1.3
    incline_pct: 0              # a label: the data are processed in the lab frame as they are
    markers: S01/normal.c3d     # .c3d (markers, and plates unless forces is given) or .trc
    forces: null                # OpenSim GRF .mot (plates); default: the C3D's plates
    kinematics: null            # OpenSim IK .mot instead of markers; needs model (.osim)
    model: null
    gas: S01/normal_gas.csv     # gas exchange of the walk; null: no measured cost (a missing measurement)
    rest_gas: S01/rest_gas.csv  # the subject's resting trial
    plates: {r: plate1, l: plate2}
    marker_names: {shoulder_r: R.Acromion, hip_r: R.Trochanter, ...}   # 12 entries, markers path
    axes: {forward: +X, up: +Z}
  processing: {cutoff_hz: 6, max_gap_s: 0.1, filter_forces: true, contact_threshold_n: 20,
               segments: winter, points: 100}
  gas: {walk_discard_s: 180, rest_discard_s: 30, min_window_s: 60}
  muscle_states: {passive_moments: false, max_iter: 3000, tol: 1e-8, mu_init: 0.01}

Validation reads the trial's files (casadi-free, gaitstudy.lab.check): a missing file, marker or
plate, a gas file shorter than its discarded window, unreadable units: the message names the file,
the trial and the field.  Bad data found only while processing (NaN-filled markers, no complete
cycle) fails the job with that message.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal, Optional

from pydantic import Field, field_validator, model_validator

from . import Flag, Iterations, MuInit, Number, Positive, RuleError, Section, Tolerance, none_is_empty, register
from ...lab.planar_kinematics import LANDMARKS
from ...lab.trial_type import trial_type

HEIGHT_M = (0.5, 3.0)
MASS_KG = (10.0, 300.0)
MAX_SPEED_M_PER_S = 10.0
AXIS_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")


class AxesOptions(Section):
    """Which lab axis points forward (walking direction) and which up."""

    forward: Literal[AXIS_NAMES] = Field("+X", description="lab axis of the walking direction: +X, -X, +Y, ...")
    up: Literal[AXIS_NAMES] = Field("+Y", description="lab axis pointing up (OpenSim files: +Y; C3D labs often +Z)")

    @model_validator(mode="after")
    def _different(self):
        if self.forward[1] == self.up[1]:
            raise RuleError(("up",), f"must be another axis than forward ({self.forward})")
        return self


class TrialOptions(Section):
    """One trial: who, how fast, and its files (relative to data_folder)."""

    subject: str = Field(..., min_length=1, description="subject identifier")
    type: Optional[str] = Field(None, min_length=1, description="trial type label; default '<speed> m/s <incline> %'")
    height_m: Number = Field(..., ge=HEIGHT_M[0], le=HEIGHT_M[1], description="body height (m)")
    mass_kg: Number = Field(..., ge=MASS_KG[0], le=MASS_KG[1], description="body mass (kg)")
    speed_m_per_s: Number = Field(..., gt=0, le=MAX_SPEED_M_PER_S, description="walking speed (m/s), > 0")
    incline_pct: Number = Field(0.0, ge=-50, le=50, description="treadmill incline (%), a label")
    markers: Optional[str] = Field(None, description="marker file (.c3d or .trc)")
    forces: Optional[str] = Field(None, description="OpenSim GRF .mot; default the C3D's plates")
    kinematics: Optional[str] = Field(None, description="OpenSim inverse-kinematics .mot (instead of markers)")
    model: Optional[str] = Field(None, description="the .osim the inverse kinematics was made with")
    gas: Optional[str] = Field(None, description="gas exchange CSV of the walk (null: no measurement)")
    rest_gas: Optional[str] = Field(None, description="gas exchange CSV of the subject's resting trial")
    plates: dict[Literal["r", "l"], str] = Field(..., description="force plate of each foot: {r: name, l: name}")
    marker_names: dict[str, str] = Field(default_factory=dict,
                                         description="landmark_side (shoulder_r, hip_r, knee_r, ankle_r, heel_r, "
                                                     "toe_r, and _l) -> the lab's marker name")
    axes: AxesOptions = Field(default_factory=AxesOptions, description="lab axes")

    @field_validator("axes", mode="before")
    @classmethod
    def _empty(cls, value):
        return none_is_empty(value)

    @model_validator(mode="after")
    def _sources(self):
        if (self.markers is None) == (self.kinematics is None):
            raise RuleError(("markers",), "give markers (.c3d/.trc) or kinematics (an IK .mot), not both or neither")
        if self.kinematics is not None and self.model is None:
            raise RuleError(("model",), "an inverse-kinematics file needs the model (.osim) it was made with")
        if set(self.plates) != {"r", "l"}:
            raise RuleError(("plates",), "name the plate of each foot: {r: ..., l: ...}")
        if self.markers is not None:
            wanted = {f"{lm}_{s}" for s in ("r", "l") for lm in LANDMARKS}
            unknown = sorted(set(self.marker_names) - wanted)
            if unknown:
                raise RuleError(("marker_names", unknown[0]), f"not a landmark; use {', '.join(sorted(wanted))}")
            missing = sorted(wanted - set(self.marker_names))
            if missing:
                raise RuleError(("marker_names",), f"no lab marker named for {', '.join(missing)}")
        if (self.gas is None) != (self.rest_gas is None):
            raise RuleError(("rest_gas",) if self.rest_gas is None else ("gas",),
                            "the measured cost needs both gas (walk) and rest_gas (rest)")
        return self

    @property
    def label(self) -> str:
        """The trial type: ``type`` or '<speed> m/s <incline> %' (lab.trial_type)."""
        return trial_type(self.type, self.speed_m_per_s, self.incline_pct)


class ProcessingOptions(Section):
    """Filtering, gaps, events, segments and the points of the average cycle (lab/trial.py)."""

    cutoff_hz: Positive = Field(6.0, le=100, description="Butterworth cut-off (Hz), dual pass, 2nd order")
    max_gap_s: Number = Field(0.1, ge=0, le=2, description="longest marker gap filled after filtering (s)")
    filter_forces: Flag = Field(True, description="filter the plate forces with the kinematics' filter")
    contact_threshold_n: Positive = Field(20.0, le=1000, description="vertical force of a foot contact (N)")
    segments: Literal["winter", "gait2d"] = Field(
        "winter", description="winter: Winter's table with measured lengths; gait2d: the planar model's segments")
    points: Iterations = Field(100, ge=10, le=1000, description="points of the resampled cycle (eq 5.7: 100)")


class GasOptions(Section):
    """Indirect calorimetry windows (section 5.2.1)."""

    walk_discard_s: Number = Field(180.0, ge=0, le=3600, description="discarded start of each walk (s)")
    rest_discard_s: Number = Field(30.0, ge=0, le=3600, description="discarded start of the rest trial (s)")
    min_window_s: Positive = Field(60.0, le=3600, description="shortest averaged window left (s)")


class MuscleStateOptions(Section):
    """The muscle-state problem (eqs 5.7-5.10) and its IPOPT settings."""

    passive_moments: Flag = Field(False, description="add the model's passive joint moments to D F_SEE in eq 5.10")
    max_iter: Iterations = Field(3000, description="IPOPT max_iter")
    tol: Tolerance = Field(1e-8, description="IPOPT tol")
    mu_init: MuInit = Field(0.01, description="IPOPT mu_init (0.01: 250 instead of 396 iterations on the reference gait)")


@register
class LabTrialOptions(Section):
    """A lab trial (module docstring)."""

    data_folder: str = Field(..., min_length=1, description="folder of the trial files; relative to the study file")
    trial: TrialOptions
    processing: ProcessingOptions = Field(default_factory=ProcessingOptions)
    gas: GasOptions = Field(default_factory=GasOptions)
    muscle_states: MuscleStateOptions = Field(default_factory=MuscleStateOptions)

    @field_validator("processing", "gas", "muscle_states", mode="before")
    @classmethod
    def _empty(cls, value):
        return none_is_empty(value)

    def path(self, name: Optional[str]) -> Optional[Path]:
        """A trial file's path: relative ones under data_folder."""
        if name is None:
            return None
        path = Path(name)
        return path if path.is_absolute() else Path(self.data_folder) / path

    @model_validator(mode="after")
    def _data(self):
        from ...lab.check import TrialCheckError, check_trial  # reads the files (numpy, ezc3d; no casadi)
        try:
            check_trial(self)
        except TrialCheckError as exc:
            raise RuleError(("trial", *exc.option), str(exc)) from None
        return self
