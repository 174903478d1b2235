"""Winter's bottom-up inverse dynamics against the gait model, a hand-computed stance, a pendulum."""

import casadi as ca
import numpy as np
import pytest

from gaitstudy.lab.anthropometry import SegmentInertia
from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.inverse_dynamics import SegmentMotion, leg_inverse_dynamics, segment_motion
from gaitstudy.model import layout

G = 9.81
RATE = 1000.0
GYRATION = {"foot": 0.475, "shank": 0.302, "thigh": 0.323}


def _walking_like_q(t):
    """Smooth coordinates (1 s cycle) around a walking posture; both feet reach into the ground."""
    w = 2 * np.pi
    s1, c1, s2, c2 = ca.sin(w * t), ca.cos(w * t), ca.sin(2 * w * t), ca.cos(2 * w * t)
    ankle = 0.12 * ca.sin(w * t + 0.5)
    return ca.vertcat(1.2 * t + 0.02 * s1, 0.975 + 0.015 * c2, 0.05 * s1 + 0.02 * c2,
                      0.15 + 0.3 * s1 + 0.05 * s2, -0.45 - 0.35 * c1 + 0.05 * s2, -0.05 + ankle,
                      0.15 - 0.3 * s1 + 0.05 * s2, -0.45 + 0.35 * c1 - 0.05 * s2, -0.05 - ankle)


@pytest.fixture(scope="module")
def motion(torque_model):
    """The model along the prescribed motion, sampled at RATE over one second, driven by the joint
    torques that make its joint rows vanish: q'', stick points and their analytic accelerations,
    contact forces and positions, joint moments (torques plus passive moments), residual."""
    model = torque_model
    t = ca.SX.sym("t")
    q = _walking_like_q(t)
    qd = ca.jacobian(q, t)
    qdd = ca.jacobian(qd, t)
    x, xdot = ca.vertcat(q, qd), ca.vertcat(qd, qdd)
    # Rows 12..17 are inertial - (u + passive + contact) joint moments: linear in u with slope -1.
    u = model.dynamics(x, xdot, ca.DM.zeros(model.nu), model.p0)[12:18]
    out = model.outputs(x=x, xdot=xdot, u=u, p=model.p0)
    points = out["points"]
    fun = ca.Function("motion", [t], [qdd, points, ca.jacobian(ca.jacobian(points, t), t),
                                      out["contact_forces"], out["contact_positions"],
                                      out["joint_moments"], model.dynamics(x, xdot, u, model.p0)])
    ts = np.arange(int(RATE)) / RATE
    names = ("qdd", "points", "point_acc", "forces", "positions", "moments", "residual")
    return dict(zip(names, (np.asarray(v).T for v in fun.map(len(ts))(ts))))


def _point(data, name):
    i = layout.STICK_POINTS.index(name)
    return data[:, 2 * i:2 * i + 2]


def _foot_com(body, origin, heel, toe):
    """The model's foot COM (com_x, com_y) in the foot frame, whose x axis runs heel -> toe: a fixed
    linear combination of points, so applied to accelerations it gives the COM acceleration."""
    v = toe - heel
    normal = np.column_stack([-v[:, 1], v[:, 0]])
    return origin + (body.foot.com_x_m * v + body.foot.com_y_m * normal) / (body.toe_x_m - body.heel_x_m)


def _segments(body, motion, side, analytic):
    """Foot, shank and thigh motions of one leg with the model's own mass, COM and inertia:
    derivatives by ``segment_motion`` or, if analytic, the exact ones of the prescribed motion."""
    s = side[0]
    first = 3 + layout.joint_index(side, "hip")
    pos, acc = ({n: _point(motion[key], n) for n in ("hip", f"knee_{s}", f"ankle_{s}", f"heel_{s}",
                                                     f"toe_{s}")} for key in ("points", "point_acc"))
    chain = {"foot": (f"ankle_{s}", f"toe_{s}"), "shank": (f"knee_{s}", f"ankle_{s}"),
             "thigh": ("hip", f"knee_{s}")}
    # segment angle = trunk angle + the joint angles down to it (multibody.pose)
    depth = {"thigh": 1, "shank": 2, "foot": 3}
    out = {}
    for name, (prox, dist) in chain.items():
        seg = getattr(body, name)
        inertia = SegmentInertia(seg.mass_kg, 0.433, GYRATION[name])
        com = _foot_com(body, pos[prox], pos[f"heel_{s}"], pos[f"toe_{s}"]) if name == "foot" else None
        sampled = segment_motion(pos[prox], pos[dist], inertia, RATE, com=com, length_m=seg.length_m,
                                 name=name)
        assert sampled.inertia_kgm2 == pytest.approx(seg.inertia_kgm2)
        if not analytic:
            out[name] = sampled
            continue
        if name == "foot":
            com_acc = _foot_com(body, acc[prox], acc[f"heel_{s}"], acc[f"toe_{s}"])
        else:
            com_acc = acc[prox] + 0.433 * (acc[dist] - acc[prox])
        alpha = motion["qdd"][:, 2] + motion["qdd"][:, first:first + depth[name]].sum(axis=1)
        out[name] = SegmentMotion(sampled.proximal, sampled.distal, sampled.com, com_acc, alpha,
                                  seg.mass_kg, seg.inertia_kgm2)
    return out


def _grf(motion, side):
    """The foot's heel plus toe contact forces as one force at the heel contact point plus the free
    moment of the toe force about it: the same resultant and moment, exactly."""
    s = side[0]
    ih, it = (2 * layout.CONTACT_POINTS.index(f"{p}_{s}") for p in ("heel", "toe"))
    f_heel, f_toe = motion["forces"][:, ih:ih + 2], motion["forces"][:, it:it + 2]
    r_heel, r_toe = motion["positions"][:, ih:ih + 2], motion["positions"][:, it:it + 2]
    arm = r_toe - r_heel
    return f_heel + f_toe, r_heel, arm[:, 0] * f_toe[:, 1] - arm[:, 1] * f_toe[:, 0]


