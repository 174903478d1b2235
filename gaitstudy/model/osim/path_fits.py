"""Polynomial approximations of muscle-tendon lengths (dissertation eq. 4.11, as in PredSim):
l_m(theta) = sum_k c_k prod_j theta_j^(e_kj) over the coordinates theta the muscle spans, every
monomial of total order up to p; the moment arms are r_mj = -dl_m/dtheta_j, the analytic derivative
of the same polynomial.

Fitting (`fit_paths`), per muscle:

- samples: states uniform in the fit ranges (the model file's coordinate ranges unless
  `FitSettings.ranges` overrides them), from one seeded generator; the true lengths and moment arms
  come from `paths` (OpenSim's geometry, conditional points included; moment arms exact by AD). A
  muscle uses the first n of the shared states, n = clip(samples_per_term * (number of monomials at
  max_order), min_samples, max_samples) (2000 for up to 3 coordinates, 2860 for 4 by default);
- the coefficients solve one linear least-squares problem in lengths and moment arms together
  (PredSim's joint fit): rows [A; dA/dtheta_1; ...] c = [l; -r_1; ...], all in metres. It is solved
  in centred, scaled variables u = (theta - centre) / half-width (columns scaled to unit norm, one
  Gram matrix for all orders, Cholesky per order) and the result is expanded exactly into monomials
  of theta;
- the order is the smallest p = min_order ... max_order (1 ... 9) whose fit meets, on *held-out*
  states (a second seeded draw, `check_samples` = 5000 states), the length criteria of the brief, both:
  RMS length error < 5 % of the muscle's length scale, and < 3 mm (PredSim's). The length scale is
  the smaller of the length range (max - min) and the mean length over the held-out states, so the
  relative bound is the stricter of the two readings of "5 %" for every muscle; and PredSim's
  moment-arm criterion: the RMS moment-arm error of every spanned coordinate <= 3 mm
  (`rms_moment_arm_m`; None switches it off). If no order meets all, the order with the smallest
  max(length RMS / length bound, moment-arm RMS / moment-arm bound) is kept and the fit's
  `meets_length_criteria` / `meets_moment_arm_criterion` say which failed;
- the errors stored with a fit are the held-out ones: length RMS and max, moment-arm RMS (the
  largest per-coordinate RMS) and max over all states and spanned coordinates. `conditional_jump_m`
  is the largest jump of the true length at a ConditionalPathPoint switch inside the fit ranges (a
  polynomial cannot follow a jump; with the file's ranges iliacus and psoas jump by about 3 cm at
  hip flexion 45 deg and -90 deg and cannot meet the 3 mm length criterion).

Fits are plain data (`MusclePathFit`, `PathFits`), stored once per model file by `load_or_fit`
as JSON in `codegen.cache_directory("path_fits")`, keyed by the file's sha256 and a hash of the
fitting settings and `FIT_VERSION`.

Run ``python -m gaitstudy.model.osim.path_fits MODEL.osim`` to print the fit report.
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import os
import sys
import tempfile
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Mapping, Sequence

import casadi as ca
import numpy as np
import scipy.linalg

from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim import paths
from gaitstudy.model.osim.elements import OsimModel

FIT_VERSION = "path-fits-1"
JUMP_STATES = 100  # fitting states at which the conditional points' length jumps are measured


@dataclass(frozen=True)
class FitSettings:
    """How `fit_paths` samples and chooses orders (all part of the cache key)."""

    min_order: int = 1
    max_order: int = 9
    min_samples: int = 2000
    max_samples: int = 5000
    samples_per_term: float = 4.0  # states per monomial at max_order, before the clip above
    check_samples: int = 5000  # held-out states (the same for every muscle)
    rms_relative: float = 0.05  # RMS length error / min(length range, mean length), held-out states
    rms_absolute_m: float = 0.003
    # PredSim's moment-arm criterion: the largest per-coordinate RMS moment-arm error (None: off)
    rms_moment_arm_m: float | None = 0.003
    fit_moment_arms: bool = True  # joint least squares in lengths and moment arms
    seed: int = 20100101
    # (coordinate, low, high) replacing the model file's range of that coordinate for sampling
    ranges: tuple[tuple[str, float, float], ...] = ()


@dataclass(frozen=True)
class MusclePathFit:
    """l(theta) = sum_k coefficients[k] * prod_j theta_j ** exponents[k][j], theta the values of
    `coordinates` (model order). Errors are on held-out samples, in metres."""

    muscle: str
    coordinates: tuple[str, ...]
    exponents: tuple[tuple[int, ...], ...]
    coefficients: tuple[float, ...]
    order: int
    rms_length_m: float
    max_length_m: float
    rms_moment_arm_m: float  # the largest per-coordinate RMS
    max_moment_arm_m: float
    length_range_m: float  # max - min true length over the held-out samples
    mean_length_m: float  # mean true length over the held-out samples
    conditional_jump_m: float  # largest length jump at a conditional point's switch in the ranges
    n_samples: int  # fitting states
    meets_length_criteria: bool  # RMS < rms_relative * min(range, mean) and RMS < rms_absolute_m
    meets_moment_arm_criterion: bool  # rms_moment_arm_m <= settings.rms_moment_arm_m (or no criterion)


@dataclass(frozen=True)
class PathFits:
    """The fits of a model's muscles (model order), the model file's sha256, the model's coordinate
    names (the q that `length_and_moment_arms` takes by default), the ranges the samples covered
    (coordinate, low, high) and the settings."""

    fits: tuple[MusclePathFit, ...]
    model_sha256: str
    model_coordinates: tuple[str, ...]
    ranges: tuple[tuple[str, float, float], ...]
    settings: FitSettings
    version: str = FIT_VERSION
    fit_seconds: float = 0.0

    def muscle_names(self) -> tuple[str, ...]:
        return tuple(f.muscle for f in self.fits)

    def fit(self, muscle: str) -> MusclePathFit:
        for f in self.fits:
            if f.muscle == muscle:
                return f
        raise KeyError(muscle)


# ----------------------------------------------------------------------------- monomials

@lru_cache(maxsize=None)
def monomial_exponents(n_vars: int, order: int) -> tuple[tuple[int, ...], ...]:
    """All exponent tuples of total order <= `order` in `n_vars` variables, by total order, then
    lexicographically descending (so the order-p list starts with the order-(p-1) list)."""
    def compositions(total: int, n: int):
        if n == 1:
            yield (total,)
            return
        for first in range(total, -1, -1):
            for rest in compositions(total - first, n - 1):
                yield (first, *rest)

    return tuple(e for total in range(order + 1) for e in compositions(total, n_vars))


def _structure(exponents: Sequence[Sequence[int]]):
    """(e, parent, variable, lowered) of an exponent list (T x d array e): monomial k is monomial
    parent[k] times variable variable[k] (-1, -1 for the constant) and, per variable j, e_k - 1_j is
    monomial lowered[j, k] (0 where e_kj = 0, where the derivative's factor e_kj is 0 anyway). The
    list must be closed under lowering an exponent (as `monomial_exponents` is)."""
    return _structure_cached(tuple(tuple(int(v) for v in e) for e in exponents))


@lru_cache(maxsize=256)
def _structure_cached(exponents: tuple[tuple[int, ...], ...]):
    e = np.asarray(exponents, dtype=int).reshape(len(exponents), -1)
    position = {tuple(row): i for i, row in enumerate(e.tolist())}
    n_terms, d = e.shape
    parent, variable = np.full(n_terms, -1), np.full(n_terms, -1)
    lowered = np.zeros((d, n_terms), dtype=int)
    for k, row in enumerate(e.tolist()):
        for j in range(d):
            if row[j] > 0:
                low = tuple(row[:j] + [row[j] - 1] + row[j + 1:])
                if low not in position:
                    raise ValueError(f"exponent list not closed: {tuple(row)} without {low}")
                lowered[j, k] = position[low]
                if variable[k] < 0:
                    parent[k], variable[k] = position[low], j
        if variable[k] < 0 and any(row):
            raise ValueError("bad exponent list")
    return e, parent, variable, lowered


def monomial_matrix(theta: np.ndarray, exponents: Sequence[Sequence[int]]) -> np.ndarray:
    """A (n x T), A[i, k] = prod_j theta[i, j] ** e_kj, one column product per monomial (the
    exponent list must be closed under lowering an exponent, as `monomial_exponents` is, and list
    every monomial after the ones it is built from)."""
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    e, parent, variable, _ = _structure(exponents)
    a = np.empty((theta.shape[0], e.shape[0]))
    for k in range(e.shape[0]):
        if parent[k] < 0:
            a[:, k] = 1.0
        else:
            if parent[k] >= k:
                raise ValueError("a monomial is listed before its factor")
            np.multiply(a[:, parent[k]], theta[:, variable[k]], out=a[:, k])
    return a


def design_matrices(theta: np.ndarray, exponents: Sequence[Sequence[int]]) -> tuple[np.ndarray, np.ndarray]:
    """A (n x T) from `monomial_matrix` and dA (d x n x T) its derivatives with respect to theta_j:
    d/dtheta_j theta^e = e_j theta^(e - 1_j)."""
    a = monomial_matrix(theta, exponents)
    e, _, _, lowered = _structure(exponents)
    return a, np.stack([a[:, lowered[j]] * e[:, j] for j in range(e.shape[1])]) if e.shape[1] \
        else np.zeros((0, a.shape[0], a.shape[1]))


def shift_exponents(exponents: Sequence[tuple[int, ...]], coefficients, center, half) -> np.ndarray:
    """Coefficients in theta of the polynomial sum_k c_k prod_j u_j^e_kj, u_j = (theta_j - center_j)
    / half_j, on the same exponent list (closed under lowering exponents): binomial expansion of
    each factor ((theta_j - center_j) / half_j)^e."""
    position = {tuple(e): i for i, e in enumerate(exponents)}
    out = np.zeros(len(exponents))
    for e, c in zip(exponents, coefficients):
        if c == 0.0:
            continue
        terms = {(): float(c)}  # partial exponent tuple -> coefficient
        for j, ej in enumerate(e):
            expanded = [(a, math.comb(ej, a) * (-center[j]) ** (ej - a) / half[j] ** ej) for a in range(ej + 1)]
            terms = {(*key, a): value * factor for key, value in terms.items() for a, factor in expanded}
        for key, value in terms.items():
            out[position[key]] += value
    return out


# ----------------------------------------------------------------------------- fitting

def file_sha256(path: str | os.PathLike) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def fit_ranges(model: OsimModel, settings: FitSettings) -> dict[str, tuple[float, float]]:
    """Coordinate -> (low, high): the file's range unless `settings.ranges` overrides it."""
    ranges = {c.name: (float(c.range[0]), float(c.range[1])) for c in model.coordinates()}
    for name, low, high in settings.ranges:
        if name not in ranges:
            raise ValueError(f"range override for unknown coordinate {name}")
        if not low < high:
            raise ValueError(f"range override for {name}: {low} >= {high}")
        ranges[name] = (float(low), float(high))
    return ranges


def sample_count(settings: FitSettings, n_coordinates: int) -> int:
    terms = len(monomial_exponents(n_coordinates, settings.max_order))
    wanted = math.ceil(settings.samples_per_term * terms)
    return int(min(max(wanted, settings.min_samples), settings.max_samples))


def _sample(rng: np.random.Generator, model: OsimModel, names: Sequence[str],
            ranges: Mapping[str, tuple[float, float]], n: int) -> np.ndarray:
    """n states (n x nq): the named coordinates uniform in their ranges, the rest at default."""
    coords = model.coordinates()
    q = np.tile([c.default for c in coords], (n, 1)).astype(float)
    for j, c in enumerate(coords):
        if c.name in names:
            low, high = ranges[c.name]
            q[:, j] = rng.uniform(low, high, n)
    return q


def _errors(a, exponents, half, c, lengths, slopes) -> tuple[float, float, float, float]:
    """(length RMS, length max, largest per-coordinate moment-arm RMS, moment-arm max), metres, of
    the polynomial c in u = (theta - centre) / half, a its monomials (n x k) at the states;
    dl/dtheta_j = sum_k c_k e_kj / half_j u^(e_k - 1_j), a combination of the same monomials."""
    e, _, _, lowered = _structure(exponents)
    combos = np.zeros((c.size, 1 + e.shape[1]))
    combos[:, 0] = c
    for j in range(e.shape[1]):
        np.add.at(combos[:, 1 + j], lowered[j], c * e[:, j] / half[j])
    values = a @ combos
    length_error = values[:, 0] - lengths
    arm_error = values[:, 1:] - slopes  # n x d (both are dl/dtheta; the sign cancels)
    if not arm_error.size:
        return float(np.sqrt(np.mean(length_error ** 2))), float(np.max(np.abs(length_error))), 0.0, 0.0
    return (float(np.sqrt(np.mean(length_error ** 2))), float(np.max(np.abs(length_error))),
            float(np.max(np.sqrt(np.mean(arm_error ** 2, axis=0)))), float(np.max(np.abs(arm_error))))


class _LeastSquares:
    """min |L c - b| for every leading block of columns (the monomials up to each order) of
    L = [A; dA_1 / h_1; ...], b = [l; dl/dtheta_1; ...], A the monomials of u = (theta - centre) / h
    (or L = A, b = l). One Gram matrix serves all orders; since dA_j = A[:, lowered_j] e_j, it is
    A^T A plus gathered, scaled copies of it. Columns are scaled to unit norm and each block is
    solved by Cholesky (or by an eigenvalue cut-off if a block is numerically singular)."""

    def __init__(self, a: np.ndarray, exponents, half: np.ndarray, lengths: np.ndarray,
                 slopes: np.ndarray | None):
        gram = a.T @ a
        moment = a.T @ lengths
        if slopes is not None:
            e, _, _, lowered = _structure(exponents)
            base, base_moment = gram.copy(), a.T @ slopes  # T x d
            for j in range(e.shape[1]):
                w = e[:, j] / half[j]
                gram += (w[:, None] * w[None, :]) * base[np.ix_(lowered[j], lowered[j])]
                moment += w * base_moment[lowered[j], j]
        scale = np.sqrt(np.diag(gram))
        scale[scale == 0.0] = 1.0
        self.scale = scale
        self.gram = gram / scale[:, None] / scale[None, :]
        self.moment = moment / scale

    def solve(self, k: int) -> np.ndarray:
        gram, moment = self.gram[:k, :k], self.moment[:k]
        try:
            factor = scipy.linalg.cho_factor(gram, check_finite=False)
            c = scipy.linalg.cho_solve(factor, moment, check_finite=False)
        except np.linalg.LinAlgError:
            values, vectors = np.linalg.eigh(gram)
            keep = values > values[-1] * 1e-13
            c = vectors[:, keep] @ ((vectors[:, keep].T @ moment) / values[keep])
        return c / self.scale[:k]


def fit_muscle(name: str, coordinates: Sequence[str], ranges: Sequence[tuple[float, float]],
               theta, lengths, moment_arms, theta_check, lengths_check, moment_arms_check,
               settings: FitSettings, conditional_jump_m: float = 0.0) -> MusclePathFit:
    """The lowest-order fit meeting the criteria on the held-out data (`*_check`); theta (n x d)
    the spanned coordinates' values, moment_arms (n x d) = -dl/dtheta, `ranges` the coordinates'
    fit ranges. The least squares run in the centred, scaled u = (theta - centre) / half-width (a
    well-conditioned basis); the chosen coefficients are then expanded into monomials of theta."""
    d = len(coordinates)
    center = np.array([(lo + hi) / 2 for lo, hi in ranges])
    half = np.array([(hi - lo) / 2 for lo, hi in ranges])
    exponents_all = monomial_exponents(d, settings.max_order)
    u, u_check = (np.asarray(theta) - center) / half, (np.asarray(theta_check) - center) / half
    a_all = monomial_matrix(u, exponents_all)
    a_chk = monomial_matrix(u_check, exponents_all)
    slopes, slopes_check = -np.asarray(moment_arms), -np.asarray(moment_arms_check)
    system = _LeastSquares(a_all, exponents_all, half, np.asarray(lengths),
                           slopes if settings.fit_moment_arms and d else None)
    span = float(np.max(lengths_check) - np.min(lengths_check))
    mean = float(np.mean(lengths_check))
    length_bound = min(settings.rms_relative * min(span, mean), settings.rms_absolute_m)
    arm_bound = settings.rms_moment_arm_m
    best = None
    for order in range(settings.min_order, settings.max_order + 1):
        k = len(monomial_exponents(d, order))
        c = system.solve(k)
        errors = _errors(a_chk[:, :k], exponents_all[:k], half, c, lengths_check, slopes_check)
        length_ok = errors[0] < length_bound
        arm_ok = arm_bound is None or errors[2] <= arm_bound
        score = max(errors[0] / length_bound, errors[2] / arm_bound if arm_bound else 0.0)
        candidate = (score, order, k, c, errors, length_ok, arm_ok)
        if length_ok and arm_ok:
            best = candidate
            break
        if best is None or score < best[0]:
            best = candidate
    _, order, k, c, errors, length_ok, arm_ok = best
    exponents = exponents_all[:k]
    coefficients = shift_exponents(exponents, c, center, half)
    return MusclePathFit(muscle=name, coordinates=tuple(coordinates), exponents=tuple(exponents),
                         coefficients=tuple(float(v) for v in coefficients), order=order,
                         rms_length_m=errors[0], max_length_m=errors[1], rms_moment_arm_m=errors[2],
                         max_moment_arm_m=errors[3], length_range_m=span, mean_length_m=mean,
                         conditional_jump_m=float(conditional_jump_m), n_samples=int(np.shape(theta)[0]),
                         meets_length_criteria=bool(length_ok), meets_moment_arm_criterion=bool(arm_ok))


def fit_paths(model: OsimModel, settings: FitSettings | None = None, muscles: Sequence[str] | None = None,
              seed: int | None = None, model_sha256: str | None = None) -> PathFits:
    """Fit every muscle (or the named ones, model order kept) of `model`. `seed` overrides
    `settings.seed`; `model_sha256` defaults to the sha256 of the file `model.path`."""
    start = time.perf_counter()
    settings = settings or FitSettings()
    if seed is not None:
        settings = dataclasses.replace(settings, seed=int(seed))
    chosen = [m for m in model.muscles if muscles is None or m.name in set(muscles)]
    if muscles is not None and len(chosen) != len(set(muscles)):
        raise ValueError(f"unknown muscles: {sorted(set(muscles) - {m.name for m in chosen})}")
    spanned = {m.name: paths.spanned_coordinates(model, m) for m in chosen}
    needed = {n for names in spanned.values() for n in names}
    ranges = fit_ranges(model, settings)
    counts = {m.name: sample_count(settings, len(spanned[m.name])) for m in chosen}
    n_states = max(counts.values())
    fit_rng, check_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(settings.seed).spawn(2))
    q_fit = _sample(fit_rng, model, sorted(needed), ranges, n_states)
    q_check = _sample(check_rng, model, sorted(needed), ranges, settings.check_samples)
    # the geometry on the model with every coordinate no chosen muscle spans welded at its default
    # (the lengths do not depend on them; a smaller expression evaluates faster)
    reduced = kin.fix_coordinates(model, {c.name: c.default for c in model.coordinates() if c.name not in needed})
    rows = kin.select_rows(model, kin.coordinate_names(reduced))
    names = tuple(m.name for m in chosen)
    l_fit, r_fit = paths.lengths_and_moment_arms(reduced, q_fit[:, rows], names)
    l_chk, r_chk = paths.lengths_and_moment_arms(reduced, q_check[:, rows], names)
    reduced_index = {n: i for i, n in enumerate(kin.coordinate_names(reduced))}
    model_index = {n: i for i, n in enumerate(kin.coordinate_names(model))}
    reduced_muscles = {m.name: m for m in reduced.muscles}
    fits = []
    for i, muscle in enumerate(chosen):
        coords = spanned[muscle.name]
        n = counts[muscle.name]
        cols_q = [model_index[c] for c in coords]
        cols_r = [reduced_index[c] for c in coords]
        jumps = paths.conditional_jumps(reduced, reduced_muscles[muscle.name], q_fit[:JUMP_STATES, rows], ranges)
        fits.append(fit_muscle(muscle.name, coords, [ranges[c] for c in coords],
                               q_fit[:n, cols_q], l_fit[:n, i], r_fit[:n, i][:, cols_r],
                               q_check[:, cols_q], l_chk[:, i], r_chk[:, i][:, cols_r], settings,
                               conditional_jump_m=float(np.max(jumps))))
    if model_sha256 is None:
        model_sha256 = file_sha256(model.path) if Path(model.path).is_file() else ""
    used = tuple((c, *ranges[c]) for c in kin.coordinate_names(model) if c in needed)
    return PathFits(fits=tuple(fits), model_sha256=model_sha256, model_coordinates=kin.coordinate_names(model),
                    ranges=used, settings=settings, version=FIT_VERSION,
                    fit_seconds=time.perf_counter() - start)


