"""Run one job in the current process (a worker): multi-start and retries, never an exception.

  multistart K > 0:  K solves from random guesses (seeds seed + k); the successful one with the lowest
                     objective is kept.
  starts:            one solve per named start (its options merged in; a cold one without the guess
                     job's trajectory); one whose solve equals an earlier start's is skipped (listed
                     in ``skipped_starts``); the successful one with the lowest objective is kept, and
                     ``start_spread`` records max - min of the objective and of each outcome over the
                     successful starts.
  otherwise:         one solve from the guess job's trajectory (if any) or the task's own start.
  retry:             when no attempt succeeded, each change in turn is merged into the options and
                     solved again, until one succeeds.  A retry whose solve options equal those of
                     the start or of an earlier retry (``Task.solve_options``: a start change, say, for
                     a job warm-started from its guess job) is not solved again but listed as skipped.
Every attempt is recorded, with its outcomes.  An exception inside a task becomes a failed result
whose status names it; a signal (gaitstudy.interrupt) is not a failure: the job raises Interrupted and
leaves no result.
The trajectory travels back as bytes, so workers need no shared file system (dask clusters).
"""

from __future__ import annotations

import math
import platform
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Optional

from .. import __version__, interrupt
from ..study.merge import merge
from ..tasks import JobResult, TaskError, task_module


def versions() -> dict:
    import casadi
    import numpy
    return {"gaitstudy": __version__, "casadi": casadi.__version__, "numpy": numpy.__version__,
            "python": sys.version.split()[0], "platform": platform.platform()}


def _attempt(spec: dict, options: dict, seed: int, guess: Optional[Path], random_start: bool) -> JobResult:
    module = task_module(spec["task"])
    kwargs = {"subject": spec["subject"]} if spec["subject"] is not None else {}
    if random_start:
        kwargs["random_start"] = True
    start = time.perf_counter()
    try:
        result = module.solve(options, seed, guess, **kwargs)
    except TaskError as exc:
        result = _failed(f"invalid options: {exc}", start)
    except Exception as exc:  # a crash inside the solver is a failed result, not a failed study
        last = traceback.format_exception_only(type(exc), exc)[-1].strip()
        result = _failed(f"error: {last}", start)
    interrupt.check()  # a solve a signal aborted (or its consequences) is no attempt
    return result


def _failed(status: str, start: float) -> JobResult:
    return JobResult(status=status, success=False, iterations=0,
                     wall_time_s=time.perf_counter() - start, objective=math.nan)


def _record(label: str, result: JobResult) -> dict:
    return {"label": label, "status": result.status, "success": result.success,
            "objective": result.objective, "iterations": result.iterations,
            "wall_time_s": result.wall_time_s, "outcomes": result.outcomes, "detail": result.attempts}


def _start_plan(spec: dict, guess_path: Optional[Path]) -> tuple[list, list]:
    """(attempts to solve, skipped starts) of a job with ``starts``; see the module docstring."""
    task, plan, skipped, solved = task_module(spec["task"]), [], [], {}
    for start in spec["starts"]:
        options = merge(spec["options"], start["options"])
        guess = None if start["cold"] else guess_path
        key = (guess is not None, task.solve_options(options, guess is not None))
        same = next((name for name, k in solved.items() if k == key), None)
        if same is not None:
            skipped.append({"label": start["name"], "same_as": same})
            continue
        solved[start["name"]] = key
        plan.append((start["name"], options, spec["seed"], guess, False))
    return plan, skipped


def start_spread(attempts: list[tuple[str, JobResult]]) -> dict:
    """max - min of the objective and of each numeric outcome over the successful attempts."""
    ok = [r for _, r in attempts if r.success]
    values: dict = {"objective": [r.objective for r in ok]}
    for r in ok:
        for name, value in r.outcomes.items():
            if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
                values.setdefault(name, []).append(value)
    return {name: max(v) - min(v) for name, v in values.items() if len(v) == len(ok) and v}


def run_job(spec: dict, guess: Optional[bytes]) -> tuple[dict, Optional[bytes]]:
    """Solve the job ``spec`` (warm-started from the trajectory bytes ``guess``); returns its summary
    (without id and guess bookkeeping, which the caller adds) and its trajectory file as bytes."""
    started = time.perf_counter()
    options, seed = spec["options"], spec["seed"]
    with tempfile.TemporaryDirectory(prefix="gaitstudy-job-") as tmp:
        guess_path = None
        if guess is not None:
            guess_path = Path(tmp) / "guess.npz"
            guess_path.write_bytes(guess)
        skipped_starts = []
        if spec["multistart"] > 0:
            plan = [(f"random start {k}", options, (seed + k) % 2**32, None, True)
                    for k in range(spec["multistart"])]
        elif spec.get("starts"):
            plan, skipped_starts = _start_plan(spec, guess_path)
        else:
            plan = [("start", options, seed, guess_path, False)]
        results = [(label, _attempt(spec, opts, s, g, r)) for label, opts, s, g, r in plan]
        task, from_guess = task_module(spec["task"]), guess is not None
        solved = {} if spec["multistart"] > 0 or spec.get("starts") else \
            {"start": task.solve_options(options, from_guess)}
        starts = len(results)
        skipped = []
        for k, change in enumerate(spec["retry"]):
            if any(r.success for _, r in results):
                break
            label, retry_options = f"retry {k + 1}", merge(options, change)
            solve_options = task.solve_options(retry_options, from_guess)
            same = next((earlier for earlier, o in solved.items() if o == solve_options), None)
            if same is not None:
                skipped.append({"label": label, "same_as": same})
                continue
            solved[label] = solve_options
            results.append((label, _attempt(spec, retry_options, seed, guess_path, False)))
        succeeded = [i for i, (_, r) in enumerate(results) if r.success]
        chosen = min(succeeded, key=lambda i: results[i][1].objective) if succeeded else len(results) - 1
        best = results[chosen][1]
        trajectory = None
        if best.save is not None:
            path = Path(tmp) / "trajectory.npz"
            best.save(path)
            trajectory = path.read_bytes()
    summary = {
        "task": spec["task"], "condition": spec["condition"],
        "subject": None if spec["subject"] is None else spec["subject"]["index"],
        "status": best.status, "success": best.success,
        "iterations": sum(r.iterations for _, r in results),
        "wall_time_s": time.perf_counter() - started, "objective": best.objective,
        "terms": best.terms, "weights": best.weights, "outcomes": best.outcomes, "solver": best.solver,
        "attempts": [_record(label, r) for label, r in results], "chosen_attempt": chosen,
        "skipped_retries": skipped,
        **({"skipped_starts": skipped_starts, "start_spread": start_spread(results[:starts])}
           if spec.get("starts") else {}),
        "versions": versions(),
    }
    return summary, trajectory
