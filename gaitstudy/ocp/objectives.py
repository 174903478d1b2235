"""Objective terms of the gait problem, on trajectories stored as matrices with one column per
collocation point (CasADi MX, SX or DM).

  tracking        (eq 3.2)  J = [ sum_k mean_i ((s_ki - m_ki) / sd_ki)^2 + ((T - Tm) / sdT)^2 ] / (K + 1)
  effort          (eq 3.2)  J = sum_j mean_i u_ji^2 / n_u   (the weight W_effort multiplies it; eq 5.26
                            squares the activations instead: effort_of, with W = 16 for its sum)
  asymmetry       (eq 3.3)  J = 1/2 sum_{hip, knee} h sum_i (M_r,i - M_l,i+N/2)^2       (N^2 m^2 s)
  regularisation  (eq 2.17) J = N / (n_x + n_u) sum_i (|x_i+1 - x_i|^2 + |u_i+1 - u_i|^2)
  metabolic       (eq 5.1)  J = mean_i Edot_i / (m v)  (J/kg/m; v = 1 for the rate in W/kg)
  weighted effort (eq 4.14c) J = sum_j w_j mean_i u_ji^2   (the 3D model's weights per control)
  trunk           (eq 4.14d) J = h sum_i sum_(a, b) (x_a,i + x_b,i)^2   (rad^2/s: integral over the cycle)
  shoulder        (eq 4.14e) J = h sum_i sum_k x_k,i^2                  (rad^2 s)
The mean over collocation points stands for (1/T) integral dt.  Regularisation leaves out the
horizontal hip position, whose difference is the walking speed times h and not a roughness.
"""

from __future__ import annotations

import casadi as ca

ASYMMETRY_JOINTS = ((0, 3), (1, 4))  # (right, left) rows of the joint moments: hip, knee


def _mean_sq(a):
    """Mean over columns of the column sums of squares."""
    return ca.sum1(ca.sum2(a * a)) / a.shape[1]


def tracking(signals, mean, sd, duration, duration_mean, duration_sd):
    """Eq 3.2 tracking part; signals, mean and sd are (K, N)."""
    k = signals.shape[0]
    return (_mean_sq((signals - mean) / sd) + ((duration - duration_mean) / duration_sd) ** 2) / (k + 1)


def effort(controls, scale=1.0):
    """Mean squared control over time, averaged over controls: sum_j mean_i (u_ji / scale)^2 / n_u."""
    return _mean_sq(controls / scale) / controls.shape[0]


def weighted_effort(controls, weights):
    """sum_j w_j mean_i u_ji^2 (eq 4.14c with the weights of the model)."""
    return ca.dot(ca.DM(weights), ca.sum2(controls * controls)) / controls.shape[1]


def squared_sums(states, pairs, step):
    """h sum_i sum_(a, b) (x_a,i + x_b,i)^2: the integral over the interval of the squared sums of
    the state pairs (eq 4.14d; a pair (k, k) is not meant, use :func:`squared_states`)."""
    total = 0
    for a, b in pairs:
        s = states[a, :] + states[b, :]
        total = total + ca.sum2(s * s)
    return step * total


def squared_states(states, rows, step):
    """h sum_i sum_k x_k,i^2 (eq 4.14e)."""
    picked = states[list(rows), :]
    return step * ca.sum1(ca.sum2(picked * picked))


def asymmetry(joint_moments, step):
    """Eq 3.3 with the half-cycle phase shift; joint_moments (6, N) in layout.JOINTS order, N even,
    step = h (s)."""
    n = joint_moments.shape[1]
    half = n // 2
    total = 0
    for right, left in ASYMMETRY_JOINTS:
        shifted = ca.horzcat(joint_moments[left, half:], joint_moments[left, :half])
        diff = joint_moments[right, :] - shifted
        total = total + ca.sum2(diff * diff)
    return 0.5 * step * total


def regularisation(states, next_states, controls, next_controls):
    """Eq 2.17 (without the weight); ``next_*`` are the trajectories shifted by one point, the last
    column wrapping around through the periodicity map."""
    n_x, n = states.shape
    n_u = controls.shape[0]
    dx = next_states - states
    du = next_controls - controls
    return n / (n_x + n_u) * (ca.sum1(ca.sum2(dx * dx)) + ca.sum1(ca.sum2(du * du)))


def metabolic(rates, body_mass, speed=1.0):
    """Mean whole-body metabolic rate over the points (W, a 1 x N row) per kg and per m/s of speed:
    cost of transport in J/kg/m, or the rate in W/kg for speed = 1."""
    return ca.sum2(rates) / rates.shape[1] / (body_mass * speed)
