"""The error every lab-data reader and processing step raises for bad input."""

from __future__ import annotations

from pathlib import Path
from typing import Optional


class LabDataError(ValueError):
    """Bad lab data: names the file, the field (marker, channel, column, option) and, where known,
    the line of the file and the trial.  The CLI reports it and exits 2; a job records it as its
    failure reason."""

    def __init__(self, file: str | Path | None, field: Optional[str], message: str, *,
                 line: Optional[int] = None, trial: Optional[str] = None):
        self.file = None if file is None else str(file)
        self.field = field
        self.line = line
        self.trial = trial
        self.reason = message
        where = []
        if self.file is not None:
            where.append(Path(self.file).name + (f" line {line}" if line is not None else ""))
        if trial is not None:
            where.append(f"trial {trial}")
        if field is not None:
            where.append(field)
        super().__init__(f"{', '.join(where)}: {message}" if where else message)

    def in_trial(self, trial: str, file: str | Path | None = None) -> "LabDataError":
        """This error with the trial and the file filled in where it names none."""
        return LabDataError(self.file or file, self.field, self.reason, line=self.line, trial=self.trial or trial)
