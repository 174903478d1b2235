"""``gaitstudy bench runner``: parallel efficiency and per-job overhead of the study runner.

Three studies, each run with 1 and 2 workers from an empty folder (every job solved):
  smoke           studies/smoke.yaml: 4 jobs in two chains ABLE -> TTA whose lengths differ
  independent     4 ABLE jobs of near-identical subjects (1.78-1.81 m), no guess dependencies
  independent_12  the same with 12 subjects (1.78-1.89 m)

  efficiency(n)    = T_1 / (n T_n)      T_n: wall time of ``gaitstudy run --jobs n`` in a fresh process,
                                       the median of REPEATS runs (their range beside it)
  bound(n)         = T_1 / (n max(T_1 / n, critical path))   the best any schedule can do; the
                   critical path is the longest guess chain of job times in the serial run
  overhead per job = (T_1 - sum of job times) / jobs     (serial run: start-up and imports,
                   expansion, guess transfer, result writing)
Builds are shared through the disk store (gaitstudy.ocp.nlp_store), so the second worker loads what
the first built.  Each timed run starts with an empty store; the C libraries of the point blocks
(compiled once per machine, ocp.point_blocks) are compiled by an untimed run of each study first.

  physical bound   = t_alone / t_together: one solve (the independent study's first job) in one
                   process alone, against two identical solves started at once in two processes
                   (median of REPEATS); two IPOPT processes on two cores slow each other (shared
                   caches and memory bandwidth), so no schedule beats this efficiency.
  start-up bound   = T_1 / (n (F + (T_1 - F) / n)) for the independent study: F is the part of a run
                   that workers cannot share, the parent's start-up and planning (``gaitstudy run
                   --dry-run``) plus a worker's start (process, imports of the gait task, its first
                   NLP from the store), measured in a fresh process (median of REPEATS).
  job-size bound   = T_1 / (n (F + M)) for each independent study: M is the shortest finish of the
                   serial run's job times split over the n workers (every split tried), the best a
                   schedule that knew the job times in advance could do after the start-up.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from importlib import resources
from pathlib import Path

from ..runner.plan import load_plan

INDEPENDENT = """\
name: {name}
task: gait
options:
  solver: {{preset: coarse}}
  problem: {{nodes: 24, weights: {{tracking: 1.0, effort: 10.0}}}}
  start: {{guess: winter, speeds: []}}
subjects:
  explicit: [{subjects}]
"""


def independent_study(folder: Path, count: int) -> Path:
    """The independent study (module docstring) of ``count`` subjects, 1.78 m + 1 cm each, written
    into ``folder``."""
    name = "independent" if count == 4 else f"independent_{count}"
    subjects = ", ".join(f"{{height_m: {1.78 + 0.01 * k:.2f}, mass_kg: 75}}" for k in range(count))
    path = folder / f"{name}.yaml"
    path.write_text(INDEPENDENT.format(name=name, subjects=subjects))
    return path


def least_makespan(times: list[float]) -> float:
    """The shortest finish (s) of jobs of ``times`` split over two workers, every split tried."""
    total, best = sum(times), sum(times)
    for mask in range(2 ** (len(times) - 1)):  # the last job stays on the first worker
        first = sum(t for k, t in enumerate(times[:-1]) if mask >> k & 1) + times[-1]
        best = min(best, max(first, total - first))
    return best


REPEATS = 3
ONE_SOLVE = """\
import time
from gaitstudy.model import Gait2D, default_parameters
from gaitstudy.ocp.nlp_store import built_nlp
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.solve import solve_gait
model = Gait2D(default_parameters(1.78, 75.0))
problem = GaitProblem(nodes=24, solver=SolverSettings(tol=1e-3, constraint_tol=1e-3, max_iter=1500))
built_nlp(model, problem)
start = time.perf_counter()
solve_gait(model, problem, guess="winter")
print(time.perf_counter() - start)
"""


WORKER_START = """\
import time
from gaitstudy.runner.backends import LocalBackend
def setup():
    from gaitstudy.model import Gait2D, default_parameters
    from gaitstudy.ocp.nlp_store import built_nlp
    from gaitstudy.ocp.problem import GaitProblem, SolverSettings
    built_nlp(Gait2D(default_parameters(1.78, 75.0)),
              GaitProblem(nodes=24, solver=SolverSettings(tol=1e-3, constraint_tol=1e-3, max_iter=1500)))
