"""The typed options models of the tasks: defaults come from the dataclasses they build, every example
study's options are accepted (and then build the task's model and problem), each kind of bad value is
refused with its field path, the models load without CasADi, and a task's solve refuses what the model
refuses."""

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest

from gaitstudy.model import default_parameters
from gaitstudy.model.parameters import (ContactParameters, MuscleConstants, PassiveJointParameters,
                                        ProsthesisParameters)
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.runner.plan import load_plan
from gaitstudy.tasks import TASKS, TaskError, task_module
from gaitstudy.tasks.options import OptionsError, Section, parse
from gaitstudy.tasks.options.gait import (ContactOptions, GaitOptions, MuscleConstantOptions,
                                          PassiveOptions, ProblemOptions, ProsthesisOptions, SolverOptions)
from gaitstudy.tasks.options.gait3d import Gait3DOptions
from gaitstudy.tasks.options.noisy_gait import NoisyGaitOptions
from gaitstudy.tasks.options.pendulum import MuscleOptions, SwingupOptions
from gaitstudy.tasks.options.reaching import ReachingOptions
from gaitstudy.tasks.options.standing3d import Standing3DOptions
from gaitstudy.tasks.options.lab_trial import LabTrialOptions

STUDIES = sorted(Path(__file__).resolve().parents[2].joinpath("studies").glob("*.yaml"))
MODELS = {"gait": GaitOptions, "noisy_gait": NoisyGaitOptions, "reaching": ReachingOptions,
          "pendulum_swingup": SwingupOptions, "muscle_pendulum": MuscleOptions, "standing3d": Standing3DOptions,
          "lab_trial": LabTrialOptions, "gait3d": Gait3DOptions}


def issue_paths(model, options) -> list[str]:
    with pytest.raises(OptionsError) as info:
        parse(model, options)
    return [".".join(["options", *map(str, loc)]) for loc, _ in info.value.issues]


# ------------------------------------------------------------------------------ defaults, one source
@pytest.mark.parametrize("section, dataclass", [
    (ContactOptions, ContactParameters), (PassiveOptions, PassiveJointParameters),
    (MuscleConstantOptions, MuscleConstants), (ProsthesisOptions, ProsthesisParameters),
    (SolverOptions, SolverSettings),
])
def test_each_section_mirrors_its_dataclass(section, dataclass):
    assert set(section.model_fields) == {f.name for f in dataclasses.fields(dataclass)}
    assert section().build() == dataclass()
    assert all(f.description for f in section.model_fields.values())


def test_gait_defaults_build_the_default_model_and_problem():
    opts = parse(GaitOptions, {})
    assert opts.gait_problem() == GaitProblem()
    assert set(ProblemOptions.model_fields) == {f.name for f in dataclasses.fields(GaitProblem)} - {"solver"}
    assert opts.parameters() == default_parameters()
    assert (opts.start.guess, opts.start.speeds) == ("standing", (0.5, 0.9))
    assert parse(GaitOptions, {"start": {"guess": "reference"}}).start.guess == "reference"


@pytest.mark.parametrize("model", MODELS.values())
def test_every_field_is_documented(model):
    def walk(m):
        for name, field in m.model_fields.items():
            sub = field.annotation if isinstance(field.annotation, type) else None
            if sub is not None and issubclass(sub, Section):
                yield from walk(sub)
            else:
                yield name, field.description
    missing = [name for name, doc in walk(model) if not doc]
    assert model.__doc__ and not missing


