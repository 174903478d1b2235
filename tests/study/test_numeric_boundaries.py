"""Boundary values of every number a study file holds: each int or float field of the study schema and of
every task's options model (found by walking the pydantic models, so a new field is swept too) is set to
-1, 0, the smallest positive floats, a huge value and 2**63 in a small study file, and ``gaitstudy
validate`` (in process) either accepts it and prints the job table or exits 2 naming the file, the field
and its line: never a traceback, never exit 1.  A negative subject seed is also run through the real
command line (``validate`` and ``run`` in child processes).
"""

from __future__ import annotations

import copy
import re
from importlib import resources
import subprocess
import sys
import types
from pathlib import Path
from typing import Annotated, Literal, Union, get_args, get_origin

import pytest
import yaml
from pydantic import BaseModel
from typer.testing import CliRunner

from gaitstudy.cli import app
from gaitstudy.study.schema import Study
from gaitstudy.tasks import TASKS

VALUES = (-1, 0, 5e-324, 1e-300, 1e300, 2 ** 63)
#: A key and a valid entry of each options mapping keyed by free names (a new one must be added here).
KEYS = {("problem", "bounds"): ("q_trunk", [-1.0, 1.0])}
#: Options a task cannot do without (lab_trial: a trial of the bundled lab example), under the swept value.
EXAMPLE = Path(str(resources.files("gaitstudy") / "data" / "lab_example"))
REQUIRED = {"lab_trial": {
    "data_folder": str(EXAMPLE),
    "trial": {"subject": "S03", "height_m": 1.8, "mass_kg": 75.0, "speed_m_per_s": 1.3, "markers": "S03/normal.c3d",
              "gas": "S03/normal_gas.csv", "rest_gas": "S03/rest_gas.csv", "plates": {"r": "plate1", "l": "plate2"},
              "axes": {"forward": "+X", "up": "+Z"},
              "marker_names": {f"{lm}_{s}": f"{s.upper()}.{name}" for s in "rl" for lm, name in (
                  ("shoulder", "Shoulder"), ("hip", "Trochanter"), ("knee", "Knee"), ("ankle", "Ankle"),
                  ("heel", "Heel"), ("toe", "MT5"))}}}}
NAME = {"name": "boundary"}
#: Valid study files that hold every numeric field of the schema (a field is set in the first holding its parent).
BASES = (
    {**NAME, "task": "gait", "subjects": {"count": 2, "seed": 0, "mass_kg": {"mean": 75.0, "sd": 10.0},
                                          "bmi_kg_per_m2": {"mean": 23.0, "sd": 2.7}, "muscle_sd": 0.05},
     "factors": [{"name": "limit", "path": "accept.max_objective", "range": {"start": 1.5, "stop": 7.5, "num": 2}}],
     "multistart": {"count": 1}, "replicates": 1, "analysis": {"alpha": 0.05}},
    {**NAME, "task": "gait", "subjects": {"explicit": [{"height_m": 1.8, "mass_kg": 75.0}]}},
)
MISSING = object()


def numeric_leaves(model: type[BaseModel], prefix: tuple = ()) -> list[tuple]:
    """Field paths of every int or float under ``model``: sections and Optional sections recursed, a
    list or variadic tuple by its element 0, a fixed tuple by each position, a mapping of numbers by its
    first Literal key (or the key in KEYS)."""
    return [leaf for name, field in model.model_fields.items()
            for leaf in _leaves(field.annotation, prefix + (name,))]


def _leaves(annotation, path: tuple) -> list[tuple]:
    while get_origin(annotation) is Annotated:
        annotation = get_args(annotation)[0]
    origin, args = get_origin(annotation), get_args(annotation)
    if annotation in (int, float):
        return [path]
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return numeric_leaves(annotation, path)
    if origin in (Union, types.UnionType):
        return [leaf for arg in args for leaf in _leaves(arg, path)]
    if origin in (list, tuple):
        if origin is tuple and args and args[-1] is not Ellipsis:
            return [leaf for i, arg in enumerate(args) for leaf in _leaves(arg, path + (i,))]
        return _leaves(args[0], path + (0,))
    if origin is dict and (inner := _leaves(args[1], ())):
        key = get_args(args[0])[0] if get_origin(args[0]) is Literal else KEYS[path][0]
        return [path + (key,) + leaf for leaf in inner]
    return []


def _get(doc, path: tuple):
    for key in path:
        try:
            doc = doc[key]
        except (KeyError, IndexError, TypeError):
            return MISSING
    return doc


