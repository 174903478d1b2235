"""SIGINT and SIGTERM stop a real run promptly: exit 130 / 143, no interrupted job stored (not even as
failed), no worker left, and a rerun resumes to the results of an uninterrupted run."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
from processes import Run, assert_same_results, signal_time, stored_jobs, wait_group_gone, write_study

EXIT_BOUND_S = 10  # hang guard for "stops within about a second"


def interrupted(tmp_path, jobs: int, signum: int, group: bool, when) -> tuple[Run, float]:
    run = Run(write_study(tmp_path), tmp_path / "out", "--jobs", str(jobs))
    run.wait_until(run.handling_signals)
    run.wait_until(lambda: when(run))
    finished = len(run.job_lines())
    seconds = signal_time(run, signum, group)
    assert run.process.returncode == 128 + signum, run.output()
    assert "interrupted by" in run.output() and "Traceback" not in run.output()
    assert seconds < EXIT_BOUND_S
    assert wait_group_gone(run) == [], "worker processes outlived the run"
    stored = stored_jobs(run.root)
    lines = run.job_lines()
    assert len(lines) >= finished and len(stored) == len(lines), "an interrupted job was stored"
    assert all(s["success"] for s in stored.values()), "an interrupted job was stored as failed"
    assert not [p for p in run.root.rglob("*") if "partial" in p.name]
    return run, seconds


def resume(run: Run, reference, jobs: int = 1) -> None:
    before = {j: (run.root / "jobs" / j / "summary.json").stat().st_mtime_ns for j in stored_jobs(run.root)}
    again = Run(run.out.parent / "study.yaml", run.out, "--jobs", str(jobs), tag="resume")
    assert again.wait() == 0, again.output()
    assert f"{len(before)} already done" in again.output()
    assert {j: (run.root / "jobs" / j / "summary.json").stat().st_mtime_ns for j in before} == before
    assert_same_results(run.root, reference)


def test_sigint_before_the_first_job_finishes(tmp_path, reference):
    """Ctrl-C in a terminal (SIGINT to the process group) while the first jobs solve, serial."""
    run, seconds = interrupted(tmp_path, 1, signal.SIGINT, group=True, when=lambda r: True)
    print(f"SIGINT --jobs 1, group: exit after {seconds:.2f} s")
    assert stored_jobs(run.root) == {}
    resume(run, reference)


def test_sigint_mid_study_with_two_workers(tmp_path, reference):
    run, seconds = interrupted(tmp_path, 2, signal.SIGINT, group=True, when=lambda r: len(r.job_lines()) >= 2)
    print(f"SIGINT --jobs 2, group: exit after {seconds:.2f} s")
    assert 2 <= len(stored_jobs(run.root)) < 6
    resume(run, reference, jobs=2)


def test_sigint_to_the_main_process_during_a_dependant(tmp_path, reference):
    """kill -INT PID (main process only), serial: both sweeps' first jobs are done, so the job that
    runs is a dependant; it is not stored, and on resume it starts from its guess."""
    run, seconds = interrupted(tmp_path, 1, signal.SIGINT, group=False, when=lambda r: len(r.job_lines()) >= 2)
    print(f"SIGINT --jobs 1, main only: exit after {seconds:.2f} s")
    stored = stored_jobs(run.root)
    assert sorted(s["condition"] for s in stored.values()) == ["none/0.1", "shared/0.1"]
    resume(run, reference)
    for summary in stored_jobs(run.root).values():
        assert summary["guess"]["job"] is None or summary["guess"]["used"]


def test_sigterm_to_the_main_process_with_two_workers(tmp_path, reference):
    """kill -TERM PID: the main process kills its workers (they get no signal themselves)."""
    run, seconds = interrupted(tmp_path, 2, signal.SIGTERM, group=False, when=lambda r: True)
    print(f"SIGTERM --jobs 2, main only: exit after {seconds:.2f} s")
    assert stored_jobs(run.root) == {}
    resume(run, reference, jobs=2)


@pytest.mark.parametrize("delay_s", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
def test_ctrl_c_while_workers_start_prints_no_traceback(tmp_path, delay_s):
    """A Ctrl-C (SIGINT to the group) while --jobs 2 starts its workers: before workers started with
    the signals blocked, a worker still importing died with a KeyboardInterrupt traceback (at 4 of
    these 6 delays)."""
    run = Run(write_study(tmp_path), tmp_path / "out", "--jobs", "2")
    run.wait_until(run.handling_signals)
    time.sleep(delay_s)
    os.killpg(run.pid, signal.SIGINT)
    assert run.wait(120) == 130
    assert "interrupted by SIGINT" in run.output() and "Traceback" not in run.output(), run.output()
    assert wait_group_gone(run) == [], "worker processes outlived the run"


WORKER = """
import os, signal
from gaitstudy import interrupt
interrupt.start_worker()
os.kill(os.getpid(), signal.SIGINT)          # between jobs (loky's loop): recorded, not raised
print("recorded", interrupt.received())
try:
    with interrupt.raising():                # the next job raises it at once
        print("job ran")
except interrupt.Interrupted as exc:
    print("next job:", exc)
"""


def test_a_worker_between_jobs_records_a_signal_and_its_next_job_raises_it():
    """A Ctrl-C that reaches a local worker outside a job (after one, in loky's loop: its gc.collect
    ran the handler, which raised there with a traceback in about 1 of 10 interrupted --jobs 2 runs)."""
    done = subprocess.run([sys.executable, "-c", WORKER], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    assert done.stdout.splitlines() == ["recorded 2", "next job: interrupted by SIGINT"]

