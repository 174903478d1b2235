"""What ``gaitstudy validate`` checks of a lab trial before anything runs (no CasADi): every named
file exists and reads; the named markers, plates and IK coordinates are in it; the plates cover the
kinematic samples; the gas-exchange files leave their averaging windows after the discarded starts.

:func:`check_trial` raises :class:`TrialCheckError`: the trial option at fault (the file's:
``markers``, ``forces``, ``kinematics``, ``model``, ``gas``, ``rest_gas``; or the entry naming what the
file lacks: ``marker_names.<landmark>``, ``plates.<side>``) and the LabDataError that names file,
field, line and trial.  Reading is the same code the task runs, so what passes here reads
there; processing (filtering, events, cycles) happens in the job.
"""

from __future__ import annotations

from pathlib import Path

from .c3d import read_c3d
from .calorimetry import measured_cost
from .errors import LabDataError
from .forceplates import plates_from_mot
from .gas import read_gas_exchange
from .planar_kinematics import IK_COORDINATES
from .sto import read_sto
from .trc import read_trc



class TrialCheckError(ValueError):
    """A lab trial's data refused: ``option`` the path of the trial option at fault, ``error`` why."""

    def __init__(self, option: tuple, error: LabDataError):
        super().__init__(str(error))
        self.option = option
        self.error = error


def _existing(options, option: str, label: str) -> Path | None:
    path = options.path(getattr(options.trial, option))
    if path is not None and not path.is_file():
        raise TrialCheckError((option,), LabDataError(path, option, "no such file", trial=label))
    return path


def check_trial(options) -> None:
    """Check the files of ``options`` (a LabTrialOptions; module docstring)."""
    trial, label = options.trial, f"{options.trial.subject} {options.trial.label}"
    paths = {name: _existing(options, name, label)
             for name in ("markers", "forces", "kinematics", "model", "gas", "rest_gas")}
    option: tuple = ("markers",)
    try:
        plates, span = None, None
        if paths["markers"] is not None:
            suffix = paths["markers"].suffix.lower()
            if suffix not in (".c3d", ".trc"):
                raise LabDataError(paths["markers"], "markers", "marker files are .c3d or .trc", trial=label)
            markers, plates = read_c3d(paths["markers"]) if suffix == ".c3d" else (read_trc(paths["markers"]), None)
            for landmark, name in trial.marker_names.items():
                option = ("marker_names", landmark)
                markers.marker(name, file=paths["markers"])
            option = ("markers",)
            span = (markers.time_s[0], markers.time_s[-1], markers.rate_hz)
        if paths["kinematics"] is not None:
            option = ("kinematics",)
            table = read_sto(paths["kinematics"])
            for side in ("r", "l"):
                for column in IK_COORDINATES.values():
                    if column.format(s=side) not in table.columns:
                        raise LabDataError(paths["kinematics"], column.format(s=side), "coordinate missing",
                                           trial=label)
            time = table["time"].to_numpy(dtype=float)
            span = (time[0], time[-1], (len(time) - 1) / (time[-1] - time[0]))
            option = ("model",)
            from ..model.osim.reader import OsimFileError, read_osim  # lxml only
            try:
                read_osim(paths["model"], forces=False)
            except OsimFileError as exc:
                raise LabDataError(paths["model"], "model", str(exc), trial=label) from None
        if paths["forces"] is not None:
            option = ("forces",)
            plates = plates_from_mot(read_sto(paths["forces"]), file=paths["forces"])
        source = paths["forces"] or paths["markers"]
        if plates is None:
            raise LabDataError(source, "forces", "the marker file has no force plates and no forces file is "
                                                 "named", trial=label)
        names = [p.name for p in plates.plates]
        for side, name in trial.plates.items():
            option = ("plates", side)
            if name not in names:
                raise LabDataError(source, f"plates.{side}", f"no force plate {name!r}; the file has "
                                                             f"{', '.join(names) or 'none'}", trial=label)
        option = ("forces",) if paths["forces"] is not None else ("markers",)
        start, stop, rate = span
        if plates.time_s[0] > start + 1.0 / rate or plates.time_s[-1] < stop - 1.0 / rate:
            raise LabDataError(source, "time", f"the plates ({plates.time_s[0]:g}-{plates.time_s[-1]:g} s) do not "
                                               f"cover the kinematics ({start:g}-{stop:g} s)", trial=label)
        if paths["gas"] is not None:
            option = ("gas",)
            walk = read_gas_exchange(paths["gas"], mass_kg=trial.mass_kg)
            option = ("rest_gas",)
            rest = read_gas_exchange(paths["rest_gas"], mass_kg=trial.mass_kg)
            option = ("gas",)
            measured_cost(walk, rest, trial.speed_m_per_s, trial=label, walk_discard_s=options.gas.walk_discard_s,
                          rest_discard_s=options.gas.rest_discard_s, min_window_s=options.gas.min_window_s)
    except LabDataError as exc:
        if option == ("gas",) and exc.trial == "rest":  # measured_cost names the resting trial 'rest'
            option = ("rest_gas",)
        raise TrialCheckError(option, exc.in_trial(label)) from None