# ------------------------------------------------------------------------------ example studies
@pytest.mark.parametrize("study", STUDIES, ids=lambda p: p.stem)
def test_example_options_are_accepted_and_build_what_the_task_solves(study, tmp_path):
    plan = load_plan(study, tmp_path)
    task = task_module(plan.study.task)
    for job in plan.jobs:
        opts = task.validate(job.spec["options"], job.spec["subject"])
        assert isinstance(opts, MODELS[plan.study.task])
        if plan.study.task == "gait":
            from gaitstudy.tasks.gait import prepare
            built = prepare(job.spec["options"], job.spec["subject"])
            assert built.problem == opts.gait_problem()
            assert built.params.body.height_m == pytest.approx(job.spec["subject"]["height_m"])
            assert (built.params.prosthesis is None) == (opts.model.prosthesis is None)
        elif plan.study.task == "noisy_gait":
            assert opts.gait_problem().scheme == "backward_euler"
            assert opts.parameters(job.spec["subject"]).actuation == opts.model.actuation
        elif plan.study.task == "reaching":
            from gaitstudy.tasks.reaching import initial_guess
            assert initial_guess(opts, 0).size == 8 * opts.nodes
        elif plan.study.task == "lab_trial":  # its files resolve against the study file's folder
            assert Path(opts.data_folder).is_absolute() and opts.path(opts.trial.markers).is_file()
        elif plan.study.task == "gait3d":  # the NLP caches are keyed by its problem's structure
            assert opts.gait_problem().nodes == opts.problem.nodes
            assert job.spec["subject"] is None or {"seed", "muscle_sd"} <= set(job.spec["subject"])
        else:
            hash(opts)  # the NLP caches are keyed by the parsed options


@pytest.mark.parametrize("options", [
    {"problem": {"nodes": 1000, "cycle": "half", "scheme": "trapezoid"}},
    {"model": {"actuation": "torques", "gravity_m_per_s2": 0}, "problem": {"bounds": {"tau_hip_r": [-50, 50]}}},
    {"model": {"prosthesis": {"side": "left", "alignment_flexion_deg": -5}},
     "problem": {"nodes": 30, "weights": {"tracking": 1, "asymmetry": 0.01}, "duration_s": 1.1}},
    {"model": {"contact": None, "passive": {"hip_range_deg": [-20, 150]}}, "problem": None, "start": {"speeds": []}},
    {"problem": {"upper_bounds": {"effort": 0.2}, "weights": {"tracking": 1}, "metabolic_model": "margaria"},
     "solver": {"hessian": "limited-memory", "max_iter": 100000, "compile": True}},
])
def test_accepted_edge_cases_build_the_gait_job(options):
    from gaitstudy.tasks.gait import prepare
    subject = {"height_m": 1.6, "mass_kg": 60.0, "muscle_factors": {"fmax": [1.1] * 16}}
    job = prepare(options, subject)
    assert job.problem == parse(GaitOptions, options).gait_problem()
    assert job.params.muscle_factors.fmax == (1.1,) * 16