# ----------------------------------------------------------------------------- evaluation

def evaluate_fit(fit: MusclePathFit, theta) -> tuple[np.ndarray, np.ndarray]:
    """numpy: lengths (n) and moment arms -dl/dtheta (n x d) at theta (n x d, the fit's
    coordinates)."""
    a = monomial_matrix(np.atleast_2d(np.asarray(theta, dtype=float)), fit.exponents)
    values = a @ np.column_stack([np.asarray(fit.coefficients), _derivative_coefficients(fit).T])
    return values[:, 0], -values[:, 1:]


def fitted_lengths_and_moment_arms(fits: PathFits, q) -> tuple[np.ndarray, np.ndarray]:
    """numpy: lengths (N x M) and moment arms (N x M x nq) at the states q (N x nq, in
    `fits.model_coordinates` order)."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    index = {n: i for i, n in enumerate(fits.model_coordinates)}
    lengths = np.empty((q.shape[0], len(fits.fits)))
    arms = np.zeros((q.shape[0], len(fits.fits), q.shape[1]))
    for m, fit in enumerate(fits.fits):
        cols = [index[c] for c in fit.coordinates]
        lengths[:, m], arms[:, m][:, cols] = evaluate_fit(fit, q[:, cols])
    return lengths, arms


def _monomials(values, exponents: Sequence[tuple[int, ...]]):
    """The column of monomials prod_j values_j^e_j (CasADi), one multiplication each: a monomial of
    order p is a monomial of order p - 1 (earlier in the graded list) times one variable."""
    position = {tuple(e): i for i, e in enumerate(exponents)}
    order = max((sum(e) for e in exponents), default=0)
    column = ca.SX.ones(1) if not isinstance(values, ca.MX) else ca.MX.ones(1)
    for p in range(1, order + 1):
        members = [i for i, e in enumerate(exponents) if sum(e) == p]
        parents, variables = [], []
        for i in members:
            e = exponents[i]
            j = next(j for j, ej in enumerate(e) if ej > 0)
            parents.append(position[(*e[:j], e[j] - 1, *e[j + 1:])])
            variables.append(j)
        column = ca.vertcat(column, column[parents, 0] * values[variables, 0])
    return column


def _derivative_coefficients(fit: MusclePathFit) -> np.ndarray:
    """D (d x T) with dl/dtheta_j = D[j] . monomials: d/dtheta_j of c_e theta^e is c_e e_j theta^(e - 1_j),
    and e - 1_j is on the (closed) exponent list."""
    position = {tuple(e): i for i, e in enumerate(fit.exponents)}
    out = np.zeros((len(fit.coordinates), len(fit.exponents)))
    for e, c in zip(fit.exponents, fit.coefficients):
        for j, ej in enumerate(e):
            if ej > 0:
                out[j, position[(*e[:j], ej - 1, *e[j + 1:])]] += c * ej
    return out


def _sparse_row(values: np.ndarray) -> ca.DM:
    """A 1 x n DM holding only the nonzero entries (so products skip the zeros)."""
    columns = np.flatnonzero(values)
    return ca.DM(ca.Sparsity.triplet(1, values.size, [0] * columns.size, columns.tolist()), values[columns].tolist())


@lru_cache(maxsize=8)
def fits_function(fits: PathFits, coordinate_names: tuple[str, ...] | None = None,
                  fixed: tuple[tuple[str, float], ...] = ()) -> ca.Function:
    """SX Function q -> (l (M), R (M x nq)), R = -dl/dq (sparse: zero where a muscle does not span
    a coordinate), q the values of `coordinate_names` (default `fits.model_coordinates`); spanned
    coordinates not in q take the values in `fixed`."""
    names = tuple(coordinate_names) if coordinate_names is not None else fits.model_coordinates
    fixed_values = dict(fixed)
    index = {n: i for i, n in enumerate(names)}
    q = ca.SX.sym("q", len(names))
    lengths = []
    rows, cols, entries = [], [], []
    for m, fit in enumerate(fits.fits):
        values = []
        for c in fit.coordinates:
            if c in index:
                values.append(q[index[c]])
            elif c in fixed_values:
                values.append(ca.SX(float(fixed_values[c])))
            else:
                raise ValueError(f"muscle {fit.muscle} spans {c}, which is neither in q nor fixed")
        column = _monomials(ca.vertcat(*values) if values else ca.SX(0, 1), fit.exponents)
        lengths.append(ca.mtimes(_sparse_row(np.asarray(fit.coefficients)), column))
        slopes = _derivative_coefficients(fit)
        for j, c in enumerate(fit.coordinates):
            if c in index:
                rows.append(m)
                cols.append(index[c])
                entries.append(-ca.mtimes(_sparse_row(slopes[j]), column))
    arms = ca.SX(len(fits.fits), len(names))  # structurally zero where a muscle spans no coordinate
    for row, col, entry in zip(rows, cols, entries):
        arms[row, col] = entry
    return ca.Function("muscle_path_fits", [q], [ca.vertcat(*lengths), arms], ["q"], ["l", "R"])


def length_and_moment_arms(fits: PathFits, q, coordinate_names: Sequence[str] | None = None,
                           fixed: Mapping[str, float] | None = None):
    """CasADi: the M fitted lengths (M x 1) and the moment-arm matrix R = -dl/dq (M x nq) at q, a
    column (SX, MX or DM; anything else becomes a DM) whose entries are the values of
    `coordinate_names` (default `fits.model_coordinates`). A spanned coordinate that q lacks must be
    in `fixed` (name -> value), e.g. a locked coordinate of a reduced model. R is the analytic
    derivative of the monomials (no AD), so q may be any expression; SX in gives SX out (the
    polynomials inlined), MX in gives a call of `fits_function`."""
    names = tuple(coordinate_names) if coordinate_names is not None else fits.model_coordinates
    q = kin.as_casadi(q)
    if q.numel() != len(names):
        raise ValueError(f"q has {q.numel()} entries, {len(names)} coordinate names")
    function = fits_function(fits, names, tuple(sorted((k, float(v)) for k, v in (fixed or {}).items())))
    lengths, arms = function(ca.vec(q))
    return lengths, arms


# ----------------------------------------------------------------------------- storage

def settings_key(settings: FitSettings) -> str:
    text = json.dumps({"version": FIT_VERSION, "settings": dataclasses.asdict(settings)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def fits_to_json(fits: PathFits) -> str:
    return json.dumps(dataclasses.asdict(fits), indent=1)


def _tuple(value, item=lambda v: v):
    if not isinstance(value, list):
        raise ValueError(f"expected a list, got {type(value).__name__}")
    return tuple(item(v) for v in value)


def _number(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"expected a finite number, got {value!r}")
    return float(value)


def _int(value) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"expected an integer, got {value!r}")
    return value


def _str(value) -> str:
    if not isinstance(value, str):
        raise ValueError(f"expected a string, got {value!r}")
    return value


def _bool(value) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"expected true/false, got {value!r}")
    return value


def _fields(data, cls) -> dict:
    names = {f.name for f in dataclasses.fields(cls)}
    if not isinstance(data, dict) or set(data) != names:
        raise ValueError(f"{cls.__name__}: fields {sorted(data) if isinstance(data, dict) else data!r}, "
                         f"expected {sorted(names)}")
    return data


def _range(value) -> tuple[str, float, float]:
    name, low, high = _tuple(value)
    return _str(name), _number(low), _number(high)


def fits_from_json(text: str) -> PathFits:
    """Parse and check (every field, its type, and each fit's consistency); ValueError if anything
    is off."""
    data = _fields(json.loads(text), PathFits)
    s = _fields(data["settings"], FitSettings)
    settings = FitSettings(min_order=_int(s["min_order"]), max_order=_int(s["max_order"]), min_samples=_int(s["min_samples"]),
                           max_samples=_int(s["max_samples"]), samples_per_term=_number(s["samples_per_term"]),
                           check_samples=_int(s["check_samples"]),
                           rms_relative=_number(s["rms_relative"]), rms_absolute_m=_number(s["rms_absolute_m"]),
                           rms_moment_arm_m=None if s["rms_moment_arm_m"] is None else _number(s["rms_moment_arm_m"]),
                           fit_moment_arms=_bool(s["fit_moment_arms"]), seed=_int(s["seed"]),
                           ranges=_tuple(s["ranges"], _range))
    fits = []
    for f in _tuple(data["fits"]):
        f = _fields(f, MusclePathFit)
        fit = MusclePathFit(
            muscle=_str(f["muscle"]), coordinates=_tuple(f["coordinates"], _str),
            exponents=_tuple(f["exponents"], lambda e: _tuple(e, _int)),
            coefficients=_tuple(f["coefficients"], _number), order=_int(f["order"]),
            rms_length_m=_number(f["rms_length_m"]), max_length_m=_number(f["max_length_m"]),
            rms_moment_arm_m=_number(f["rms_moment_arm_m"]), max_moment_arm_m=_number(f["max_moment_arm_m"]),
            length_range_m=_number(f["length_range_m"]), mean_length_m=_number(f["mean_length_m"]),
            conditional_jump_m=_number(f["conditional_jump_m"]),
            n_samples=_int(f["n_samples"]), meets_length_criteria=_bool(f["meets_length_criteria"]),
            meets_moment_arm_criterion=_bool(f["meets_moment_arm_criterion"]))
        if (fit.exponents != monomial_exponents(len(fit.coordinates), fit.order)
                or len(fit.coefficients) != len(fit.exponents)):
            raise ValueError(f"fit of {fit.muscle}: exponents or coefficients do not match order {fit.order}")
        fits.append(fit)
    out = PathFits(fits=tuple(fits), model_sha256=_str(data["model_sha256"]),
                   model_coordinates=_tuple(data["model_coordinates"], _str),
                   ranges=_tuple(data["ranges"], _range), settings=settings, version=_str(data["version"]),
                   fit_seconds=_number(data["fit_seconds"]))
    known = set(out.model_coordinates)
    if any(c not in known for f in out.fits for c in f.coordinates):
        raise ValueError("a fit uses a coordinate the model does not have")
    return out


def save_fits(fits: PathFits, path: str | os.PathLike) -> None:
    """Write atomically (a temporary file in the same folder, then os.replace)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(handle, "w") as stream:
            stream.write(fits_to_json(fits))
        os.chmod(temporary, 0o644)  # mkstemp makes it private; a cache entry is for every reader
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def load_fits(path: str | os.PathLike) -> PathFits:
    return fits_from_json(Path(path).read_text())


def cache_path(model_path: str | os.PathLike, settings: FitSettings | None = None,
               cache: str | os.PathLike | None = None, model_sha256: str | None = None) -> Path:
    from gaitstudy.model.codegen import cache_directory
    settings = settings or FitSettings()
    sha = model_sha256 or file_sha256(model_path)
    folder = Path(cache) if cache is not None else cache_directory("path_fits")
    return folder / f"{sha}_{settings_key(settings)}.json"


def load_or_fit(model_path: str | os.PathLike, settings: FitSettings | None = None,
                cache: str | os.PathLike | None = None) -> PathFits:
    """The fits of the model file's muscles: loaded from the cache when a valid entry for this file
    (sha256) and these settings exists, else fitted and stored. A cache file that does not parse,
    fails the checks, or belongs to another file or settings is refitted and overwritten."""
    from gaitstudy.model.osim.reader import read_osim
    settings = settings or FitSettings()
    sha = file_sha256(model_path)
    target = cache_path(model_path, settings, cache, sha)
    model = None
    if target.is_file():
        try:
            stored = load_fits(target)
            model = read_osim(model_path)
            if (stored.model_sha256 == sha and stored.version == FIT_VERSION and stored.settings == settings
                    and stored.model_coordinates == kin.coordinate_names(model)
                    and stored.muscle_names() == tuple(m.name for m in model.muscles)):
                return stored
        except (ValueError, TypeError, KeyError, OSError):
            pass
    model = model or read_osim(model_path)
    fits = fit_paths(model, settings, model_sha256=sha)
    save_fits(fits, target)
    return fits


# ----------------------------------------------------------------------------- report

def fit_report(fits: PathFits) -> str:
    """One line per muscle: order, number of fitting states and spanned coordinates, length RMS /
    max, moment-arm RMS (largest per coordinate) / max, length range and conditional-point jump, all
    in mm on the held-out states, and whether the length criteria and the moment-arm criterion hold;
    then a summary."""
    s = fits.settings
    arm = "off" if s.rms_moment_arm_m is None else f"RMS <= {1e3 * s.rms_moment_arm_m:g} mm"
    lines = [f"muscle path fits ({fits.version}), model sha256 {fits.model_sha256[:12]}, seed {s.seed}, "
             f"orders {s.min_order}-{s.max_order}, fitted to "
             f"{'lengths and moment arms' if s.fit_moment_arms else 'lengths'} in {fits.fit_seconds:.1f} s",
             f"criteria on held-out states: length RMS < {100 * s.rms_relative:g} % of min(range, mean) and "
             f"< {1e3 * s.rms_absolute_m:g} mm; moment arm {arm}",
             f"{'muscle':<13}{'order':>5}{'n':>6}{'nq':>3}{'l rms':>8}{'l max':>8}{'r rms':>8}{'r max':>8}"
             f"{'range':>7}{'jump':>7}  length  moment arm   (mm)"]
    for f in fits.fits:
        lines.append(f"{f.muscle:<13}{f.order:>5}{f.n_samples:>6}{len(f.coordinates):>3}"
                     f"{1e3 * f.rms_length_m:8.3f}{1e3 * f.max_length_m:8.3f}{1e3 * f.rms_moment_arm_m:8.3f}"
                     f"{1e3 * f.max_moment_arm_m:8.3f}{1e3 * f.length_range_m:7.1f}{1e3 * f.conditional_jump_m:7.2f}"
                     f"  {'ok' if f.meets_length_criteria else 'NO':<6}  {'ok' if f.meets_moment_arm_criterion else 'NO'}")
    orders = [f.order for f in fits.fits]
    worst_l = max(fits.fits, key=lambda f: f.rms_length_m)
    worst_r = max(fits.fits, key=lambda f: f.rms_moment_arm_m)
    length_fail = [f.muscle for f in fits.fits if not f.meets_length_criteria]
    arm_fail = [f.muscle for f in fits.fits if not f.meets_moment_arm_criterion]
    lines.append("orders (order: muscles): " + ", ".join(f"{o}: {orders.count(o)}" for o in sorted(set(orders))))
    lines.append(f"worst length RMS {1e3 * worst_l.rms_length_m:.3f} mm ({worst_l.muscle}), worst moment-arm RMS "
                 f"{1e3 * worst_r.rms_moment_arm_m:.3f} mm ({worst_r.muscle})")
    lines.append(f"length criteria not met ({len(length_fail)}): {', '.join(length_fail) or 'none'}")
    lines.append(f"moment-arm criterion not met ({len(arm_fail)}): {', '.join(arm_fail) or 'none'}")
    lines.append("fit ranges (rad or m): " + ", ".join(f"{n} [{lo:.4g}, {hi:.4g}]" for n, lo, hi in fits.ranges))
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gaitstudy.model.osim.path_fits",
                                     description="Fit (or load cached) muscle-length polynomials and print the report.")
    parser.add_argument("model", help=".osim file")
    parser.add_argument("--no-cache", action="store_true", help="fit afresh and do not store")
    parser.add_argument("--range", nargs=3, action="append", default=[], metavar=("COORDINATE", "LOW", "HIGH"),
                        help="fit over LOW..HIGH (rad or m) instead of the file's range; repeatable")
    parser.add_argument("--seed", type=int, default=None, help=f"sampling seed (default {FitSettings().seed})")
    args = parser.parse_args(argv)
    settings = FitSettings(ranges=tuple((name, float(low), float(high)) for name, low, high in args.range))
    if args.seed is not None:
        settings = dataclasses.replace(settings, seed=args.seed)
    if args.no_cache:
        from gaitstudy.model.osim.reader import read_osim
        fits = fit_paths(read_osim(args.model), settings)
    else:
        fits = load_or_fit(args.model, settings)
    print(fit_report(fits))
    return 0


if __name__ == "__main__":
    sys.exit(main())
