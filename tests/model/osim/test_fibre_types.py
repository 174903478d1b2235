"""Fibre types and metabolic muscle properties of the 3D model (gaitstudy.model.osim.fibre_types):
every Hamner muscle has a slow-twitch fraction, the properties follow the parameter vector (so a
subject's muscle factors reach the metabolic models), and the muscles a prosthesis removes are out."""

import numpy as np
import pytest

from gaitstudy.model.osim.fibre_types import SLOW_TWITCH, fast_twitch_fractions, metabolic_properties
from gaitstudy.tasks.standing3d import model_of


@pytest.fixture(scope="module")
def tta():
    return model_of("r")


def test_every_muscle_of_the_model_has_one_fraction_on_both_sides(tta):
    names = tta.muscle_file.names
    ft = fast_twitch_fractions(names)
    assert len(names) == 92 and np.all((ft > 0) & (ft < 1))
    right = {n[:-2]: f for n, f in zip(names, ft) if n.endswith("_r")}
    left = {n[:-2]: f for n, f in zip(names, ft) if n.endswith("_l")}
    assert right == left and len(right) == 46
    assert fast_twitch_fractions(["soleus_r", "rect_fem_l", "tfl_r"]) == pytest.approx([0.197, 0.6135, 0.5])
    assert max(SLOW_TWITCH, key=SLOW_TWITCH.get) == "soleus"


def test_a_muscle_without_a_fraction_is_named():
    with pytest.raises(KeyError, match="biceps_r"):
        fast_twitch_fractions(["soleus_r", "biceps_r"])


def test_properties_follow_p_and_leave_out_the_removed_muscles(tta):
    P = tta.param_layout.unpack(tta.p0)
    p = tta.pack({**P, "fiso_n": 1.1 * np.asarray(P["fiso_n"]).ravel(), "width_sq": np.full(tta.nm, 0.25)})
    props, present = metabolic_properties(tta, p)
    removed = set(tta.muscle_file.names) - set(props.names)
    assert len(removed) == 12 and all(n.endswith("_r") for n in removed)
    assert {"soleus_r", "tib_ant_r", "med_gas_r"} <= removed and "soleus_l" in props.names
    assert [tta.muscle_file.names[i] for i in present] == list(props.names)
    np.testing.assert_allclose(props.fmax, 1.1 * np.asarray(P["fiso_n"]).ravel()[present])
    np.testing.assert_allclose(props.width, 0.5)
    np.testing.assert_allclose(props.lceopt, np.asarray(P["lceopt_m"]).ravel()[present])