def _set(doc, path: tuple, value, defaults) -> None:
    """Set ``path`` in ``doc`` to ``value``; a missing list (a tuple field) is copied from ``defaults``, so
    its other positions keep their defaults; other missing containers are created empty; the position
    just past a list's end (element 0 of an empty default) appends."""
    for i, key in enumerate(path[:-1]):
        known = _get(defaults, (key,))
        if isinstance(doc, dict) and doc.get(key) is None:
            doc[key] = copy.deepcopy(known) if isinstance(known, list) else [] if isinstance(path[i + 1], int) else {}
        doc, defaults = doc[key], known
    if isinstance(doc, list) and path[-1] == len(doc):
        doc.append(value)
    else:
        doc[path[-1]] = value


def _required(task: str) -> dict:
    """A copy of the options ``task`` cannot do without (REQUIRED), the base every swept value goes into."""
    return copy.deepcopy(REQUIRED.get(task, {}))


def _defaults(task: str) -> dict:
    """The task's default options (as JSON data; REQUIRED ones as given) with the KEYS entries added."""
    data = TASKS[task].options.model_validate(_required(task)).model_dump(mode="json")
    for path, (key, sample) in KEYS.items():
        if isinstance(_get(data, path), dict):
            _get(data, path)[key] = sample
    return data


def _base_for(leaf: tuple):
    return next((base for base in BASES if isinstance(_get(base, leaf[:-1]), (dict, list))), None)


def _option_study(task: str, options: dict) -> dict:
    return {**NAME, "task": task, **({"subjects": {"count": 1}} if task == "gait" else {}), "options": options}


def write_study(folder: Path, doc: dict) -> tuple[Path, dict]:
    """``doc`` written with one top-level key per line; (path, key -> line)."""
    lines = [yaml.safe_dump({k: v}, default_flow_style=True, width=1 << 20).strip()[1:-1] for k, v in doc.items()]
    path = folder / "study.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path, {k: i + 1 for i, k in enumerate(doc)}


def validate(path: Path):
    return CliRunner().invoke(app, ["validate", str(path), "--out", str(path.parent / "out")])


def check(result, path: Path, line: int, leaf: tuple) -> None:
    """Exit 0 with the job table, or exit 2 with '<file>:<line>: <field>:' where the field is the leaf
    or a section holding it (not a top-level section alone)."""
    where = f"{'.'.join(map(str, leaf))}: {result.output[-800:]}"
    assert result.exit_code in (0, 2) and "Traceback" not in result.output, where
    assert result.exception is None or isinstance(result.exception, SystemExit), where
    assert not (path.parent / "out").exists(), where
    if result.exit_code == 0:
        assert "valid;" in result.output and re.search(r"^[0-9a-f]{12} ", result.output, re.M), where
        return
    wanted = [str(p) for p in leaf]
    located = [(int(n), field.split(".")) for n, field in re.findall(rf"{re.escape(str(path))}:(\d+): (\S+?):",
                                                                     result.output)]
    assert any(n == line and field == wanted[:len(field)] and len(field) >= min(2, len(wanted))
               for n, field in located), where


STUDY_CASES = numeric_leaves(Study)
OPTION_CASES = [(task, leaf) for task in TASKS for leaf in numeric_leaves(TASKS[task].options)]


def test_the_sweep_finds_the_numeric_fields():
    assert {("subjects", "seed"), ("subjects", "count"), ("subjects", "mass_kg", "sd"), ("replicates",),
            ("factors", 0, "range", "start"), ("subjects", "explicit", 0, "height_m"), ("analysis", "alpha"),
            ("multistart", "count")} <= set(STUDY_CASES)
    assert {("gait", ("problem", "weights", "tracking")), ("gait", ("problem", "bounds", "q_trunk", 1)),
            ("gait", ("solver", "max_iter")), ("gait", ("model", "prosthesis", "alignment_flexion_deg")),
            ("gait", ("start", "speeds", 0)), ("gait", ("start", "coarse_nodes")),
            ("gait", ("accept", "max_objective")),
            ("gait", ("model", "passive", "hip_range_deg", 0)), ("noisy_gait", ("noise", "seed")),
            ("reaching", ("epsilon", 0)), ("muscle_pendulum", ("weight",))} <= set(OPTION_CASES)
    assert len(OPTION_CASES) > 100
    assert all(_base_for(leaf) is not None for leaf in STUDY_CASES)


