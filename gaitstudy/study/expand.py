"""Expand a validated Study into immutable job specs, ordered so every job comes after its guess.

A job is one subject in one combination of factor levels (full factorial, zip groups element-wise,
``within`` factors crossed only with the named levels of an earlier factor).  Its spec is plain JSON:

  {task, subject (None or {index, mass_kg, height_m, muscle_factors}, and for a task of
   schema.OWN_MUSCLE_TASKS also the subjects' seed and muscle_sd, from which the task draws its own
   model's factors: subjects.pair_factors), condition, factors,
   options (base options merged with every level's options), multistart, retry, on_guess_failure,
   guess (id of the warm-start job or None), seed}, and replicate (1..K) when ``replicates`` K > 1

seed = first 8 hex digits of SHA-256 of the spec without it; id = first 12 hex digits of SHA-256 of
the canonical JSON of the whole spec.  A job's guess is decided by the innermost factor whose level
names one (the same job with that factor at the named level); its id is part of the spec, so a
changed guess job changes its dependants too.  The replicate index is part of the spec, so replicates
differ in id and seed; replicate r warm-starts from replicate r of its guess condition.  Jobs come per
subject, then per replicate, in condition order.

Expansion is linear in the number of jobs: every level list is resolved once (at validation), each
combination's guess is found by index, and options and presets are merged once per combination.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from . import presets
from .merge import merge
from .schema import OWN_MUSCLE_TASKS, Study
from .subjects import SubjectError, listed_subject, virtual_subject


@dataclass(frozen=True)
class Job:
    id: str
    spec: dict

    @property
    def guess(self) -> Optional[str]:
        return self.spec["guess"]

    @property
    def condition(self) -> str:
        return self.spec["condition"]

    @property
    def subject(self) -> Optional[int]:
        subject = self.spec["subject"]
        return None if subject is None else subject["index"]

    @property
    def replicate(self) -> Optional[int]:
        """Replicate index 1..K of a study with ``replicates`` K > 1, else None."""
        return self.spec.get("replicate")


@dataclass(frozen=True)
class Condition:
    """One combination of levels: label, factor -> level name (None where a ``within`` factor does
    not apply), the merged options (presets not yet resolved) and the index of its guess."""

    label: str
    factors: dict
    options: dict
    guess: Optional[int]


def canonical_json(data) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)


def digest(data) -> str:
    return hashlib.sha256(canonical_json(data).encode()).hexdigest()


def subjects_of(study: Study) -> list[Optional[dict]]:
    """Subject dicts of the study ([None] for tasks without subjects), drawn once."""
    if "subjects" in study._cache:
        return study._cache["subjects"]
    spec = study.subjects
    if spec is None:
        study._cache["subjects"] = [None]
        return [None]
    try:
        if spec.explicit is not None:
            sd = spec.muscle_sd or 0.0
            drawn = [listed_subject(i, spec.seed, s.height_m, s.mass_kg, sd) for i, s in enumerate(spec.explicit)]
        else:
            sd = 0.05 if spec.muscle_sd is None else spec.muscle_sd
            drawn = [virtual_subject(i, spec.seed, (spec.mass_kg.mean, spec.mass_kg.sd),
                                     (spec.bmi_kg_per_m2.mean, spec.bmi_kg_per_m2.sd), sd)
                     for i in range(spec.count)]
    except SubjectError as exc:
        raise study.error(("subjects", exc.field), str(exc)) from None
    stream = {"seed": spec.seed, "muscle_sd": sd} if study.task in OWN_MUSCLE_TASKS else {}
    subjects = [{"index": s.index, "mass_kg": s.mass_kg, "height_m": s.height_m,
                 "muscle_factors": {k: list(v) for k, v in s.muscle_factors.items()}, **stream} for s in drawn]
    study._cache["subjects"] = subjects
    return subjects


def _combinations(study: Study) -> list[tuple]:
    """Every combination as a tuple of level indices in factor order (None where a ``within`` factor
    does not apply)."""
    position = {f.name: i for i, f in enumerate(study.factors)}
    combos: list[list] = [[None] * len(study.factors)]
    for group in study.groups():
        head = group[0]
        columns = [position[f.name] for f in group]
        grown = []
        for combo in combos:
            if _applies(study, head, combo):
                for row in range(len(head.resolved_levels())):
                    new = list(combo)
                    for column in columns:
                        new[column] = row
                    grown.append(new)
            else:
                grown.append(combo)
        combos = grown
    return [tuple(c) for c in combos]


def _applies(study: Study, factor, combo) -> bool:
    """Whether ``factor`` takes part in ``combo`` (its ``within`` levels are chosen)."""
    for other, levels in factor.within.items():
        i = next(k for k, f in enumerate(study.factors) if f.name == other)
        if combo[i] is None or study.factors[i].resolved_levels()[combo[i]].name not in levels:
            return False
    return True


def condition_label(study: Study, combo: tuple) -> str:
    names = [f.resolved_levels()[k].name for f, k in zip(study.factors, combo) if k is not None]
    return "/".join(names) if names else "default"


def _guess_combo(study: Study, combo: tuple, zipped: dict) -> Optional[tuple[tuple, int, int]]:
    """(combination that warm-starts ``combo``, factor index, level index) for the innermost factor
    naming a guess, normalised so factors that no longer apply are None; None without a guess."""
    for fi in range(len(study.factors) - 1, -1, -1):
        factor, level = study.factors[fi], combo[fi]
        if level is None or factor.resolved_levels()[level].guess is None:
            continue
        row = factor.position(factor.resolved_levels()[level].guess)
        target = list(combo)
        for column in zipped.get(fi, (fi,)):  # zipped factors move together
            target[column] = row
        for oi, other in enumerate(study.factors):
            if other.within and not _applies(study, other, target):
                target[oi] = None
            elif other.within and target[oi] is None:
                target[oi] = 0
        return tuple(target), fi, level
    return None


def conditions(study: Study) -> list[Condition]:
    """The study's combinations, every guess before its dependants (computed once per study)."""
    if "conditions" in study._cache:
        return study._cache["conditions"]
    position = {f.name: i for i, f in enumerate(study.factors)}
    zipped = {position[n]: tuple(position[m] for m in group) for group in study.zip for n in group}
    combos = _combinations(study)
    index = {c: i for i, c in enumerate(combos)}
    labels = [condition_label(study, c) for c in combos]
    guess_of: dict[int, Optional[int]] = {}
    blame: dict[int, tuple] = {}
    for i, combo in enumerate(combos):
        found = _guess_combo(study, combo, zipped)
        if found is None:
            guess_of[i] = None
            continue
        target, fi, level = found
        blame[i] = ("factors", fi) + study.factors[fi].guess_loc(level)
        if target not in index:
            raise study.error(blame[i], f"condition {labels[i]!r}: its guess condition "
                                        f"{condition_label(study, target)!r} is not part of the study")
        guess_of[i] = index[target]
    order = _topological(study, guess_of, labels, blame)

    merged, seen = [], {}
    for i, combo in enumerate(combos):
        options = dict(study.options)
        for factor, k in zip(study.factors, combo):
            if k is not None:
                options = merge(options, factor.resolved_levels()[k].options)
        key = canonical_json([options, guess_of[i]])  # a chained repeat differs by its guess
        if key in seen:
            _identical(study, combos[seen[key]], combo, labels[seen[key]], labels[i])
        seen[key] = i
        merged.append(options)
    result = [Condition(labels[i], {f.name: None if k is None else f.resolved_levels()[k].name
                                    for f, k in zip(study.factors, combos[i])},
                        merged[i], guess_of[i]) for i in range(len(combos))]
    renumber = {old: new for new, old in enumerate(order)}
    result = [Condition(c.label, c.factors, c.options, None if c.guess is None else renumber[c.guess])
              for c in (result[i] for i in order)]
    study._cache["conditions"] = result
    return result


