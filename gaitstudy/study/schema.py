"""The study file (YAML), validated by pydantic v2; unknown keys are rejected everywhere.

  name: able_bodied                 # folder name of the results: letters, digits, '_' and '-'
  description: ...
  output_folder: able/run1          # results folder under --out (default: the name); cannot escape it
  task: gait                        # one of TASKS (gait, gait3d, standing3d, reaching, ...)
  options: {...}                    # the task's options shared by all jobs (gait: model, problem,
                                    # solver, start, accept); checked by the task before anything runs
  subjects: {count: 10, seed: 1, mass_kg: {mean: 75, sd: 10}, bmi_kg_per_m2: {mean: 23, sd: 2.7},
             muscle_sd: 0.05}       # or  subjects: {explicit: [{height_m: 1.8, mass_kg: 75}]}
                                    # (tasks gait, required, and gait3d, optional: SUBJECT_TASKS)
  factors:                          # multiplied in order (full factorial) unless zipped
    - name: model
      levels:
        - {name: ABLE}
        - {name: TTA, options: {model: {prosthesis: {side: right}}}, guess: ABLE}
    - name: alignment
      within: {model: [TTA]}        # only crossed with these levels of an earlier factor
      levels:
        - {name: REF}
        - {name: FLE1, options: {model: {prosthesis: {alignment_flexion_deg: 5}}}, guess: REF}
    - name: weight_effort           # a sweep: one option path, values or a range
      path: problem.weights.effort
      range: {start: 1, stop: 100, num: 3, spacing: log}
      chain: true                   # each value warm-starts from the previous one
  zip: [[weight_effort, speed]]     # factors combined element-wise (equal lengths)
  reference: ABLE                   # reference condition of the post-hoc tests
  multistart: {count: 3}            # K random initial guesses per job; the best success is kept
  starts:                           # or named starts, each solved for every job; the best success is
    - {name: warm}                  # kept, every start's objective and outcomes are recorded
    - {name: winter, cold: true, options: {start: {guess: winter, speeds: []}}}
  replicates: 25                    # K jobs per subject x condition differing only in their seed, each
                                    # stored and reported (1 <= K <= MAX_REPLICATES = 1,000; default 1)
  retry: [{start: {guess: winter}}] # option changes tried in turn after a failed solve
  on_guess_failure: fallback        # fallback: start as if no guess was named; skip: record skipped
  analysis:                         # optional: how `gaitstudy report` tests the study
    outcomes: [peak_jcf_hip_r_bw, cost_of_transport_umberger_j_per_kg_m]  # the family of tests
    alpha: 0.05                     # family-wise level, 0 < alpha < 1
    correction: bonferroni          # bonferroni | holm: adjusted p-values over the family

``replicates: K`` (K > 1) puts ``replicate: 1..K`` into every job's spec, so the replicates of a cell
have different ids and seeds; a replicate's guess is the same replicate of the guess condition.  With
K = 1 the spec has no ``replicate`` key and the ids are those of a study without the field.

``starts`` (at most MAX_STARTS, not with ``multistart``): each entry's ``options`` are merged into
the job's options; ``cold: true`` ignores the guess job's trajectory (the job then starts as if it
had no guess job).  A start whose solve equals an earlier start's (the same solve options: for a job
without a guess job, a cold start is its warm one) is listed as skipped instead of solved again.
The list goes into every job's spec, so the job ids change with it; without it they are those of a
study without the field.  The report tests the family under every start (its robustness section).

``analysis.outcomes`` names outcome columns of summary.csv (identifiers, each once; checked against
the results by the report, which reads the copy in the results folder's study.yaml); without it the
report tests its documented primary set (gaitstudy.report.tables.PRIMARY_OUTCOMES).  The command
line's ``--outcome``/``--alpha``/``--correction`` override the block.

Level and sweep options are merged into ``options`` (mappings recursively, other values replaced).
Sweep levels are named by their value: integers and strings as written (characters other than
letters, digits and '_.+-' become '_', at most 40 kept), floats in the shortest %g form of at least
6 significant digits that reads back as the same float (10.0 -> '10', 1e-05 -> '1e-05', 1.0000001 ->
'1.0000001'), booleans 'True'/'False', lists and mappings 'value'; a range's values get the fewest
digits (at least 6) that tell them apart (linspace's 0.30000000000000004 stays '0.3').  A name that two values of one
sweep share gets the value's 1-based position: values [0.01, 0.01, 0.001] are '0.01@1', '0.01@2',
'0.001'.  ``within``, ``reference`` and ``guess`` may name such levels by number too (within:
{sigma: [0.1]}).  Two combinations with identical merged options and the same guess are refused
(the same jobs twice); a repeated value in a chained sweep is a continuation step and allowed.

Limits (checked before anything is expanded; each error names the file, field and line):
  subjects.count and subjects.explicit <= 10,000 subjects; drawn subjects within 10-300 kg and
  0.5-3 m, so mass_kg.mean within 10-300 kg and bmi_kg_per_m2.mean within 1.11-1200 kg/m^2 (the BMIs
  of such bodies), each sd >= 0 and at most the width of that range; subjects.seed 0 .. 2**32-1
  (numpy's SeedSequence takes no negative seed); a factor's values list or range.num <= MAX_VALUES =
  10,000 levels; replicates <= MAX_REPLICATES = 1,000; the job count (subjects x replicates x
  combinations, zip groups element-wise, ``within`` factors only where they apply), computed
  arithmetically, <= MAX_JOBS = 100,000; NaN and infinity are refused in every number; no control
  character in output_folder (names allow only the characters above).  Option values (also those of
  ranges and sweeps) are checked by the task's options model, gaitstudy.tasks.options.
The YAML file itself is limited by gaitstudy.study.loader (size, encoding, nesting, aliases, nodes,
duplicate keys).
"""

