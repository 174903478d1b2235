"""The kinds of job a study can run, by the name used in a study file's ``task`` field: each task's
options model (casadi-free, :mod:`gaitstudy.tasks.options`) and its solve function, imported on first
use with the signature of base.py."""

from __future__ import annotations

from dataclasses import dataclass
from importlib import import_module
from typing import Any, Optional

from pydantic import BaseModel

from .base import JobResult, TaskError
from .options import parse
from .options.gait import GaitOptions
from .options.gait3d import Gait3DOptions
from .options.lab_trial import LabTrialOptions
from .options.noisy_gait import NoisyGaitOptions
from .options.pendulum import MuscleOptions, SwingupOptions
from .options.reaching import ReachingOptions
from .options.standing3d import Standing3DOptions


@dataclass(frozen=True)
class Task:
    """A task: ``options`` its options model; ``module``/``function`` name its solve function;
    ``subjects``: whether a job carries a virtual subject; ``unused_with_guess``: the top-level option
    sections a solve from a guess job's trajectory does not read."""

    name: str
    options: type[BaseModel]
    module: str
    function: str
    subjects: bool = False
    unused_with_guess: tuple[str, ...] = ()

    def solve_options(self, options: dict, from_guess: bool) -> dict:
        """The part of ``options`` a solve reads (without ``unused_with_guess`` when ``from_guess``):
        two attempts with equal solve options are the same solve."""
        return {k: v for k, v in options.items() if not (from_guess and k in self.unused_with_guess)}

    def validate(self, options: Any, subject: Optional[dict] = None) -> BaseModel:
        """The parsed options; OptionsError (a TaskError) names the field, TaskError a subject the task
        does not take."""
        if subject is not None and not self.subjects:
            raise TaskError(f"subject: the {self.name} task takes no virtual subject")
        return parse(self.options, options)

    @property
    def solve(self):
        """``solve(options, seed, guess, subject=None, random_start=False) -> JobResult`` (imports the
        task's solver, and with it CasADi)."""
        return getattr(import_module(f"{__name__}.{self.module}"), self.function)


TASKS = {task.name: task for task in (
    Task("gait", GaitOptions, "gait", "solve", subjects=True, unused_with_guess=("start",)),
    Task("noisy_gait", NoisyGaitOptions, "noisy_gait", "solve", subjects=True, unused_with_guess=("start",)),
    Task("reaching", ReachingOptions, "reaching", "solve"),
    Task("pendulum_swingup", SwingupOptions, "pendulum", "solve_swingup"),
    Task("muscle_pendulum", MuscleOptions, "pendulum", "solve_muscle_pendulum"),
    Task("standing3d", Standing3DOptions, "standing3d", "solve"),
    Task("lab_trial", LabTrialOptions, "lab_trial", "solve"),
    Task("gait3d", Gait3DOptions, "gait3d", "solve", subjects=True, unused_with_guess=("start",)),
)}


def task_module(name: str) -> Task:
    """The task called ``name`` (its ``solve`` and ``validate``)."""
    if name not in TASKS:
        raise TaskError(f"task {name!r} is not available; choose from {sorted(TASKS)}")
    return TASKS[name]


__all__ = ["JobResult", "TASKS", "Task", "TaskError", "task_module"]
