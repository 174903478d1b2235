"""Built NLPs stored on disk (gaitstudy.ocp.nlp_store): a loaded structure solves exactly as a fresh
build does, files are keyed by the structure, and a damaged file is rebuilt."""

import numpy as np
import pytest

from gaitstudy.ocp import nlp_store
from gaitstudy.ocp.nlp import build, parameter_vector, run_ipopt, variable_bounds
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.solve import make_guess
from gaitstudy.ocp.structure import structure_of


@pytest.fixture(autouse=True, scope="module")
def temporary_nlp_cache(tmp_path_factory):
    """The store enabled, in a temporary cache: a test never loads a stale user cache."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("GAITSTUDY_CACHE", str(tmp_path_factory.mktemp("gaitstudy-cache")))
        mp.setenv(nlp_store.STORE_VARIABLE, "1")
        yield


PROBLEM = GaitProblem(nodes=8, weights={"tracking": 1.0, "effort": 0.001},
                      solver=SolverSettings(max_iter=25))


def _solve(nlp, model):
    g = make_guess(model, PROBLEM, "winter")
    z0 = nlp.decision.pack(g.X, g.U, None, g.T)
    return run_ipopt(nlp, z0, parameter_vector(nlp, model, PROBLEM), variable_bounds(nlp, model, PROBLEM))


def test_loaded_structure_gives_bit_identical_iterates(torque_model, tmp_path):
    structure = structure_of(torque_model, PROBLEM)
    fresh = build(structure, torque_model)
    path = tmp_path / "stored.casadi"
    nlp_store.save(fresh, path)
    loaded = nlp_store.load(path, structure)
    assert loaded.loaded and not fresh.loaded
    a, b = _solve(fresh, torque_model), _solve(loaded, torque_model)
    assert a.iterations == b.iterations == 25
    assert np.array_equal(a.z, b.z) and a.objective == b.objective


def test_load_or_build_stores_once_then_loads(torque_model):
    structure = structure_of(torque_model, PROBLEM)
    path = nlp_store.store_path(structure)
    assert structure.digest in path.name and not path.exists()
    first = nlp_store.load_or_build(structure, torque_model)
    assert not first.loaded and path.exists()
    second = nlp_store.load_or_build(structure, torque_model)
    assert second.loaded and second.structure == structure
    path.write_bytes(b"garbage")  # a damaged file is rebuilt and replaced
    third = nlp_store.load_or_build(structure, torque_model)
    assert not third.loaded and nlp_store.load(path, structure).loaded
    assert not list(path.parent.glob("*.tmp"))


def test_the_store_is_opt_in(torque_model, monkeypatch, tmp_path):
    monkeypatch.setenv("GAITSTUDY_CACHE", str(tmp_path))
    problem = GaitProblem(nodes=6, weights={"effort": 1.0}, solver=SolverSettings(max_iter=5))
    monkeypatch.delenv(nlp_store.STORE_VARIABLE)
    assert not nlp_store.built_nlp(torque_model, problem).loaded
    assert not list(tmp_path.rglob("*.casadi"))
    problem = GaitProblem(nodes=7, weights={"effort": 1.0}, solver=SolverSettings(max_iter=5))
    monkeypatch.setenv(nlp_store.STORE_VARIABLE, "1")
    nlp_store.built_nlp(torque_model, problem)
    assert nlp_store.store_path(structure_of(torque_model, problem)).exists()


def test_a_stored_nlp_whose_compiled_blocks_were_removed_is_rebuilt(torque_model, monkeypatch, tmp_path):
    monkeypatch.setenv("GAITSTUDY_CACHE", str(tmp_path))
    problem = GaitProblem(nodes=5, weights={"tracking": 1.0}, solver=SolverSettings(max_iter=5, compile=True))
    structure = structure_of(torque_model, problem)
    assert not nlp_store.load_or_build(structure, torque_model).loaded
    libraries = list((tmp_path / "codegen").glob("point_*.so"))
    assert libraries and nlp_store.load_or_build(structure, torque_model).loaded
    for library in libraries:  # a cleaned codegen cache: the stored NLP cannot load its blocks
        library.unlink()
    rebuilt = nlp_store.load_or_build(structure, torque_model)
    assert not rebuilt.loaded and list((tmp_path / "codegen").glob("point_*.so"))
    assert nlp_store.load(nlp_store.store_path(structure), structure).loaded
