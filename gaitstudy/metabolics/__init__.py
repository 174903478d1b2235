"""Metabolic energy-rate models (dissertation chapter V, appendices A and C).

Seven models: Umberger et al. 2003 (with the 2010 lengthening coefficient as default
option), Bhargava et al. 2004, Houdijk et al. 2006, Lichtwark & Wilson 2005, Minetti &
Alexander 1997, Margaria 1968 (muscle based) and Kim & Roberts 2015 (joint based).

Interface
---------
* :class:`MuscleProperties` - per-muscle constants (Fmax N, lceopt m, fast-twitch fraction,
  force-length width, vmax lceopt/s, Hill A, gmax); :func:`gait_model_properties` gives the
  gait model's muscles (Table I).  ``props.mass`` is the muscle mass of eq 46 (kg).
* :class:`MuscleSample` - u (0..1), a (0..1), lce (m), vce (m/s, POSITIVE = LENGTHENING),
  fce (N, contractile-element force), fl (force-length factor); numpy arrays of shape
  (n_samples, n_muscles) (muscles on the last axis) or CasADi expressions.
* ``original.<model>(sample, props, **options)`` - original piecewise models, numpy, W per
  muscle; ``original.kim(moment, qdot)`` per joint.
* ``smooth.<model>(sample, props, epsilon, **options)`` - smooth forms (eq 5.13-5.20,
  appendix C) on CasADi SX/MX/DM, W per muscle; :func:`smooth.evaluate` (numpy in/out),
  :func:`smooth.smooth_function` (``casadi.Function`` f(u, a, lce, vce, fce, fl) -> edot),
  :func:`smooth.kim` / :func:`smooth.kim_function`.
* :func:`energy_rate` - either form by model name.
* Totals (:mod:`.totals`): :func:`summarize`, :func:`average_rate` (W/kg),
  :func:`cost_of_transport` (J/kg/m), per muscle and per hip/knee/ankle group, basal rate
  excluded by default.
* :func:`soleus_table` - the soleus verification of section 5.2.2 / figure 26.

Model names (``MODELS``, from the casadi-free gaitstudy.metabolic_names): "umberger", "bhargava",
"houdijk", "lichtwark", "minetti", "margaria" (``MUSCLE_MODELS``, the order of ``original.MODELS``);
"kim" is joint based (separate functions).
"""

from ..metabolic_names import MODELS, MUSCLE_MODELS
from . import original, smooth, totals, verification
from .properties import (
    GAIT_MODEL_MUSCLES,
    MUSCLE_DENSITY_KG_M3,
    SPECIFIC_TENSION_PA,
    MuscleProperties,
    MuscleSample,
    contractile_force,
    force_length,
    force_velocity,
    gait_model_properties,
    muscle_mass,
)
from .smooth import DEFAULT_EPSILON, smooth_function
from .totals import (
    RESTING_RATE_W_PER_KG,
    MetabolicSummary,
    average_rate,
    cost_of_transport,
    cycle_integral,
    joint_group_weights,
    summarize,
)
from .verification import soleus_table


def energy_rate(model: str, sample: MuscleSample, props: MuscleProperties, *,
                smooth_form: bool = False, epsilon: float = DEFAULT_EPSILON, **options):
    """Energy rate (W per muscle) of a muscle-based model by name.

    ``smooth_form=False``: original model, numpy array.  ``True``: smooth model; CasADi
    expression for symbolic input, numpy array for numpy input (via :func:`smooth.evaluate`).
    """
    if not smooth_form:
        return original.energy_rate(model, sample, props, **options)
    import casadi as ca

    if any(isinstance(getattr(sample, k), (ca.SX, ca.MX))
           for k in ("u", "a", "lce", "vce", "fce", "fl")):
        return smooth.energy_rate(model, sample, props, epsilon, **options)
    return smooth.evaluate(model, sample, props, epsilon, **options)


def muscle_model_summaries(sample: MuscleSample, props: MuscleProperties, body_mass: float, dt: float,
                           speed: float) -> dict[str, MetabolicSummary]:
    """:func:`summarize` of every original muscle model (MUSCLE_MODELS) on one motion sampled at
    step ``dt`` (s): mean rate (W/kg, basal excluded) and cost of transport at ``speed`` (m/s), with
    summarize's default hip/knee/ankle groups where the muscles have them."""
    return {name: summarize(energy_rate(name, sample, props), body_mass, names=props.names, dt=dt, speed=speed)
            for name in MUSCLE_MODELS}


__all__ = [
    "DEFAULT_EPSILON", "GAIT_MODEL_MUSCLES", "MODELS", "MUSCLE_MODELS",
    "MUSCLE_DENSITY_KG_M3", "SPECIFIC_TENSION_PA", "RESTING_RATE_W_PER_KG",
    "MuscleProperties", "MuscleSample", "MetabolicSummary",
    "average_rate", "contractile_force", "muscle_model_summaries", "cost_of_transport", "cycle_integral",
    "energy_rate", "force_length", "force_velocity", "gait_model_properties",
    "joint_group_weights", "muscle_mass", "original", "smooth", "smooth_function",
    "soleus_table", "summarize", "totals", "verification",
]
