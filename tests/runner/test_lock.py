"""One run per results folder: a second run exits 2 naming the holder and touches nothing; a stale
lock of a dead run is taken over with a message; --dry-run takes no lock."""

from __future__ import annotations

import json
import socket
import subprocess

from processes import GAITSTUDY, SMALL, Run, assert_same_results, write_study


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([GAITSTUDY, *args], capture_output=True, text=True, timeout=300)


def test_a_second_run_on_the_same_folder_is_refused(tmp_path, reference):
    study = write_study(tmp_path)
    first = Run(study, tmp_path / "out")
    first.wait_until(lambda: (first.root / "study.json").is_file())  # holds the lock, cleaned up
    # a half-written job folder of the first run, which the second must not clean up
    other = first.root / "jobs" / ".partial-0123456789ab-cafe0000"
    other.mkdir(parents=True)
    second = cli("run", str(study), "--out", str(tmp_path / "out"))
    dry = cli("run", str(study), "--out", str(tmp_path / "out"), "--dry-run")
    # the refusal names the first run's PID, so it met the first run's lock; whether the first run is still
    # solving when both have returned depends on the machine's load (on a loaded one it had finished)
    assert second.returncode == 2, second.stdout + second.stderr
    assert f"is in use by another gaitstudy run: PID {first.pid} on host {socket.gethostname()}" in second.stderr
    assert "Traceback" not in second.stderr
    assert other.is_dir()
    assert dry.returncode == 0 and "dry run" in dry.stdout
    other.rmdir()
    assert first.wait() == 0, first.output()
    assert_same_results(first.root, reference)
    assert (first.root / "run.lock").read_text() == ""  # released


def test_a_stale_lock_is_taken_over(tmp_path):
    dead = subprocess.Popen(["true"])
    dead.wait()
    study = write_study(tmp_path, SMALL)
    root = tmp_path / "out" / "chain"
    root.mkdir(parents=True)
    holder = {"pid": dead.pid, "host": socket.gethostname(), "started_utc": "2026-01-01T00:00:00+00:00"}
    (root / "run.lock").write_text(json.dumps(holder))
    result = cli("run", str(study), "--out", str(tmp_path / "out"))
    assert result.returncode == 0, result.stdout + result.stderr
    message = f"run.lock: taking over the stale lock of PID {dead.pid} on host {socket.gethostname()}"
    assert message in result.stdout and message in (root / "log.txt").read_text()
    assert "12 solved" in result.stdout
