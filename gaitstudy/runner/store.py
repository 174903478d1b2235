"""The result folder of a study (layout in docs/results-format.md), written so that nothing is half-done.

A job folder is assembled under ``jobs/.partial-<id>-<random>/`` and renamed to ``jobs/<id>/`` only when
spec.json, summary.json, the trajectory and, last, checksums.json (SHA-256 of each) are on disk.  A
folder is trusted only when its checksums and its spec match (:meth:`ResultStore.verify`); anything
else is reported and solved again.  Single files (study.json, summary.csv) are written to
``<name>.<random>.partial`` and renamed.  Leftovers of a killed run (partial folders and files) are
removed by :meth:`ResultStore.remove_partials`, which the runner calls only while it holds the lock.
"""

from __future__ import annotations

import json
import os
import shutil
import uuid
from pathlib import Path
from typing import Optional

from .. import checksums

PARTIAL_PREFIX = ".partial-"
PARTIAL_SUFFIX = ".partial"
TRAJECTORY = "trajectory.npz"
REQUIRED = ("spec.json", "summary.json")
SUMMARY_KEYS = ("status", "success", "iterations", "wall_time_s", "objective", "terms", "weights", "outcomes")


class DamagedResult(RuntimeError):
    """A stored file that no longer matches its checksum; the message names it."""


def write_atomic(path: Path, data: bytes | str) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder; an interruption
    (Ctrl-C, SIGTERM) during the write removes the temporary file and leaves ``path`` as it was."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f"{path.name}.{uuid.uuid4().hex[:8]}{PARTIAL_SUFFIX}")
    try:
        with open(partial, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(partial, path)
    except BaseException:
        partial.unlink(missing_ok=True)
        raise


def dump_json(data) -> str:
    return json.dumps(data, indent=2, sort_keys=True, allow_nan=True) + "\n"


class ResultStore:
    """``root`` is the study's folder (``<out>/<study folder>``)."""

    def __init__(self, root: Path):
        self.root = Path(root)
        self.jobs = self.root / "jobs"

    def job_dir(self, job_id: str) -> Path:
        return self.jobs / job_id

    def verify(self, job_id: str, spec: dict) -> tuple[Optional[dict], Optional[str]]:
        """(summary, None) for a trustworthy result of ``spec``; (None, '<file>: <reason>') for a
        damaged or unverifiable folder; (None, None) when the job has no folder."""
        folder = self.job_dir(job_id)
        if not folder.exists():
            return None, None
        problem = checksums.problem(folder, REQUIRED)
        if problem is not None:
            return None, problem
        try:
            stored_spec = json.loads((folder / "spec.json").read_text())
            summary = json.loads((folder / "summary.json").read_text())
        except (OSError, ValueError) as exc:
            return None, f"spec.json or summary.json unreadable ({exc})"
        if stored_spec != json.loads(dump_json(spec)):
            return None, "spec.json: does not match the job's spec"
        if not isinstance(summary, dict) or any(k not in summary for k in SUMMARY_KEYS):
            return None, f"summary.json: expected an object with {list(SUMMARY_KEYS)}"
        return summary, None

    def identity(self, job_id: str) -> str:
        """The content hash of a verified job folder (see checksums.identity)."""
        return checksums.identity(self.job_dir(job_id))

    def trajectory_bytes(self, job_id: str) -> bytes:
        """The job's trajectory file, checked against its checksum (DamagedResult otherwise)."""
        folder = self.job_dir(job_id)
        path = folder / TRAJECTORY
        try:
            expected = checksums.listed(folder).get(TRAJECTORY)
            data = path.read_bytes()
        except (OSError, ValueError) as exc:
            raise DamagedResult(f"{path}: cannot read the guess trajectory ({exc})") from None
        if expected is None or checksums.digest(data) != expected:
            raise DamagedResult(f"{path}: the guess trajectory does not match {checksums.CHECKSUMS}")
        return data

    def remove_partials(self) -> list[Path]:
        """Delete what a killed run left half-written (partial job folders, ``*.partial`` files
        anywhere in the study folder); returns the removed paths."""
        removed = []
        if self.jobs.is_dir():
            removed += [p for p in self.jobs.iterdir() if p.name.startswith(PARTIAL_PREFIX)]
        removed += [p for p in self.root.rglob(f"*{PARTIAL_SUFFIX}")
                    if p.is_file() and not any(q in removed for q in p.parents)]
        for path in removed:
            if path.is_dir():
                shutil.rmtree(path, ignore_errors=True)
            else:
                path.unlink(missing_ok=True)
        return removed

    def write_job(self, job_id: str, spec: dict, summary: dict, trajectory: Optional[bytes]) -> Path:
        """Store one finished job (replacing an older result of the same id, e.g. a re-run failure)."""
        self.jobs.mkdir(parents=True, exist_ok=True)
        partial = self.jobs / f"{PARTIAL_PREFIX}{job_id}-{uuid.uuid4().hex[:8]}"
        partial.mkdir()
        files = {"spec.json": dump_json(spec).encode(), "summary.json": dump_json(summary).encode()}
        if trajectory is not None:
            files[TRAJECTORY] = trajectory
        for name, data in files.items():
            (partial / name).write_bytes(data)
        (partial / checksums.CHECKSUMS).write_text(checksums.manifest(files))
        final = self.job_dir(job_id)
        if final.exists():
            stale = self.jobs / f"{PARTIAL_PREFIX}{job_id}-old-{uuid.uuid4().hex[:8]}"
            os.replace(final, stale)
            os.replace(partial, final)
            shutil.rmtree(stale, ignore_errors=True)
        else:
            os.replace(partial, final)
        return final

    def append_log(self, line: str) -> None:
        self.root.mkdir(parents=True, exist_ok=True)
        with open(self.root / "log.txt", "a") as fh:
            fh.write(line.rstrip("\n") + "\n")
