"""``gaitstudy bench stochastic``: the stochastic swing-up of section 6.3 (60 nodes, midpoint, one
shared PD feedback, Gaussian noise of SD 1 rad/s^2, noise seed 0) at N_s = 20, 50 and 100 episodes.

Every size starts from the same point: the deterministic optimum (29.10 (N m)^2) in every episode
and K = 0, straight to sigma = 1 (no continuation), so the rows differ only in N_s.  Columns: NLP
variables and constraints, build s (symbolic NLP, exact-Hessian IPOPT set up), IPOPT iterations,
solve s, ms per iteration, objective (N m)^2.  The last row gives the exponents b of time ~ N_s^b
fitted by least squares in log-log to the build time, the solve time and the time per iteration
(iteration counts differ between sizes, the time per iteration is the cost of one Newton step).
Then the noisy gait of section 6.5 against the number of half cycles (:mod:`.noisy_gait`).
"""

from __future__ import annotations

import time

import numpy as np

from ..ocp.stochastic import sample_noise
from ..tasks.options import parse
from ..tasks.options.pendulum import SwingupOptions
from ..tasks.pendulum import swingup_guess, swingup_nlp
from . import noisy_gait

EPISODES = (20, 50, 100)
SIGMA_RAD_PER_S2 = 1.0


def _deterministic_start():
    opts = parse(SwingupOptions, {"sigma": 0.0})
    nlp = swingup_nlp(opts)
    sol = nlp.solve(nlp.pack(*swingup_guess(opts, nlp, "swing", 0)), np.zeros((1, nlp.N - 1, 1)))
    return sol.X[:, :, 0], sol.U0


def run() -> list[dict]:
    X, U0 = _deterministic_start()
    rows = []
    for n in EPISODES:
        opts = parse(SwingupOptions, {"sigma": SIGMA_RAD_PER_S2, "episodes": n})
        start = time.perf_counter()
        nlp = swingup_nlp.__wrapped__(opts)  # a fresh build, not the task's cache
        build = time.perf_counter() - start
        noise = SIGMA_RAD_PER_S2 * sample_noise(0, n, nlp.N - 1, 1, "gaussian")
        sol = nlp.solve(nlp.pack(np.repeat(X[:, :, None], n, axis=2), U0, np.zeros(nlp.nk)), noise)
        rows.append({"problem": "swing-up", "episodes": n, "variables": nlp.size, "constraints": nlp.n_constraints, "build s": build,
                     "status": sol.status, "iterations": sol.iterations, "solve s": sol.wall_time_s,
                     "ms per iteration": 1e3 * sol.wall_time_s / max(sol.iterations, 1),
                     "objective": sol.objective})
    logn = np.log([r["episodes"] for r in rows])
    fit = {key: float(np.polyfit(logn, np.log([r[key] for r in rows]), 1)[0])
           for key in ("build s", "solve s", "ms per iteration")}
    rows.append({"problem": "swing-up", "episodes": "exponent b (time ~ N_s^b)", **fit})
    return rows + noisy_gait.rows()