def test_the_sweep_files_are_valid_with_valid_values(tmp_path):
    """So a refusal in the sweep is the swept value's: the bases, and each option at its default."""
    for base in BASES:
        assert validate(write_study(tmp_path, base)[0]).exit_code == 0, base
    checked = 0
    for task, leaf in OPTION_CASES:
        value = _get(_defaults(task), leaf)
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            options = _required(task)
            _set(options, leaf, value, _defaults(task))
            result = validate(write_study(tmp_path, _option_study(task, options))[0])
            assert result.exit_code == 0, (task, leaf, result.output)
            checked += 1
    assert checked > 0.8 * len(OPTION_CASES)


@pytest.mark.parametrize("leaf", STUDY_CASES, ids=lambda leaf: ".".join(map(str, leaf)))
def test_study_field_at_its_boundaries(leaf, tmp_path):
    for value in VALUES:
        doc = copy.deepcopy(_base_for(leaf))
        _set(doc, leaf, value, {})
        path, lines = write_study(tmp_path, doc)
        check(validate(path), path, lines[leaf[0]], leaf)


@pytest.mark.parametrize("task, leaf", OPTION_CASES, ids=lambda c: c if isinstance(c, str) else ".".join(map(str, c)))
def test_option_at_its_boundaries(task, leaf, tmp_path):
    defaults = _defaults(task)
    for value in VALUES:
        options = _required(task)
        _set(options, leaf, value, defaults)
        path, lines = write_study(tmp_path, _option_study(task, options))
        check(validate(path), path, lines["options"], ("options",) + leaf)


NEGATIVE_SEED = "name: boundary\ntask: gait\nsubjects: {count: 2, seed: -1}\n"


def test_a_negative_subject_seed_names_the_field_and_line(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(NEGATIVE_SEED)
    result = validate(path)
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert f"{path}:3: subjects.seed: Input should be greater than or equal to 0" in result.output


@pytest.mark.parametrize("seed, code", [(0, 0), (2 ** 32 - 1, 0), (2 ** 32, 2), (-(2 ** 63), 2)])
def test_subject_seeds_are_those_numpy_takes(seed, code, tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(NEGATIVE_SEED.replace("seed: -1", f"seed: {seed}"))
    result = validate(path)
    assert result.exit_code == code, result.output
    assert code == 0 or f"{path}:3: subjects.seed: Input should be" in result.output


@pytest.mark.parametrize("change, field", [("seed: true", "subjects.seed"), ('seed: "7"', "subjects.seed"),
                                           ("count: 2.0", "subjects.count"), ("count: true", "subjects.count")])
def test_integer_fields_take_integers_only(change, field, tmp_path):
    """Booleans, strings and floats are not converted into a seed or a count (as in the task options)."""
    path = tmp_path / "study.yaml"
    path.write_text(NEGATIVE_SEED.replace("count: 2, seed: -1", change))
    result = validate(path)
    assert result.exit_code == 2 and f"{path}:3: {field}: Input should be a valid integer" in result.output


@pytest.mark.parametrize("text", [".nan", ".NaN", ".inf", "-.inf", "1e400", "-1.0e+400"])
def test_the_loader_refuses_nan_and_infinity(text, tmp_path):
    path = tmp_path / "study.yaml"
    for line, field in (("subjects: {count: 2, mass_kg: {mean: 75, sd: X}}", "subjects.mass_kg.sd"),
                        ("options: {problem: {speed_m_per_s: X}}\nsubjects: {count: 1}",
                         "options.problem.speed_m_per_s")):
        path.write_text("name: boundary\ntask: gait\n" + line.replace("X", text) + "\n")
        result = validate(path)
        assert result.exit_code == 2, result.output
        assert f"{path}:3: {field}: {text!r}: NaN and infinity are not allowed" in result.output


def test_a_negative_subject_seed_through_the_command_line(tmp_path):
    """``gaitstudy validate`` and ``gaitstudy run`` (child processes, at once) exit 2 naming file, field and
    line, and write nothing."""
    path = tmp_path / "study.yaml"
    path.write_text(NEGATIVE_SEED)
    out = tmp_path / "out"
    children = [subprocess.Popen([sys.executable, "-m", "gaitstudy", command, str(path), "--out", str(out)],
                                 stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                for command in ("validate", "run")]
    for child in children:
        _, stderr = child.communicate(timeout=60)
        assert child.returncode == 2, stderr
        assert f"{path}:3: subjects.seed: Input should be greater than or equal to 0" in stderr
        assert "Traceback" not in stderr
    assert not out.exists()
