"""What a gait optimal-control problem asks for: the structure (nodes, scheme, cycle, terms) and the
numbers a study sweeps (speed, weights, term bounds), which become NLP parameters.

Objective J = sum_t w_t J_t over the weighted terms; a term given an upper bound eps_t becomes the
constraint J_t <= eps_t instead (epsilon-constraint method for Pareto fronts).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Optional

SCHEMES = ("backward_euler", "midpoint", "trapezoid")
CYCLES = ("full", "half")
TERMS = ("tracking", "effort", "asymmetry", "regularisation", "metabolic", "trunk", "shoulder")
#: terms of the 3D model only (eq 4.14d-e: they read coordinates the planar model does not have)
TERMS_3D = ("trunk", "shoulder")
METABOLIC_MODELS = ("umberger", "bhargava", "houdijk", "lichtwark", "minetti", "margaria")
METABOLIC_PER = ("distance", "time")
EFFORT_OF = ("excitations", "activations")  # effort of eq 3.2 (controls u) or eq 5.26 (activations a)
HESSIANS = ("exact", "limited-memory", "auto")
MUMPS_SCALINGS = (0, 1, 7, 8, 77)  # the values of MUMPS's ICNTL(8) for a symmetric matrix (SolverSettings)
# guesses that solve nothing (SolverSettings.for_start)
COLD_STARTS = ("standing", "random", "random_gait", "winter", "reference_data")
DEFAULT_SPEEDS = (0.5, 0.9)  # m/s, the speed continuation before the problem's speed (ocp.continuation)


# IPOPT settings for a solve that starts at a nearby solution: a small initial barrier parameter and
# almost no push into the interior of the bounds, so the first iterate stays at that solution (the
# default of a start at a solution, ocp.continuation.warm_settings; a study's ``solver:`` options
# override it).  mu_init 1e-6 suits a start
# solved to the default tol 1e-8: with 1e-4 the first barrier problem's optimum lies far from it
# (TTA1 from the able gait: 0.789 at mu 1e-4 against 0.729 at the end).  Measured at 60 points from
# Winter-started able solutions of three subjects (1.65/60, 1.80/75, 1.90/90 m/kg): TTA1 84-166 ->
# 59-104 iterations, 2.8-5.2 -> 1.5-3.7 s, the same optima.  From the shipped reference (a tol 1e-4
# solution) it is mixed: five subjects 1.55/50-1.95/100 took 131, 97, 83, 63, 52 iterations with 1e-4
# and 188, 136, 51, 40, 52 with 1e-6.  (ocp.continuation's fine stage starts at its coarse tol.)
WARM_START = {"mu_init": 1e-6, "bound_push": 1e-8, "bound_frac": 1e-8}


class ProblemError(ValueError):
    """An invalid problem definition; the message names the field."""


@dataclass(frozen=True)
class SolverSettings:
    """IPOPT settings.  ``tol`` and ``constraint_tol`` apply to the scaled problem.

    ``hessian``: exact (AD, the default), limited-memory (L-BFGS), or auto: limited-memory for a
    muscle-driven model started from a solution (the shipped reference, another job's solution),
    exact otherwise (standing, random, Winter's data and the speed continuation that follows them;
    the torque-driven model).  Measured (``gaitstudy bench gait``, ``make regress``, tests/ocp):
    L-BFGS fails from standing (3000 iterations at 0.5 m/s), ends random starts in poor minima, and
    from Winter's data reaches 0.40027 in 8 s at 60 points (exact 0.40635 in 52 s; 25-32 s since
    the permuting scaling is off, ``mumps_permuting_scaling``) but a poor minimum at 20 points
    (tracking 6.5 against 0.3); the torque-driven regression gait fails with it (1500 iterations).
    From a solution it is as fast or faster on tracking, asymmetry and small metabolic weights and
    reaches lower optima (TTA1 warm 0.73224 against 0.73797; 0.2-2.4 % lower in the five
    muscle-driven regression jobs), but it re-solves from an optimum in 317 iterations where exact
    needs under 100, and it fails the first step of a tracking + metabolic (weight 1) epsilon
    continuation.  So exact stays the default and auto is a study's choice.  Since second-order
    corrections are off (``max_soc``), exact is also the faster from a solution (``gaitstudy bench
    gait``: from the reference 87 against 194 iterations, 31 against 251 with WARM_START); L-BFGS still
    ends lower (from Winter's data 0.39802 against 0.40635).  These figures are at tol 1e-4, whose
    objectives are early stops (``tol`` below); at 1e-8 exact reaches 0.39518 from Winter's data.
    """

    hessian: str = "exact"
    # IPOPT's tol (its own default).  With 1e-4 IPOPT stops while the barrier still holds many bounded
    # variables (excitations, activations) off their bounds: at 60 points from Winter's data, coarse
    # mesh first, 0.40119 at 1e-4, 0.39581 at 1e-5, 0.39524 at 1e-6, 0.39518 at 1e-7 and 1e-8 (56, 60,
    # 72, 74, 74 iterations of the fine stage).  The other starts stopped 1-1.5 % high too: the chain
    # coarse first 0.40174 -> 0.39573, Winter's data direct 0.40635 -> 0.40025 (``gaitstudy bench gait``).
    tol: float = 1e-8
    constraint_tol: float = 1e-4
    max_iter: int = 3000
    mumps_pivot_order: int = 5  # METIS
    # MUMPS's permuting scaling before the ordering (IPOPT mumps_permuting_scaling; IPOPT's default 7,
    # automatic).  Off (0) the factor of the gait KKT matrix is half as large and a factorisation 5-20
    # times faster, on the same iterates (measured: 60 points from Winter's data, 218 -> 10.7 ms per
    # factorisation; 30 points, half cycle, from a random gait, 41.6 -> 8.8 ms).
    mumps_permuting_scaling: int = 0
    # MUMPS's working space beyond its own estimate, in % (IPOPT mumps_mem_percent; IPOPT's default
    # 1000).  At 100 the iterates are the same and an iteration is cheaper: IPOPT's system time in the
    # linear solves falls from 0.66 s to 0.02 s on the 60-point fine stage from Winter's data (122
    # iterations), and the default paths (Winter coarse first, the chain, from the reference, TTA1 warm,
    # two small subjects from the reference) took 26.2-28.1 s against 32.1-32.2 s, iteration for
    # iteration the same.  At 20 TTA1 warm took 84 iterations instead of 81.
    mumps_mem_percent: int = 100
    # MUMPS's scaling of the KKT matrix (IPOPT mumps_scaling, MUMPS ICNTL(8): 0 none, 1 diagonal, 7 and
    # 8 iterative row and column scaling, 8 the more rigorous, 77 automatic, IPOPT's default, the same
    # iterates as 7 here).  8 changes the pivots, so the iterates, at the same cost per iteration.
    # Measured at 60 points, tol 1e-8 (2026-12-17; iterations 77 -> 8): from Winter's data, coarse mesh
    # first, the reference subject 318 -> 301, 4.6 -> 3.4-3.5 s, seven subjects (1.55-1.95 m, 50-100
    # kg) 3823 -> 3379, the same optima; TTA1 from their able solutions 81 -> 69, 2.3-2.5 -> 1.9-2.0 s,
    # seven 640 -> 617; from the shipped reference 421 -> 400 (1.55/50 172 -> 151, 0.417499 ->
    # 0.417467); the chain from standing 4918 -> 5050, two of seven chains ending lower (1.80/75
    # 0.396072 -> 0.395181 in 677 -> 568 iterations, 9.5 -> 6.9 s; 1.90/90 0.506686 -> 0.500590).
    # Chapter V's random-start chains (30 points, half cycle, effort, Umberger, Houdijk, three seeds
    # each): the random-guess step 721-1053 -> 475-760 iterations for 8 of 9, every chain solved, optima
    # the same within 1.3e-4 except Houdijk seed 13, 1.39687 -> 1.39631.  Higher in two of the other
    # checks: TTA1 from standing 0.729019 -> 0.730421, TTA1 with asymmetry (0.001) warm 0.812977 ->
    # 0.812998.  0 (none) solved the chain in 27 % more iterations and ended one subject's Winter start
    # higher.
    mumps_scaling: int = 8
    # A constant constraint regularisation: IPOPT otherwise spends most factorisations on inertia
    # corrections (standing -> 0.5 m/s: 1247 -> 488 iterations, 53 -> 21 s).
    perturb_always_cd: bool = True
    # IPOPT's second-order corrections per rejected trial step (IPOPT's default 4).  Off (0), a solve
    # that starts near a solution takes full Newton steps instead of shortened corrected ones (measured:
    # the 60-point able gait from the shipped reference, 137 -> 87 iterations, and 31 with the warm-start
    # settings below; from Winter's data 584 -> 384; Umberger's W_reg 0 step of chapter V from its
    # stored S4 solution, 5 chains, 628-2391 iterations and one failure -> 199-1692, all solved).
    max_soc: int = 0
    print_level: int = 0
    # Warm starts (chapter V's epsilon steps, studies/random_starts.yaml): IPOPT's initial barrier
    # parameter and how far it moves the start into the interior of the bounds (bound_push, bound_frac);
    # None: IPOPT's defaults (0.1, 0.01, 0.01), which push a start from a nearby solution away from it;
    # a start at a solution fills WARM_START into the fields left None (ocp.continuation.warm_settings,
    # with the measurements).
    mu_init: Optional[float] = None
    bound_push: Optional[float] = None
    bound_frac: Optional[float] = None
    # The barrier update: None is IPOPT's default "monotone" (Fiacco-McCormick: mu is lowered only once
    # its barrier problem is solved); "adaptive" chooses mu every iteration.  Measured on chapter V's
    # unregularised steps (studies/random_starts.yaml): a warm monotone start at mu_init 1e-4 stalls there
    # at mu 1e-4 with the dual infeasibility near 1 (Umberger, W_reg 0, epsilon 0.003: 0 of 7 chains).
    mu_strategy: Optional[str] = None
    # The NLP's per-point derivative blocks as C, compiled once per machine and cached (ocp.point_blocks;
    # without a C compiler, the virtual machine).  Measured at 60 points: Hessian 7.3 -> 2.7 ms a call,
    # the Jacobian 3.3 -> 1.3 ms; the first compile of a model's blocks takes about 5 s (gcc -O1).
    compile: bool = True

    def for_start(self, guess, muscle_driven: bool) -> "SolverSettings":
        """The settings for a solve (or a speed continuation) that starts from ``guess`` (a guess kind
        or a trajectory): ``auto`` resolved to exact or limited-memory (class docstring)."""
        if self.hessian != "auto":
            return self
        cold = isinstance(guess, str) and guess in COLD_STARTS
        return replace(self, hessian="exact" if cold or not muscle_driven else "limited-memory")

    def ipopt_options(self) -> dict:
        if self.hessian == "auto":
            raise ValueError("hessian 'auto' is resolved per start (SolverSettings.for_start) first")
        options = {
            "ipopt.tol": self.tol,
            "ipopt.constr_viol_tol": self.constraint_tol,
            "ipopt.max_iter": self.max_iter,
            "ipopt.hessian_approximation": self.hessian,
            "ipopt.mumps_pivot_order": self.mumps_pivot_order,
            "ipopt.mumps_permuting_scaling": self.mumps_permuting_scaling,
            "ipopt.mumps_mem_percent": self.mumps_mem_percent,
            "ipopt.mumps_scaling": self.mumps_scaling,
            "ipopt.perturb_always_cd": "yes" if self.perturb_always_cd else "no",
            "ipopt.max_soc": self.max_soc,
            "ipopt.print_level": self.print_level,
            "ipopt.sb": "yes",
            "print_time": False,
        }
        for name in ("mu_init", "bound_push", "bound_frac", "mu_strategy"):
            if getattr(self, name) is not None:
                options[f"ipopt.{name}"] = getattr(self, name)
        return options


@dataclass(frozen=True)
class GaitProblem:
    """One predictive gait problem.

    nodes: collocation points per simulated interval (a full cycle, or half a cycle with left/right
    symmetry); duration_s: None for a free cycle duration within duration_bounds_s; weights: term ->
    weight; upper_bounds: term -> eps (constraint J_t <= eps); bounds: state or control name
    (layout.state_names / control_names) -> (lower, upper) replacing the model's bounds; effort_of:
    the effort term squares the excitations u (eq 3.2) or the activations a (eq 5.26, chapter V;
    muscle-driven models only).
    """

    nodes: int = 60
    scheme: str = "backward_euler"
    cycle: str = "full"
    speed_m_per_s: float = 1.325
    duration_s: Optional[float] = None
    duration_bounds_s: tuple = (0.4, 2.0)
    weights: dict = field(default_factory=lambda: {"tracking": 1.0, "effort": 10.0})
    upper_bounds: dict = field(default_factory=dict)
    bounds: dict = field(default_factory=dict)
    metabolic_model: str = "umberger"
    metabolic_per: str = "distance"
    metabolic_epsilon: float = 1e-2
    effort_of: str = "excitations"
    solver: SolverSettings = field(default_factory=SolverSettings)

    def __post_init__(self) -> None:
        if self.scheme not in SCHEMES:
            raise ProblemError(f"problem field 'scheme' must be one of {SCHEMES}, got {self.scheme!r}")
        if self.cycle not in CYCLES:
            raise ProblemError(f"problem field 'cycle' must be one of {CYCLES}, got {self.cycle!r}")
        if self.solver.hessian not in HESSIANS:
            raise ProblemError(f"problem field 'solver.hessian' must be one of {HESSIANS}")
        if self.nodes < 4:
            raise ProblemError(f"problem field 'nodes' must be at least 4, got {self.nodes}")
        for name in list(self.weights) + list(self.upper_bounds):
            if name not in TERMS:
                raise ProblemError(f"unknown objective term {name!r}; choose from {TERMS}")
        if "asymmetry" in self.terms and (self.cycle != "full" or self.nodes % 2):
            raise ProblemError("the 'asymmetry' term needs a full cycle with an even number of nodes")
        lo, hi = self.duration_bounds_s
        if not 0 < lo < hi:
            raise ProblemError(f"problem field 'duration_bounds_s' must satisfy 0 < min < max, got {(lo, hi)}")
        if self.metabolic_model not in METABOLIC_MODELS:
            raise ProblemError(f"problem field 'metabolic_model' must be one of {METABOLIC_MODELS}")
        if self.metabolic_per not in METABOLIC_PER:
            raise ProblemError(f"problem field 'metabolic_per' must be one of {METABOLIC_PER}")
        if self.effort_of not in EFFORT_OF:
            raise ProblemError(f"problem field 'effort_of' must be one of {EFFORT_OF}")
        if self.speed_m_per_s < 0:
            raise ProblemError("problem field 'speed_m_per_s' must be non-negative")

    @property
    def terms(self) -> tuple[str, ...]:
        """Terms present in the NLP (weighted or constrained), in TERMS order."""
        return tuple(t for t in TERMS if t in self.weights or t in self.upper_bounds)

    @property
    def constrained_terms(self) -> tuple[str, ...]:
        return tuple(t for t in TERMS if t in self.upper_bounds)

    def structure_key(self) -> tuple:
        """What fixes the built NLP and its solver (numbers that are NLP parameters are left out)."""
        metabolic = ((self.metabolic_model, self.metabolic_per, self.metabolic_epsilon)
                     if "metabolic" in self.terms else None)
        effort = self.effort_of if "effort" in self.terms else None
        return (self.nodes, self.scheme, self.cycle, self.duration_s is None, self.terms,
                self.constrained_terms, metabolic, effort, self.solver)
