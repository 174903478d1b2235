"""Study files: a corpus of bad files gives errors naming file, field path and line; expansion is
deterministic and follows the factor rules."""

import subprocess
import sys

import pytest

from gaitstudy.runner.plan import load_plan
from gaitstudy.study.expand import expand
from gaitstudy.study.schema import Study
from study_files import error_of, write

GOOD = """\
name: t
task: gait
options:
  problem: {nodes: 24, weights: {tracking: 1, effort: 10}}
subjects: {count: 3, seed: 7}
factors:
  - name: model
    levels:
      - name: ABLE
      - name: TTA
        options: {model: {prosthesis: {side: right}}}
        guess: ABLE
  - name: alignment
    within: {model: [TTA]}
    levels:
      - name: REF
      - name: FLE1
        options: {model: {prosthesis: {alignment_flexion_deg: 5}}}
        guess: REF
      - name: EXT2
        options: {model: {prosthesis: {alignment_flexion_deg: -10}}}
        guess: REF
reference: ABLE
"""


BAD = [
    # (replace this, with that, expected message part)
    ("subjects: {count: 3, seed: 7}", "subjects: {count: -1, seed: 7}",
     "study.yaml:5: subjects.count: Input should be greater than or equal to 1"),
    ("subjects: {count: 3, seed: 7}", "subjects: {count: three, seed: 7}",
     "study.yaml:5: subjects.count: Input should be a valid integer"),
    ("reference: ABLE", "reference: ABLE\ncolour: red", "study.yaml:24: colour: Extra inputs are not permitted"),
    ("task: gait", "task: swim", "study.yaml:2: task: Input should be"),
    ("        guess: ABLE", "        guess: NOPE", "factors.0: Value error, level 'TTA': guess 'NOPE' is not a level"),
    ("    within: {model: [TTA]}", "    within: {model: [TTB]}", "'within' levels ['TTB'] are not levels of 'model'"),
    ("reference: ABLE", "reference: TTA/XYZ", "reference: 'TTA/XYZ' is not a condition of the study"),
    ("options:\n", "output_folder: ../../etc\noptions:\n",
     "study.yaml:3: output_folder: Value error, must be a relative path inside the output folder"),
    ("options:\n", "output_folder: /tmp/x\noptions:\n", "output_folder: Value error, must be a relative path"),
    ("  problem: {nodes: 24,", "  model: {preset: missing_preset.yaml}\n  problem: {nodes: 24,",
     "options.model.preset: preset file"),
    ("  problem: {nodes: 24,", "  solver: {preset: turbo}\n  problem: {nodes: 24,", "unknown solver preset 'turbo'"),
    ("alignment_flexion_deg: 5", "alignment_flexon_deg: 5",
     "study.yaml:18: options.model.prosthesis.alignment_flexon_deg"),
    ("{nodes: 24,", "{nodes: 2,", "study.yaml:4: options.problem.nodes: Input should be greater than or equal to 4"),
    ("side: right", "side: middle", "study.yaml:11: options.model.prosthesis.side: Input should be 'right' or 'left'"),
    ("name: t\n", "name: ../t\n", "study.yaml:1: name: String should match pattern"),
    ("subjects: {count: 3, seed: 7}", "subjects: {count: 3, explicit: [{height_m: 1.8, mass_kg: 75}]}",
     "give either 'count' (drawn subjects) or 'explicit'"),
    ("reference: ABLE", "reference: ABLE\nzip: [[model, alignment]]", "has 'within' and cannot be zipped"),
    ("reference: ABLE", "reference: ABLE\nmultistart: {count: -2}", "multistart.count: Input should be greater"),
    ("      - name: REF\n", "      - name: REF\n        guess: FLE1\n", "guess dependencies form a cycle"),
    ("factors:", "factors: 3\nx:", "factors: Input should be a valid list"),
]


@pytest.mark.parametrize("old, new, expected", BAD)
def test_bad_study_files_name_file_field_and_line(tmp_path, old, new, expected):
    assert old in GOOD
    message = error_of(write(tmp_path, GOOD.replace(old, new, 1)))
    assert expected in message
    assert "study.yaml" in message


def test_missing_and_unparsable_files(tmp_path):
    assert "cannot read the file" in error_of(tmp_path / "absent.yaml")
    assert "study.yaml:3: task.1: invalid YAML" in error_of(write(tmp_path, "name: t\ntask: [gait\n"))