def _identical(study: Study, first: tuple, second: tuple, label1: str, label2: str) -> None:
    """Refuse two combinations with the same options and guess, at the level that tells them apart."""
    fi = next(k for k in range(len(first)) if first[k] != second[k])
    factor = study.factors[fi]
    loc = ("factors", fi) + (factor.level_loc(second[fi]) if second[fi] is not None else ())
    other = ("factors", fi) + (factor.level_loc(first[fi]) if first[fi] is not None else ())
    raise study.error(loc, f"conditions {label1!r} and {label2!r} are identical jobs (the same options; "
                           f"the first from line {study.line(other)}); remove one or make them differ")


def _topological(study: Study, guess_of: dict[int, Optional[int]], labels: list[str],
                 blame: dict[int, tuple]) -> list[int]:
    """Combination indices with every guess before its dependants; a cycle is bad input."""
    order: list[int] = []
    done: set = set()
    for start in sorted(guess_of):
        path: list[int] = []
        on_path: set = set()
        i = start
        while i is not None and i not in done:
            if i in on_path:
                cycle = " -> ".join(labels[j] for j in path[path.index(i):] + [i])
                raise study.error(blame[i], f"guess dependencies form a cycle: {cycle}")
            path.append(i)
            on_path.add(i)
            i = guess_of[i]
        done.update(path)
        order += reversed(path)
    return order


