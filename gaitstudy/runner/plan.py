"""Read a study file into a checked plan: every job expanded and its options (and each retry variant)
accepted by its task's options model, before anything is written or solved.  All problems are
StudyError (exit code 2).  Nothing here imports CasADi.

An option error reads ``<file>:<line>: options.<field.path>: <message> (condition <label>)``; the line
is where the bad value came from: the last level (in factor order) whose options set that field or a
part of its path (a sweep: the line of its value, or of its range), else the study's top-level
``options``; a retry variant points into ``retry[k]``; a value from a preset file names that file and
line too.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from ..study.expand import Job, canonical_json, expand
from ..study.loader import StudyError, line_of, load_yaml_model, yaml_line_map
from ..study.merge import merge
from ..study.presets import preset_file
from ..study.schema import Study
from ..tasks import Task, TaskError, task_module
from ..tasks.options import OptionsError, dotted


@dataclass(frozen=True)
class Plan:
    study: Study
    source: Path
    text: str
    jobs: list[Job]
    root: Path          # the study's result folder

    @property
    def conditions(self) -> list[str]:
        return list(dict.fromkeys(job.condition for job in self.jobs))


def load_plan(path: str | Path, out: str | Path = "results") -> Plan:
    path = Path(path)
    study = load_yaml_model(path, Study)
    jobs = expand(study, path.parent)
    check_options(path, study, task_module(study.task), jobs)
    return Plan(study, path, path.read_text(), jobs, Path(out) / study.folder)


def check_options(path: Path, study: Study, task: Task, jobs: list[Job]) -> None:
    """Validate each distinct options mapping once (every job's, then every retry variant); StudyError
    naming the line the first bad value came from."""
    checked: set = set()
    variants = [(job, None, job.spec["options"]) for job in jobs]
    variants += [(job, ("retry", k), merge(job.spec["options"], change)) for k, change in enumerate(study.retry)
                 for job in jobs]
    variants += [(job, ("starts", k, "options"), merge(job.spec["options"], start.options))
                 for k, start in enumerate(study.starts) for job in jobs]
    for job, variant, options in variants:
        key = canonical_json(options)
        if key in checked:
            continue
        try:
            task.validate(options, job.spec["subject"])
        except OptionsError as exc:
            raise StudyError("\n".join(_located(path, study, job, variant, loc, msg)
                                       for loc, msg in exc.issues)) from None
        except TaskError as exc:  # a subject the task does not take
            raise StudyError(f"{path}:{line_of(yaml_line_map(path), ('subjects',))}: {exc}") from None
        checked.add(key)


def _located(path: Path, study: Study, job: Job, variant: Optional[tuple], loc: tuple, message: str) -> str:
    """The message located at the line that set the bad value; ``variant``: the path of the retry
    (('retry', k)) or start (('starts', k, 'options')) whose change was merged in, or None."""
    lines = yaml_line_map(path)
    if variant is not None:
        where = f"condition {job.condition}, with {variant[0]}[{variant[1]}]"
        return f"{path}:{line_of(lines, variant + loc)}: {dotted(loc)}: {message} ({where})"
    where = f"condition {job.condition}"
    origin = _origin(study, job, loc)
    if origin is None and loc and (preset := _preset(path, study, job, loc)) is not None:
        origin, source = preset
        return f"{path}:{line_of(lines, origin)}: {dotted(loc)}: {message} (from preset {source}; {where})"
    return f"{path}:{line_of(lines, origin or ('options',) + loc)}: {dotted(loc)}: {message} ({where})"


def _present(options: Any, loc: tuple) -> tuple:
    """The longest prefix of ``loc`` that ``options`` spells out."""
    for n, key in enumerate(loc):
        if not isinstance(options, dict) or key not in options:
            return loc[:n]
        options = options[key]
    return loc


def _sets(options: Any, loc: tuple) -> bool:
    """Whether ``options`` merged over others decides the value at ``loc``: it holds ``loc`` itself, or
    a value that is not a mapping on the way (which replaces what lies below)."""
    present = _present(options, loc)
    if present == loc:
        return True
    value = options
    for key in present:
        value = value[key]
    return bool(present) and not isinstance(value, dict)


def _origin(study: Study, job: Job, loc: tuple) -> Optional[tuple]:
    """YAML path of what set ``loc`` in ``job`` (its deepest part in the file gives the line): the last
    level (factor order) whose options do, else the top-level options; None if neither does."""
    found = None
    for fi, factor in enumerate(study.factors):
        name = job.spec["factors"].get(factor.name)
        if name is None:
            continue
        j, level = next((j, lv) for j, lv in enumerate(factor.resolved_levels()) if lv.name == name)
        if _sets(level.options, loc):
            if factor.levels is not None:
                found = ("factors", fi, "levels", j, "options") + loc
            else:
                found = ("factors", fi) + (("values", j) if factor.values is not None else ("range",))
    if found is None and _sets(study.options, loc):
        found = ("options",) + loc
    return found


def _preset(path: Path, study: Study, job: Job, loc: tuple) -> Optional[tuple[tuple, str]]:
    """(YAML path of the ``preset`` key that chose it, 'file:line' in the preset file) when the value
    at ``loc`` came from the preset of section loc[0]; None otherwise."""
    raw = study.options
    for factor in study.factors:
        name = job.spec["factors"].get(factor.name)
        if name is not None:
            raw = merge(raw, next(lv for lv in factor.resolved_levels() if lv.name == name).options)
    section = raw.get(loc[0])
    if not isinstance(section, dict) or not isinstance(section.get("preset"), str):
        return None
    file = preset_file(loc[0], section["preset"], path.parent)
    origin = _origin(study, job, (loc[0], "preset"))
    return origin, f"{file}:{line_of(yaml_line_map(file), loc[1:])}"