@pytest.mark.parametrize("side", ["right", "left"])
@pytest.mark.parametrize("analytic, tol", [(True, 1e-9), (False, 1e-5)])
def test_bottom_up_moments_equal_the_gait_model_joint_moments(torque_model, motion, side, analytic, tol):
    body = torque_model.params.body
    assert np.max(np.abs(motion["residual"][:, 12:18])) < 1e-9
    grf, cop, free = _grf(motion, side)
    assert grf[:, 1].max() > 0.5 * body.total_mass_kg * G  # the foot carries weight
    seg = _segments(body, motion, side, analytic)
    out = leg_inverse_dynamics(seg["foot"], seg["shank"], seg["thigh"], grf, cop[:, 0],
                               cop_y=cop[:, 1], free_moment=free)
    inner = slice(None) if analytic else slice(5, -5)  # one-sided differences at the ends
    for joint, load in (("hip", out.hip), ("knee", out.knee), ("ankle", out.ankle)):
        expected = motion["moments"][:, layout.joint_index(side, joint)]
        scale = np.max(np.abs(expected))
        assert scale > 50.0
        assert np.max(np.abs(load.moment - expected)[inner]) < tol * scale, joint
    # The hip force on the thigh balances the whole leg: sum m (a - g) - GRF.
    legs = [seg[k] for k in ("foot", "shank", "thigh")]
    total = sum(m.mass_kg * (m.com_acceleration - np.array([0.0, -G])) for m in legs) - grf
    assert np.allclose(out.hip.force, total, rtol=0, atol=1e-9)


def _still(point, n=5):
    return np.tile(np.asarray(point, dtype=float), (n, 1))


def test_static_stance_by_hand():
    # Foot flat: ankle 8 cm above the ground, toe 15 cm ahead; 400 N through a COP 5 cm ahead of it.
    foot = segment_motion(_still([0.0, 0.08]), _still([0.15, 0.0]), SegmentInertia(1.0, 0.5, 0.475), 100.0)
    shank = segment_motion(_still([0.0, 0.5]), _still([0.0, 0.08]), SegmentInertia(3.0, 0.433, 0.302), 100.0)
    thigh = segment_motion(_still([0.0, 0.9]), _still([0.0, 0.5]), SegmentInertia(7.0, 0.433, 0.323), 100.0)
    out = leg_inverse_dynamics(foot, shank, thigh, _still([0.0, 400.0]), np.full(5, 0.05))
    # ankle: M = -(COP - ankle) Fy + (COM - ankle) m g = -0.05 * 400 + 0.075 * 9.81
    assert np.allclose(out.ankle.moment, -20.0 + 0.075 * G)
    assert np.allclose(out.ankle.force, [[0.0, -400.0 + 1.0 * G]])
    # vertical forces along a vertical shank and thigh: the same moment passes up unchanged
    assert np.allclose(out.knee.moment, -20.0 + 0.075 * G)
    assert np.allclose(out.hip.moment, -20.0 + 0.075 * G)
    assert np.allclose(out.hip.force, [[0.0, -400.0 + 11.0 * G]])


def test_swinging_foot_is_a_pendulum():
    # Foot hanging from a fixed ankle: M = I_O theta'' + m g r sin(theta), theta from the vertical.
    t = np.arange(2000) / RATE
    w = 2 * np.pi * 0.7
    theta = 0.4 * np.sin(w * t)
    phi = -np.pi / 2 + theta
    mass, length, fraction, gyration = 2.0, 0.4, 0.45, 0.3
    tip = length * np.column_stack([np.cos(phi), np.sin(phi)])
    foot = segment_motion(np.zeros_like(tip), tip, SegmentInertia(mass, fraction, gyration), RATE)
    still = segment_motion(_still([0.0, 0.5], len(t)), np.zeros_like(tip),
                           SegmentInertia(3.0, 0.433, 0.3), RATE)
    unloaded = np.zeros_like(tip)
    out = leg_inverse_dynamics(foot, still, still, unloaded, np.full(len(t), np.nan))
    r = fraction * length
    pivot_inertia = mass * (gyration * length) ** 2 + mass * r ** 2
    expected = pivot_inertia * (-w ** 2 * theta) + mass * G * r * np.sin(theta)
    inner = slice(5, -5)
    assert np.max(np.abs(out.ankle.moment - expected)[inner]) < 1e-4 * np.max(np.abs(expected))


def test_refuses_nan_cop_under_load_and_bad_shapes():
    foot = segment_motion(_still([0.0, 0.08]), _still([0.15, 0.0]), SegmentInertia(1.0, 0.5, 0.475), 100.0)
    grf = _still([0.0, 100.0])
    cop = np.full(5, 0.05)
    cop[2] = np.nan
    with pytest.raises(LabDataError) as err:
        leg_inverse_dynamics(foot, foot, foot, grf, cop)
    assert err.value.field == "signal centre of pressure"
    with pytest.raises(LabDataError) as err:
        leg_inverse_dynamics(foot, foot, foot, np.zeros((4, 2)), np.zeros(4))
    assert err.value.field == "signal ground reaction force"
    with pytest.raises(LabDataError) as err:
        segment_motion(_still([0.0, 0.0]), np.zeros((5, 3)), SegmentInertia(1.0, 0.5, 0.5), 100.0,
                       name="shank")
    assert err.value.field == "marker shank distal"