def test_good_file_expands_with_within_and_guesses(tmp_path):
    plan = load_plan(write(tmp_path, GOOD), tmp_path / "out")
    assert plan.conditions == ["ABLE", "TTA/REF", "TTA/FLE1", "TTA/EXT2"]
    assert len(plan.jobs) == 3 * 4
    assert plan.root == tmp_path / "out" / "t"
    by_key = {(j.subject, j.condition): j for j in plan.jobs}
    for s in range(3):
        assert by_key[s, "ABLE"].guess is None
        assert by_key[s, "TTA/REF"].guess == by_key[s, "ABLE"].id
        assert by_key[s, "TTA/FLE1"].guess == by_key[s, "TTA/REF"].id
        assert by_key[s, "TTA/EXT2"].spec["options"]["model"]["prosthesis"] == {
            "side": "right", "alignment_flexion_deg": -10}
    position = {j.id: i for i, j in enumerate(plan.jobs)}
    assert all(position[j.guess] < position[j.id] for j in plan.jobs if j.guess)
    assert len({j.id for j in plan.jobs}) == len(plan.jobs)
    assert len({j.spec["seed"] for j in plan.jobs}) == len(plan.jobs)


def test_ids_are_stable_across_processes(tmp_path):
    path = write(tmp_path, GOOD)
    here = [j.id for j in load_plan(path, tmp_path).jobs]
    code = f"from gaitstudy.runner.plan import load_plan; print(' '.join(j.id for j in load_plan({str(path)!r}).jobs))"
    there = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert here == there


def test_changing_a_level_changes_only_its_jobs_and_dependants(tmp_path):
    before = {(j.subject, j.condition): j.id for j in load_plan(write(tmp_path, GOOD), tmp_path).jobs}
    changed = GOOD.replace("alignment_flexion_deg: -10", "alignment_flexion_deg: -12")
    after = {(j.subject, j.condition): j.id for j in load_plan(write(tmp_path, changed), tmp_path).jobs}
    differ = {key[1] for key in before if before[key] != after[key]}
    assert differ == {"TTA/EXT2"}
    upstream = GOOD.replace("side: right", "side: right, ankle_stiffness_nm_per_rad: 500")
    after = {(j.subject, j.condition): j.id for j in load_plan(write(tmp_path, upstream), tmp_path).jobs}
    assert {key[1] for key in before if before[key] != after[key]} == {"TTA/REF", "TTA/FLE1", "TTA/EXT2"}


def test_adding_subjects_keeps_earlier_subjects(tmp_path):
    few = {j.id for j in load_plan(write(tmp_path, GOOD), tmp_path).jobs}
    more = load_plan(write(tmp_path, GOOD.replace("count: 3", "count: 5")), tmp_path).jobs
    assert few < {j.id for j in more} and len(more) == 20


def test_sweeps_ranges_chains_and_zip(tmp_path):
    text = """\
    name: pareto
    task: gait
    options: {problem: {weights: {tracking: 1, effort: 1}}, solver: {preset: coarse}}
    subjects: {explicit: [{height_m: 1.8, mass_kg: 75}]}
    factors:
      - name: weight_effort
        path: problem.weights.effort
        range: {start: 1, stop: 100, num: 3, spacing: log}
        chain: true
      - name: speed
        path: problem.speed_m_per_s
        values: [1.1, 1.2, 1.3]
    zip: [[weight_effort, speed]]
    """
    plan = load_plan(write(tmp_path, text), tmp_path)
    assert [j.condition for j in plan.jobs] == ["1/1.1", "10/1.2", "100/1.3"]
    assert [j.spec["options"]["problem"]["weights"] for j in plan.jobs] == [
        {"tracking": 1, "effort": 1.0}, {"tracking": 1, "effort": 10.0}, {"tracking": 1, "effort": 100.0}]
    assert plan.jobs[1].guess == plan.jobs[0].id and plan.jobs[2].guess == plan.jobs[1].id
    assert plan.jobs[0].spec["options"]["solver"]["tol"] == 1e-3  # preset merged in
    assert plan.jobs[0].spec["subject"]["muscle_factors"]["fmax"] == [1.0] * 16
    full = load_plan(write(tmp_path, text.replace("zip: [[weight_effort, speed]]", "")), tmp_path)
    assert len(full.jobs) == 9