def _resolve_presets(study: Study, condition: Condition, study_dir: Path) -> dict:
    """The condition's options with presets resolved; a bad preset is located at the last level (in
    factor order) that sets it, else at the study's options."""
    try:
        return presets.resolve(condition.options, study_dir, f"condition {condition.label}: options")
    except presets.PresetError as exc:
        loc: tuple = ("options", exc.section, "preset")
        for fi, factor in enumerate(study.factors):
            name = condition.factors[factor.name]
            if name is not None:
                k = factor.position(name)
                if "preset" in (factor.resolved_levels()[k].options.get(exc.section) or {}):
                    loc = ("factors", fi) + factor.level_loc(k) + (("options", exc.section, "preset")
                                                                   if factor.levels is not None else ())
        message = str(exc).split(".preset: ", 1)[-1]
        raise study.error(loc, f"{message} (condition {condition.label})") from None


def _resolve_data_folder(options: dict, study_dir: Path) -> dict:
    """A relative ``data_folder`` option (the lab_trial task's) made absolute against the study file's
    folder, so the job reads the same files from wherever it runs."""
    folder = options.get("data_folder")
    if isinstance(folder, str) and not Path(folder).is_absolute():
        return {**options, "data_folder": str((study_dir / folder).resolve())}
    return options


def expand(study: Study, study_dir: Path = Path(".")) -> list[Job]:
    """All jobs in an order where each job's guess comes first (presets resolved from study_dir, a
    relative data_folder made absolute against it)."""
    study.after_load()
    resolved = [_resolve_data_folder(_resolve_presets(study, c, study_dir), study_dir)
                for c in conditions(study)]
    jobs: list[Job] = []
    replicates = range(1, study.replicates + 1) if study.replicates > 1 else (None,)
    for subject in subjects_of(study):
        for replicate in replicates:
            ids: list[str] = []
            for condition, options in zip(conditions(study), resolved):
                spec: dict[str, Any] = {
                    "task": study.task, "subject": subject, "condition": condition.label,
                    "factors": condition.factors, "options": options, "multistart": study.multistart.count,
                    "retry": list(study.retry), "on_guess_failure": study.on_guess_failure,
                    "guess": ids[condition.guess] if condition.guess is not None else None,
                }
                if replicate is not None:
                    spec["replicate"] = replicate
                if study.starts:
                    spec["starts"] = [start.model_dump() for start in study.starts]
                spec["seed"] = int(digest(spec)[:8], 16)
                ids.append(digest(spec)[:12])
                jobs.append(Job(ids[-1], spec))
    return jobs