# ------------------------------------------------------------------------------ bad values
GAIT_BAD = [
    ({"problem": {"bounds": 3}}, "options.problem.bounds"),
    ({"problem": {"duration_bounds_s": 1}}, "options.problem.duration_bounds_s"),
    ({"model": {"passive": {"hip_range_deg": 5}}}, "options.model.passive.hip_range_deg"),
    ({"model": {"gravity_m_per_s2": "heavy"}}, "options.model.gravity_m_per_s2"),
    ({"solver": {"tol": "tiny"}}, "options.solver.tol"),
    ({"problem": {"nodes": 12.5}}, "options.problem.nodes"),
    ({"problem": {"nodes": 12.0}}, "options.problem.nodes"),
    ({"problem": {"nodes": True}}, "options.problem.nodes"),
    ({"problem": {"speed_m_per_s": True}}, "options.problem.speed_m_per_s"),
    ({"solver": {"max_iter": -1}}, "options.solver.max_iter"),
    ({"solver": {"max_iter": 100001}}, "options.solver.max_iter"),
    ({"problem": {"weights": ["tracking"]}}, "options.problem.weights"),
    ({"problem": {"weights": {"speed": 1}}}, "options.problem.weights.speed"),
    ({"problem": {"weights": {"effort": -1}}}, "options.problem.weights.effort"),
    ({"problem": {"nodes": 1001}}, "options.problem.nodes"),
    ({"problem": {"nodes": 3}}, "options.problem.nodes"),
    ({"problem": {"speed_m_per_s": float("nan")}}, "options.problem.speed_m_per_s"),
    ({"model": {"contact": {"friction": float("inf")}}}, "options.model.contact.friction"),
    ({"solver": {"compile": "yes"}}, "options.solver.compile"),
    ({"stat": {}}, "options.stat"),
    ({"model": {"preset": "gait2d"}}, "options.model.preset"),     # presets are resolved before the task
    ({"model": {"contact": {"stiffness": 1}}}, "options.model.contact.stiffness"),
    ({"model": {"prosthesis": {"side": "middle"}}}, "options.model.prosthesis.side"),
    ({"model": {"prosthesis": "right"}}, "options.model.prosthesis"),
    ({"model": {"muscle_constants": {"gmax": 1.0}}}, "options.model.muscle_constants.gmax"),
    ({"model": {"passive": {"knee_range_deg": [5, -160]}}}, "options.model.passive.knee_range_deg"),
    ({"problem": {"duration_bounds_s": [0.0, 2.0]}}, "options.problem.duration_bounds_s.0"),
    ({"problem": {"duration_bounds_s": [2.0, 1.0]}}, "options.problem.duration_bounds_s"),
    ({"problem": {"duration_bounds_s": [0.4, 1.0, 2.0]}}, "options.problem.duration_bounds_s"),
    ({"problem": {"cycle": "half"}, "model": {"prosthesis": {}}}, "options.problem.cycle"),
    ({"problem": {"nodes": 25, "weights": {"asymmetry": 1}}}, "options.problem.weights.asymmetry"),
    ({"problem": {"cycle": "half", "upper_bounds": {"asymmetry": 1}}}, "options.problem.upper_bounds.asymmetry"),
    ({"problem": {"bounds": {"q_knee": [0, 1]}}}, "options.problem.bounds.q_knee"),
    ({"problem": {"bounds": {"q_trunk": [1, 0]}}}, "options.problem.bounds.q_trunk"),
    ({"model": {"actuation": "torques"}, "problem": {"bounds": {"u_soleus_r": [0, 1]}}},
     "options.problem.bounds.u_soleus_r"),
    ({"start": {"guess": "previous"}}, "options.start.guess"),
    ({"start": {"speeds": 0.5}}, "options.start.speeds"),
    ({"start": {"speeds": [0.5, -0.1]}}, "options.start.speeds.1"),
    ({"start": {"speeds": [0.1] * 21}}, "options.start.speeds"),
    ({"start": {"coarse_nodes": 3}}, "options.start.coarse_nodes"),
    ({"start": {"coarse_nodes": 10.0}}, "options.start.coarse_nodes"),
    ({"start": {"coarse_nodes": "fine"}}, "options.start.coarse_nodes"),
    ({"start": {"coarse_nodes": True}}, "options.start.coarse_nodes"),
    ({"start": {"coarse_nodes": 60}}, "options.start.coarse_nodes"),  # not below problem.nodes
    ({"problem": {"weights": {"tracking": 1.0, "asymmetry": 1.0}}, "start": {"coarse_nodes": 11}},
     "options.start.coarse_nodes"),
    ({"accept": {"min_within_sd": 1.5}}, "options.accept.min_within_sd"),
    ({"accept": {"min_within_sd": "most"}}, "options.accept.min_within_sd"),
    ({"accept": {"max_objective": float("nan")}}, "options.accept.max_objective"),
    ({"accept": {"within_sd": 0.5}}, "options.accept.within_sd"),
]


@pytest.mark.parametrize("options, field", GAIT_BAD)
def test_bad_gait_options_name_the_field(options, field):
    assert field in issue_paths(GaitOptions, options)