def test_chapter_studies_are_expressible():
    """Chapter IV (virtual subjects x alignments), III (Pareto epsilon sweep), V (metabolic models)."""
    chapter4 = Study.model_validate({
        "name": "ch4", "task": "gait", "subjects": {"count": 15, "seed": 4},
        "factors": [{"name": "model", "levels": [{"name": "ABLE"}, {"name": "TTA", "guess": "ABLE",
                     "options": {"model": {"prosthesis": {"side": "right"}}}}]},
                    {"name": "alignment", "within": {"model": ["TTA"]}, "levels": [
                        {"name": "REF"}] + [{"name": n, "guess": "REF", "options": {"model": {"prosthesis": {
                            "alignment_flexion_deg": d}}}} for n, d in (("FLE1", 5), ("FLE2", 10), ("EXT1", -5),
                                                                      ("EXT2", -10))]}],
        "reference": "TTA/REF"})
    assert len(expand(chapter4)) == 15 * 6
    chapter3 = Study.model_validate({
        "name": "ch3", "task": "gait", "subjects": {"explicit": [{"height_m": 1.8, "mass_kg": 75}]},
        "options": {"problem": {"weights": {"tracking": 1, "effort": 10}}, "model": {"prosthesis": {"side": "right"}}},
        "factors": [{"name": "eps_asymmetry", "path": "problem.upper_bounds.asymmetry",
                     "values": [300, 200, 100, 50, 20], "chain": True}]})
    assert [j.spec["options"]["problem"]["upper_bounds"] for j in expand(chapter3)][-1] == {"asymmetry": 20}
    chapter5 = Study.model_validate({
        "name": "ch5", "task": "gait", "subjects": {"explicit": [{"height_m": 1.8, "mass_kg": 75}]},
        "multistart": {"count": 25},
        "factors": [{"name": "cost", "levels": [{"name": "effort"}] + [
            {"name": m, "options": {"problem": {"weights": {"tracking": 1, "metabolic": 1}, "metabolic_model": m}}}
            for m in ("umberger", "bhargava", "houdijk", "lichtwark")]}]})
    assert len(expand(chapter5)) == 5


# ---------------------------------------------------------------------------
# the analysis block (the family of `gaitstudy report`)
# ---------------------------------------------------------------------------

ANALYSIS = "reference: ABLE\nanalysis:\n  outcomes: [peak_jcf_hip_r_bw, asymmetry_n2m2s]\n  alpha: 0.01\n" \
           "  correction: holm\n"


def test_analysis_block_is_accepted(tmp_path):
    study = load_plan(write(tmp_path, GOOD.replace("reference: ABLE\n", ANALYSIS)), tmp_path / "out").study
    assert study.analysis.outcomes == ["peak_jcf_hip_r_bw", "asymmetry_n2m2s"]
    assert (study.analysis.alpha, study.analysis.correction) == (0.01, "holm")
    defaults = load_plan(write(tmp_path, GOOD.replace("reference: ABLE\n", "reference: ABLE\nanalysis: {}\n"),
                               "b.yaml"), tmp_path / "out").study.analysis
    assert (defaults.outcomes, defaults.alpha, defaults.correction) == (None, 0.05, "bonferroni")
    assert load_plan(write(tmp_path, GOOD, "c.yaml"), tmp_path / "out").study.analysis is None


@pytest.mark.parametrize("old, new, expected", [
    ("alpha: 0.01", "alpha: 1.5", "study.yaml:26: analysis.alpha: Input should be less than 1"),
    ("alpha: 0.01", "alpha: 0", "study.yaml:26: analysis.alpha: Input should be greater than 0"),
    ("correction: holm", "correction: sidak", "study.yaml:27: analysis.correction: Input should be 'bonferroni' or 'holm'"),
    ("outcomes: [peak_jcf_hip_r_bw, asymmetry_n2m2s]", "outcomes: []", "study.yaml:25: analysis.outcomes: List should have at least 1"),
    ("outcomes: [peak_jcf_hip_r_bw, asymmetry_n2m2s]", "outcomes: [peak jcf]",
     "study.yaml:25: analysis.outcomes: Value error, outcome names are column names"),
    ("outcomes: [peak_jcf_hip_r_bw, asymmetry_n2m2s]", "outcomes:\n    - asymmetry_n2m2s\n    - asymmetry_n2m2s",
     "study.yaml:27: analysis.outcomes.1: outcome 'asymmetry_n2m2s' is also analysis.outcomes.0"),
    ("  correction: holm\n", "  correction: holm\n  family: all\n", "study.yaml:28: analysis.family: Extra inputs"),
])
def test_bad_analysis_block_is_located(tmp_path, old, new, expected):
    text = GOOD.replace("reference: ABLE\n", ANALYSIS)
    assert old in text
    assert expected in error_of(write(tmp_path, text.replace(old, new, 1)))


def test_the_schema_names_every_task():
    from gaitstudy.study.schema import TASKS as SCHEMA_TASKS
    from gaitstudy.tasks import TASKS

    assert SCHEMA_TASKS == tuple(TASKS)
