"""Muscle properties of the 3D model for the metabolic models of appendix A (`gaitstudy.metabolics`).

Chapter IV reports a metabolic cost per condition (Table IV, J/kg/m) but gives no fibre-type
composition of Hamner's 92 muscles, and the OpenSim file has none. The slow-twitch fractions here are
those Uchida et al. (2016, PLoS ONE 11:e0150378) compiled for the same muscle set from biopsy and
autopsy data (chiefly Johnson et al. 1973), 0.5 where no data exist (the value OpenSim's
Umberger2010MuscleMetabolicsProbe takes by default). Values are per muscle name without its side
suffix, identical on both sides.

The other properties come from the model's parameter vector p, so a virtual subject's muscle factors
carry over: F_max = F_iso (N), l_CE,opt (m), v_max (l_CE,opt/s), W = sqrt(width_sq) (l_CE,opt) and the
force-velocity constants A and g_max of the pennated muscle (`pennated_muscle`). The muscle mass is
appendix C's eq 46 (`metabolics.muscle_mass`: F_max l_CE,opt rho / sigma).
"""
from __future__ import annotations

import numpy as np

from gaitstudy.metabolics import MuscleProperties

#: Slow-twitch fraction per muscle (name without _r/_l), grouped by value.
_SLOW_TWITCH_GROUPS = {
    0.3865: ("rect_fem",),
    0.425: ("semiten",),
    0.455: ("vas_lat",),
    0.4925: ("semimem",),
    0.50: ("sar", "tfl", "pect", "grac", "iliacus", "psoas", "quad_fem", "gem", "peri", "add_long",
           "add_brev"),
    0.503: ("vas_med",),
    0.507: ("lat_gas",),
    0.529: ("bifemsh",),
    0.5425: ("bifemlh",),
    0.543: ("vas_int",),
    0.55: ("glut_med1", "glut_med2", "glut_med3", "glut_min1", "glut_min2", "glut_min3", "glut_max1",
           "glut_max2", "glut_max3"),
    0.552: ("add_mag1", "add_mag2", "add_mag3"),
    0.56: ("intobl",),
    0.566: ("med_gas",),
    0.58: ("extobl",),
    0.60: ("tib_post", "flex_dig", "flex_hal", "per_brev", "per_long", "ercspn"),
    0.70: ("tib_ant",),
    0.75: ("per_tert", "ext_dig", "ext_hal"),
    0.803: ("soleus",),
}
SLOW_TWITCH = {name: fraction for fraction, names in _SLOW_TWITCH_GROUPS.items() for name in names}


def base_name(muscle: str) -> str:
    """The muscle's name without its side suffix (_r or _l)."""
    return muscle[:-2] if muscle.endswith(("_r", "_l")) else muscle


def fast_twitch_fractions(muscles) -> np.ndarray:
    """1 - SLOW_TWITCH per muscle name; KeyError naming a muscle the table does not have."""
    missing = [m for m in muscles if base_name(m) not in SLOW_TWITCH]
    if missing:
        raise KeyError(f"no fibre-type fraction for muscles {missing}")
    return np.array([1.0 - SLOW_TWITCH[base_name(m)] for m in muscles])


def metabolic_properties(model, p) -> tuple[MuscleProperties, np.ndarray]:
    """(properties of the muscles present, their indices in model.muscle_file.names) for the model
    vector ``p`` of a `Gait3D`; a muscle is present when its stimulation may exceed 0 (a transtibial
    prosthesis removes the 12 below-knee muscles of its side)."""
    P = model.param_layout.unpack(np.asarray(p, dtype=float).reshape(-1))
    present = np.flatnonzero(model.control_bounds()[1][:model.nm] > 0)
    names = tuple(model.muscle_file.names[i] for i in present)

    def column(block):
        return np.asarray(P[block], dtype=float).reshape(-1)[present]

    mp = model.muscle_file
    return MuscleProperties(names=names, fmax=column("fiso_n"), lceopt=column("lceopt_m"),
                            fast_twitch=fast_twitch_fractions(names), width=np.sqrt(column("width_sq")),
                            vmax=column("vmax_lceopt_per_s"), hill_a=mp.hill_a, gmax=mp.gmax), present