OTHER_BAD = [
    (ReachingOptions, {"nodes": 21}, "options.nodes"),
    (ReachingOptions, {"nodes": 5002}, "options.nodes"),
    (ReachingOptions, {"nodes": 20.0}, "options.nodes"),
    (ReachingOptions, {"epsilon": "small"}, "options.epsilon"),
    (ReachingOptions, {"epsilon": [0.01] * 11}, "options.epsilon"),
    (ReachingOptions, {"epsilon": [0.01, True]}, "options.epsilon.1"),
    (ReachingOptions, {"amplitude_deg": float("nan")}, "options.amplitude_deg"),
    (ReachingOptions, {"max_iter": -1}, "options.max_iter"),
    (ReachingOptions, {"tol": "tiny"}, "options.tol"),
    (ReachingOptions, {"model": {}}, "options.model"),
    (SwingupOptions, {"nodes": 3001}, "options.nodes"),
    (SwingupOptions, {"episodes": 1001}, "options.episodes"),
    (SwingupOptions, {"nodes": 3000, "episodes": 11}, "options.episodes"),
    (SwingupOptions, {"sigma": -0.1}, "options.sigma"),
    (SwingupOptions, {"episodes": True}, "options.episodes"),
    (SwingupOptions, {"max_iter": 0}, "options.max_iter"),
    (SwingupOptions, {"length_m": "long"}, "options.length_m"),
    (MuscleOptions, {"nodes": 6001}, "options.nodes"),
    (MuscleOptions, {"nodes": 600, "episodes": 14}, "options.episodes"),
    (MuscleOptions, {"weight": "heavy"}, "options.weight"),
    (MuscleOptions, {"max_open_loop_input": 0}, "options.max_open_loop_input"),
    (MuscleOptions, {"initial_guess": "swing"}, "options.initial_guess"),
    (MuscleOptions, {"sigmas": [1]}, "options.sigmas"),
    (NoisyGaitOptions, {"accept": {"min_within_sd": 0.5}}, "options.accept"),  # noisy_gait checks no acceptance
]


@pytest.mark.parametrize("model, options, field", OTHER_BAD)
def test_bad_reaching_and_pendulum_options_name_the_field(model, options, field):
    assert field in issue_paths(model, options)


def test_size_limits_are_inclusive():
    parse(SwingupOptions, {"nodes": 30, "episodes": 1000})
    parse(SwingupOptions, {"nodes": 3000, "episodes": 10})
    parse(MuscleOptions, {"nodes": 6000})
    parse(MuscleOptions, {"nodes": 80, "episodes": 100})
    parse(ReachingOptions, {"nodes": 5000})
    parse(GaitOptions, {"problem": {"nodes": 1000}, "solver": {"max_iter": 100000}})


def test_messages_say_what_was_expected_and_what_was_given():
    with pytest.raises(OptionsError) as info:
        parse(GaitOptions, {"solver": {"tol": "tiny"}, "problem": {"bounds": 3, "nodes": 12.5}})
    text = str(info.value)
    assert "options.solver.tol: expected a number, got a string ('tiny')" in text
    assert "options.problem.bounds: expected a mapping, got the number 3" in text
    assert "options.problem.nodes: expected an integer, got the number 12.5" in text
    with pytest.raises(OptionsError, match=r"options.model.contakt: unknown field; allowed: actuation, contact"):
        parse(GaitOptions, {"model": {"contakt": {}}})


# ------------------------------------------------------------------------------ validate = solve
@pytest.mark.parametrize("task, options, field", [
    ("gait", {"problem": {"nodes": 12.5}}, "options.problem.nodes"),
    ("gait", {"model": {"gravity_m_per_s2": "heavy"}}, "options.model.gravity_m_per_s2"),
    ("reaching", {"nodes": 21}, "options.nodes"),
    ("pendulum_swingup", {"episodes": True}, "options.episodes"),
    ("muscle_pendulum", {"nodes": 100000}, "options.nodes"),
    ("gait3d", {"model": {"alignment": {"flexion_deg": 5}}}, "options.model.alignment.flexion_deg"),
])
def test_solve_refuses_what_validate_refuses_naming_the_field(task, options, field):
    with pytest.raises(TaskError, match=field):
        task_module(task).validate(options)
    subject = {"height_m": 1.8, "mass_kg": 75.0, "muscle_factors": {}} if task == "gait" else None
    with pytest.raises(TaskError, match=field):
        task_module(task).solve(options, 0, None, subject=subject)


def test_tasks_without_subjects_refuse_one():
    for name, task in TASKS.items():
        if not task.subjects:
            with pytest.raises(TaskError, match="subject"):
                task.validate({}, {"height_m": 1.8})


def test_options_and_validate_do_not_import_casadi():
    code = ("import sys; import gaitstudy.tasks, gaitstudy.tasks.options.gait, gaitstudy.tasks.options.reaching, "
            "gaitstudy.tasks.options.pendulum; from gaitstudy.runner.plan import load_plan; "
            "[load_plan(p) for p in sys.argv[1:]]; print('casadi' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code, *map(str, STUDIES)], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