from __future__ import annotations

import re
from pathlib import Path, PurePosixPath
from typing import Any, Literal, Optional

import numpy as np
from pydantic import (BaseModel, ConfigDict, Field, PrivateAttr, ValidationInfo, field_validator,
                      model_validator)

from .loader import StudyError, line_of
from .subjects import HEIGHT_M, MASS_KG

#: The task names of gaitstudy.tasks.TASKS, spelt here so the schema (and the report) import no task
#: code; tests/study/test_schema.py checks that they agree.
TASKS = ("gait", "noisy_gait", "reaching", "pendulum_swingup", "muscle_pendulum", "standing3d", "lab_trial",
         "gait3d")
#: The tasks whose studies may have ``subjects`` (gait must: its body is the subject; gait3d may, and
#: without them its options' subject is the body).
SUBJECT_TASKS = ("gait", "gait3d")
#: Subject tasks whose model has other muscles than the planar subjects' 16: their subjects also carry
#: the subjects' seed and muscle_sd, from which the task draws its own factors (expand.subjects_of).
OWN_MUSCLE_TASKS = ("gait3d",)
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"
MAX_VALUES = 10_000
MAX_JOBS = 100_000
MAX_SUBJECTS = 10_000
MAX_REPLICATES = 1_000
MAX_STARTS = 20
#: The BMIs (kg/m^2) of the bodies a drawn subject may have (subjects.MASS_KG, subjects.HEIGHT_M).
BMI_KG_PER_M2 = (MASS_KG[0] / HEIGHT_M[1] ** 2, MASS_KG[1] / HEIGHT_M[0] ** 2)
#: summary.csv columns beside the factor columns (docs/results-format.md), so no factor may take them.
RESERVED_FACTOR_NAMES = ("job_id", "task", "subject", "condition", "status", "success", "iterations",
                         "wall_time_s", "objective", "replicate")
_UNSAFE = re.compile(r"[^A-Za-z0-9_.+-]")


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _as_name(value):
    """Numbers (and booleans) where a level name is expected become the name a sweep gives them."""
    return value if isinstance(value, str) or not isinstance(value, (int, float)) else value_name(value)


class MassDistribution(Strict):
    """Body mass ~ N(mean, sd) (kg): the mean within MASS_KG, the SD at most its width."""

    mean: float = Field(gt=MASS_KG[0], lt=MASS_KG[1])
    sd: float = Field(0.0, ge=0, le=MASS_KG[1] - MASS_KG[0])