start = time.perf_counter()
LocalBackend(2).submit(setup).result()
print(time.perf_counter() - start)
"""


def smoke_study() -> Path:
    """studies/smoke.yaml of the source tree."""
    path = Path(str(resources.files("gaitstudy"))).parent / "studies" / "smoke.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: the runner benchmark needs the source tree")
    return path


def _environment(cache: str) -> dict:
    """One BLAS thread, the cache ``cache`` and the disk store of built NLPs on (module docstring)."""
    return {**os.environ, "GAITSTUDY_CACHE": cache, "GAITSTUDY_NLP_STORE": "1", "OMP_NUM_THREADS": "1",
            "OPENBLAS_NUM_THREADS": "1"}


def _solve_times(copies: int, cache: str) -> list[float]:
    """Solve times (s) of ``copies`` identical solves started at once in separate processes."""
    procs = [subprocess.Popen([sys.executable, "-c", ONE_SOLVE], stdout=subprocess.PIPE, text=True,
                              env=_environment(cache)) for _ in range(copies)]
    return [float(p.communicate()[0].split()[-1]) for p in procs]


def physical_bound() -> dict:
    """t_alone / t_together (module docstring), medians over REPEATS alternating runs."""
    alone, together = [], []
    with tempfile.TemporaryDirectory(prefix="gaitstudy-bench-cache-") as cache:
        _solve_times(1, cache)  # builds and stores the NLP once
        for _ in range(REPEATS):
            alone += _solve_times(1, cache)
            together += _solve_times(2, cache)
    a, t = statistics.median(alone), statistics.median(together)
    return {"study": "physical bound (2 identical solves at once)", "workers": 2, "solve alone s": a,
            "solve together s": t, "bound": a / t}


def startup_bound(study: Path, serial_wall_s: float, cache: Path) -> dict:
    """The start-up bound of ``study`` (module docstring), its NLP already in the store at ``cache``;
    also F, the start-up that workers cannot share (s)."""
    env = _environment(str(cache))
    parent, worker = [], []
    with tempfile.TemporaryDirectory(prefix="gaitstudy-bench-") as out:
        for _ in range(REPEATS):
            start = time.perf_counter()
            subprocess.run([sys.executable, "-c", "from gaitstudy.cli import app; app()", "run", str(study),
                            "--out", out, "--dry-run"], check=True, capture_output=True, env=env)
            parent.append(time.perf_counter() - start)
            worker.append(float(subprocess.run([sys.executable, "-c", WORKER_START], check=True, env=env,
                                               capture_output=True, text=True).stdout.split()[-1]))
    fixed = statistics.median(parent) + statistics.median(worker)
    return {"study": "start-up bound (independent)", "workers": 2, "parent start s": statistics.median(parent),
            "worker start s": statistics.median(worker), "start-up s": fixed,
            "bound": serial_wall_s / (2 * (fixed + (serial_wall_s - fixed) / 2))}


def _timed_run(study: Path, workers: int, cache: Path) -> tuple[dict, list[float]]:
    """``gaitstudy run`` in a fresh process (no NLP built yet: an empty store in ``cache``; workers
    started by the run): its row and its job times (s)."""
    shutil.rmtree(cache / "nlp", ignore_errors=True)
    with tempfile.TemporaryDirectory(prefix="gaitstudy-bench-") as out:
        command = [sys.executable, "-c", "from gaitstudy.cli import app; app()", "run", str(study),
                   "--out", out, "--jobs", str(workers)]
        start = time.perf_counter()
        subprocess.run(command, check=False, capture_output=True, env=_environment(str(cache)))
        wall = time.perf_counter() - start
        plan = load_plan(study, out)
        summaries = [json.loads((plan.root / "jobs" / j.id / "summary.json").read_text()) for j in plan.jobs]
    times = {j.id: s["wall_time_s"] for j, s in zip(plan.jobs, summaries)}
    path: dict = {}
    for job in plan.jobs:  # guess jobs come first
        path[job.id] = times[job.id] + (path[job.guess] if job.guess else 0.0)
    return {"study": plan.study.name, "workers": workers, "jobs": len(plan.jobs),
            "solved": sum(s["success"] for s in summaries), "wall s": wall,
            "sum of job times s": sum(times.values()), "critical path s": max(path.values())}, list(times.values())


def _median_run(runs: list[tuple[dict, list[float]]]) -> tuple[dict, list[float]]:
    """The run of median wall time among ``runs`` (row, job times), its row with the range of walls."""
    ordered = sorted(runs, key=lambda run: run[0]["wall s"])
    row, times = ordered[len(ordered) // 2]
    row["wall s range"] = f"{ordered[0][0]['wall s']:.2f}-{ordered[-1][0]['wall s']:.2f}"
    return row, times


def _study_rows(study: Path, cache: Path) -> tuple[list[dict], list[float]]:
    """The serial and the 2-worker row of ``study`` (the median of REPEATS alternating runs: single runs
    scatter by 10-20 % here), and that serial run's job times (s)."""
    _timed_run(study, 2, cache)  # compiles the point blocks into ``cache``
    runs: dict[int, list] = {1: [], 2: []}
    for _ in range(REPEATS):
        for workers in runs:
            runs[workers].append(_timed_run(study, workers, cache))
    (serial, times), (parallel, _) = _median_run(runs[1]), _median_run(runs[2])
    rows = [serial, parallel]
    for row in rows:
        row["efficiency"] = serial["wall s"] / (row["workers"] * row["wall s"])
        best = max(serial["wall s"] / row["workers"], serial["critical path s"])
        row["bound"] = serial["wall s"] / (row["workers"] * best)
    serial["overhead per job s"] = (serial["wall s"] - serial["sum of job times s"]) / serial["jobs"]
    return rows, times


def run() -> list[dict]:
    with tempfile.TemporaryDirectory(prefix="gaitstudy-bench-") as folder:
        cache = Path(folder) / "cache"
        rows = _study_rows(smoke_study(), cache)[0]
        studies = [independent_study(Path(folder), count) for count in (4, 12)]
        runs = [_study_rows(study, cache) for study in studies]
        startup = startup_bound(studies[0], runs[0][0][0]["wall s"], cache)
        for (serial, parallel), times in runs:
            parallel["job-size bound"] = serial["wall s"] / (2 * (startup["start-up s"] + least_makespan(times)))
            rows += [serial, parallel]
        return rows + [startup, physical_bound()]