class BmiDistribution(Strict):
    """BMI ~ N(mean, sd) (kg/m^2): the mean within BMI_KG_PER_M2, the SD at most its width."""

    mean: float = Field(gt=BMI_KG_PER_M2[0], lt=BMI_KG_PER_M2[1])
    sd: float = Field(0.0, ge=0, le=BMI_KG_PER_M2[1] - BMI_KG_PER_M2[0])


class ExplicitSubject(Strict):
    height_m: float = Field(gt=0.5, lt=2.5)
    mass_kg: float = Field(gt=10, lt=300)


class Subjects(Strict):
    """Virtual subjects drawn from distributions (chapter IV), or listed explicitly (then the muscle
    factors are 1 unless muscle_sd is given)."""

    count: Optional[int] = Field(None, ge=1, le=MAX_SUBJECTS, strict=True)
    seed: int = Field(0, ge=0, lt=2 ** 32, strict=True)
    mass_kg: MassDistribution = MassDistribution(mean=75.0, sd=10.0)
    bmi_kg_per_m2: BmiDistribution = BmiDistribution(mean=23.0, sd=2.7)
    muscle_sd: Optional[float] = Field(None, ge=0, lt=0.5)
    explicit: Optional[list[ExplicitSubject]] = Field(None, min_length=1, max_length=MAX_SUBJECTS)

    @model_validator(mode="after")
    def _count_or_explicit(self):
        if (self.count is None) == (self.explicit is None):
            raise ValueError("give either 'count' (drawn subjects) or 'explicit' (listed subjects)")
        return self

    @property
    def number(self) -> int:
        return self.count if self.explicit is None else len(self.explicit)


class Level(Strict):
    name: str = Field(pattern=NAME_PATTERN, max_length=80)
    options: dict[str, Any] = {}
    guess: Optional[str] = None

    @field_validator("guess", mode="before")
    @classmethod
    def _guess_name(cls, guess):
        return _as_name(guess)


class Range(Strict):
    start: float
    stop: float
    num: int = Field(ge=1, le=MAX_VALUES, strict=True)
    spacing: Literal["linear", "log"] = "linear"

    @model_validator(mode="after")
    def _positive_for_log(self):
        if self.spacing == "log" and (self.start <= 0 or self.stop <= 0):
            raise ValueError("a log range needs positive start and stop")
        with np.errstate(all="ignore"):
            if not np.all(np.isfinite(self._space())):
                raise ValueError("the range's values overflow to infinity or NaN")
        return self

    def _space(self):
        space = np.geomspace if self.spacing == "log" else np.linspace
        return space(self.start, self.stop, self.num)

    def values(self) -> list[float]:
        return [float(v) for v in self._space()]


class Factor(Strict):
    """Named levels with option changes, or a sweep of one option path over values or a range."""

    name: str = Field(pattern=NAME_PATTERN, max_length=80)
    levels: Optional[list[Level]] = Field(None, min_length=1, max_length=MAX_VALUES)
    path: Optional[str] = Field(None, pattern=r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")
    values: Optional[list[Any]] = Field(None, min_length=1, max_length=MAX_VALUES)
    range: Optional[Range] = None
    chain: bool = False
    within: dict[str, list[str]] = {}
    _levels: tuple = PrivateAttr(())
    _index: dict = PrivateAttr({})

    @field_validator("within", mode="before")
    @classmethod
    def _within_names(cls, within):
        if isinstance(within, dict):
            return {k: [_as_name(v) for v in levels] if isinstance(levels, list) else levels
                    for k, levels in within.items()}
        return within

    @model_validator(mode="after")
    def _one_form(self):
        sweep = self.values is not None or self.range is not None
        if self.levels is not None and (sweep or self.path is not None):
            raise ValueError("give either 'levels' or 'path' with 'values'/'range', not both")
        if self.levels is None:
            if self.path is None or sweep is False:
                raise ValueError("a factor needs 'levels', or 'path' with 'values' or 'range'")
            if self.values is not None and self.range is not None:
                raise ValueError("give 'values' or 'range', not both")
        self._levels = tuple(self.levels) if self.levels is not None else self._sweep_levels()
        self._index = {level.name: i for i, level in enumerate(self._levels)}
        if len(self._index) != len(self._levels):
            seen: set = set()
            twice = sorted({lv.name for lv in self._levels if lv.name in seen or seen.add(lv.name)})
            raise ValueError(f"level names must be unique, got {twice} more than once")
        for level in self.levels or ():
            if level.guess is not None and level.guess not in self._index:
                raise ValueError(f"level {level.name!r}: guess {level.guess!r} is not a level of this factor")
            if level.guess == level.name:
                raise ValueError(f"level {level.name!r} cannot warm-start from itself")
        return self

    def _sweep_levels(self) -> tuple:
        if self.values is not None:
            values, names = self.values, [value_name(v) for v in self.values]
        else:
            values = self.range.values()
            for digits in range(6, 18):  # as few digits as tell the range's values apart
                names = [f"{v:.{digits}g}" for v in values]
                if len(set(names)) == len(names):
                    break
        count: dict = {}
        for name in names:
            count[name] = count.get(name, 0) + 1
        names = [f"{name}@{i + 1}" if count[name] > 1 else name for i, name in enumerate(names)]
        keys = self.path.split(".")
        return tuple(Level.model_construct(name=name, options=_nested(keys, value),
                                           guess=names[i - 1] if self.chain and i else None)
                     for i, (name, value) in enumerate(zip(names, values)))

    def resolved_levels(self) -> tuple:
        """The levels; sweeps become levels named by their value, each guessing from the previous
        if chained (computed once, at validation)."""
        return self._levels

    def position(self, name: str) -> int:
        """Index of the level called ``name``."""
        return self._index[name]

    def level_loc(self, i: int) -> tuple:
        """Field path (below the factor) of level ``i``."""
        if self.levels is not None:
            return ("levels", i)
        return ("values", i) if self.values is not None else ("range",)

    def guess_loc(self, i: int) -> tuple:
        """Field path (below the factor) that names level ``i``'s guess."""
        return ("levels", i, "guess") if self.levels is not None else ("chain",)


class MultiStart(Strict):
    count: int = Field(0, ge=0, le=1000, strict=True)


class Start(Strict):
    """A named start of ``starts``: option changes merged into the job's options; ``cold``: ignore
    the guess job's trajectory."""

    name: str = Field(pattern=NAME_PATTERN, max_length=80)
    options: dict[str, Any] = {}
    cold: bool = False


class AnalysisPlan(Strict):
    """The statistics of ``gaitstudy report``: the family of tested outcomes, its level and correction."""

    outcomes: Optional[list[str]] = Field(None, min_length=1, max_length=1000)
    alpha: float = Field(0.05, gt=0, lt=1)
    correction: Literal["bonferroni", "holm"] = "bonferroni"

    @field_validator("outcomes")
    @classmethod
    def _identifiers(cls, outcomes):
        for name in outcomes or ():
            if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
                raise ValueError(f"outcome names are column names (letters, digits, '_'), got {name!r}")
        return outcomes


class Study(Strict):
    name: str = Field(pattern=NAME_PATTERN, max_length=80)
    description: str = ""
    output_folder: Optional[str] = None
    task: Literal[TASKS]
    options: dict[str, Any] = {}
    subjects: Optional[Subjects] = None
    factors: list[Factor] = []
    zip: list[list[str]] = []
    reference: Optional[str] = None
    multistart: MultiStart = MultiStart()
    starts: list[Start] = Field([], max_length=MAX_STARTS)
    replicates: int = Field(1, ge=1, le=MAX_REPLICATES, strict=True)
    retry: list[dict[str, Any]] = Field([], max_length=10)
    on_guess_failure: Literal["fallback", "skip"] = "fallback"
    analysis: Optional[AnalysisPlan] = None
    _source: str = PrivateAttr("<study>")
    _lines: dict = PrivateAttr({})
    _cache: dict = PrivateAttr({})

    @field_validator("reference", mode="before")
    @classmethod
    def _reference_name(cls, reference):
        return _as_name(reference)

    @field_validator("output_folder")
    @classmethod
    def _inside_output(cls, folder):
        if folder is None:
            return folder
        if any(ord(c) < 32 or ord(c) == 127 for c in folder):
            raise ValueError(f"must not contain control characters, got {folder!r}")
        path = PurePosixPath(folder)
        if path.is_absolute() or ".." in path.parts or not path.parts or "\\" in folder:
            raise ValueError(f"must be a relative path inside the output folder, got {folder!r}")
        return folder

    @model_validator(mode="after")
    def _remember_source(self, info: ValidationInfo):
        context = info.context or {}
        self._source = str(context.get("source", "<study>"))
        self._lines = context.get("lines", {})
        return self

    @property
    def folder(self) -> str:
        """Results folder relative to the output root: output_folder, or the study name."""
        return self.output_folder or self.name

    def error(self, loc: tuple, message: str) -> StudyError:
        """StudyError '<file>:<line>: <field.path>: <message>' for the field at ``loc``."""
        field = ".".join(str(p) for p in loc) or "(top level)"
        return StudyError(f"{self._source}:{self.line(loc)}: {field}: {message}")

    def line(self, loc: tuple) -> int:
        """Line of the field at ``loc`` in the study file (1 when not loaded from a file)."""
        return line_of(self._lines, loc)

    def after_load(self) -> None:
        """The checks across fields, each located: factor names, within, zip, the job count
        (arithmetic), subjects, guesses, reference and identical jobs (see expand.conditions)."""
        if self._cache.get("checked"):
            return
        self._check_factors()
        self._check_zip()
        self._check_analysis()
        self._check_starts()
        self.count_jobs()
        from .expand import conditions, subjects_of
        subjects_of(self)
        labels = {c.label for c in conditions(self)}
        if self.reference is not None and self.reference not in labels:
            shown = sorted(labels)[:20]
            raise self.error(("reference",), f"{self.reference!r} is not a condition of the study; conditions "
                                             f"are {shown}{' ...' if len(labels) > 20 else ''}")
        self._cache["checked"] = True

    def _check_factors(self) -> None:
        seen: dict = {}
        for i, factor in enumerate(self.factors):
            if factor.name in RESERVED_FACTOR_NAMES:
                raise self.error(("factors", i, "name"), f"factor name {factor.name!r} is reserved (a column "
                                                         f"of summary.csv: {', '.join(RESERVED_FACTOR_NAMES)})")
            if factor.name in seen:
                raise self.error(("factors", i, "name"), f"factor name {factor.name!r} is also the name of "
                                                         f"factors.{seen[factor.name]}")
            for other, levels in factor.within.items():
                if other not in seen:
                    raise self.error(("factors", i, "within", other),
                                     f"factor {factor.name!r}: 'within' names {other!r}, which is not an earlier factor")
                earlier = self.factors[seen[other]]
                for k, level in enumerate(levels):
                    if level not in earlier._index:
                        raise self.error(("factors", i, "within", other, k),
                                         f"factor {factor.name!r}: 'within' levels [{level!r}] are not levels of {other!r}")
            seen[factor.name] = i

    def _check_starts(self) -> None:
        seen: dict = {}
        for i, start in enumerate(self.starts):
            if start.name in seen:
                raise self.error(("starts", i, "name"), f"start name {start.name!r} is also starts.{seen[start.name]}")
            seen[start.name] = i
        if self.starts and self.multistart.count:
            raise self.error(("starts",), "give either 'starts' or 'multistart', not both")

    def _check_analysis(self) -> None:
        seen: dict = {}
        for i, name in enumerate(self.analysis.outcomes or () if self.analysis else ()):
            if name in seen:
                raise self.error(("analysis", "outcomes", i), f"outcome {name!r} is also analysis.outcomes.{seen[name]}")
            seen[name] = i

    def _check_zip(self) -> None:
        position = {f.name: i for i, f in enumerate(self.factors)}
        grouped: set = set()
        for g, group in enumerate(self.zip):
            if len(group) < 2:
                raise self.error(("zip", g), f"zip group {group} needs at least two factors")
            for k, name in enumerate(group):
                if name not in position:
                    raise self.error(("zip", g, k), f"zip names {name!r}, which is not a factor")
                if name in grouped:
                    raise self.error(("zip", g, k), f"factor {name!r} is in more than one zip group")
                if self.factors[position[name]].within:
                    raise self.error(("zip", g, k), f"factor {name!r} has 'within' and cannot be zipped")
                grouped.add(name)
                first = self.factors[position[group[0]]]
                factor = self.factors[position[name]]
                if len(factor._levels) != len(first._levels):
                    raise self.error(("zip", g, k), f"zipped factors {group} need the same number of levels "
                                                    f"({first.name}: {len(first._levels)}, {name}: {len(factor._levels)})")
        if self.task == "gait" and self.subjects is None:
            raise self.error(("task",), "a gait study needs 'subjects'")
        if self.task not in SUBJECT_TASKS and self.subjects is not None:
            raise self.error(("subjects",), f"task {self.task!r} has no subjects; remove 'subjects'")

    def groups(self) -> list[list[Factor]]:
        """Factors in expansion order, zipped ones together (a group per first appearance)."""
        by_name = {f.name: f for f in self.factors}
        zipped = {name: group for group in self.zip for name in group}
        groups, done = [], set()
        for factor in self.factors:
            if factor.name not in done:
                names = zipped.get(factor.name, [factor.name])
                done.update(names)
                groups.append([by_name[n] for n in names])
        return groups

    def count_jobs(self) -> int:
        """subjects x replicates x combinations, counted without expanding (combinations are tracked as
        counts per assignment of the factors a later ``within`` still refers to); StudyError over MAX_JOBS."""
        subjects = (self.subjects.number if self.subjects is not None else 1) * self.replicates
        if subjects > MAX_JOBS:
            raise self.error(("replicates",), f"the study has at least {subjects:,} jobs (subjects x "
                                              f"replicates), over the limit of {MAX_JOBS:,}")
        groups = self.groups()
        needed_after = []   # per group: factor names referenced by the within of later groups
        needed: set = set()
        for group in reversed(groups):
            needed_after.append(frozenset(needed))
            needed |= {other for f in group for other in f.within}
        needed_after.reverse()
        counts: dict = {(): 1}  # assignment (tuple of (factor, level) pairs) -> number of combinations
        for group, keep in zip(groups, needed_after):
            head = group[0]
            rows = len(head._levels)
            applies = {key: all(dict(key).get(o) in set(ls) for o, ls in head.within.items()) for key in counts}
            total = sum(n * rows if applies[key] else n for key, n in counts.items())
            if subjects * total > MAX_JOBS:
                where = ("factors", self.factors.index(head)) + head.level_loc(0)[:1]
                raise self.error(where, f"the study has at least {subjects * total:,} jobs (subjects x "
                                        f"replicates x combinations), over the limit of {MAX_JOBS:,}")
            grown: dict = {}
            kept = [f for f in group if f.name in keep]
            for key, n in counts.items():
                base = tuple((k, v) for k, v in key if k in keep)
                if not applies[key]:
                    new = base + tuple((f.name, None) for f in kept)
                    grown[new] = grown.get(new, 0) + n
                elif not kept:
                    grown[base] = grown.get(base, 0) + n * rows
                else:
                    for r in range(rows):
                        new = base + tuple((f.name, f._levels[r].name) for f in kept)
                        grown[new] = grown.get(new, 0) + n
            counts = grown
        return subjects * sum(counts.values())


def _nested(keys: list[str], value) -> dict:
    """['a', 'b'], v -> {'a': {'b': v}}."""
    out: Any = value
    for key in reversed(keys):
        out = {key: out}
    return out


def value_name(value) -> str:
    """The level name of a sweep value (before disambiguation): 10.0 -> '10', -5 -> '-5'."""
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        for digits in range(6, 18):
            text = f"{value:.{digits}g}"
            if float(text) == value:
                return text
    if isinstance(value, (int, str)):
        return _UNSAFE.sub("_", str(value))[:40] or "_"
    return "value"
