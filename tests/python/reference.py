"""An independent numpy re-derivation of the paper's kinematics and control law, to check the FMUs from
outside: the KNTU frame with the 0.5 m bar, J, its pseudo-inverse, the null vector, the static tension
distribution, and eq. 3 + eq. 12 with the min-lift internal force."""

import numpy as np

ANCHORS = np.array([[-1.12, -1.05], [-1.12, 1.05], [1.12, -1.05], [1.12, 1.05]])
ATTACH = np.array([[-0.25, 0.0], [-0.25, 0.0], [0.25, 0.0], [0.25, 0.0]])
M, G_ACC, R, K = 2.5, 9.81, 0.035, 1000.0
KP, KV, KI, KD, TMIN = 250.0, 40.0, 20.0, 350.0, 1.0


def kinematics(pose, anchors=ANCHORS, attach=ATTACH):
    """Cable lengths and J with rows -[u_i, (R b_i) x u_i]."""
    x, y, phi = pose
    c, s = np.cos(phi), np.sin(phi)
    rot = np.array([[c, -s], [s, c]])
    rb = np.asarray(attach) @ rot.T
    l = np.asarray(anchors) - np.array([x, y]) - rb
    lengths = np.linalg.norm(l, axis=1)
    u = l / lengths[:, None]
    J = -np.column_stack([u[:, 0], u[:, 1], rb[:, 0] * u[:, 1] - rb[:, 1] * u[:, 0]])
    return lengths, J


def null_vector(J):
    """The unit vector spanning null(J^T), signed so that its sum is positive."""
    _, _, vt = np.linalg.svd(J.T)
    n = vt[-1]
    return n if n.sum() > 0 else -n


def static_tensions(pose, pretension=10.0):
    """The gravity distribution t0 = t_p + lambda n whose smallest tension is `pretension`."""
    _, J = kinematics(pose)
    gravity = np.array([0.0, M * G_ACC, 0.0])
    t_p = np.linalg.lstsq(J.T, -gravity, rcond=None)[0]  # minimum-norm solution of -J^T t = G
    n = null_vector(J)
    return t_p + np.max((pretension - t_p) / n) * n


def controller_torques(pose, rate, l1dot, l2dot, xd, vd, integral=np.zeros(3), corrective=True, kp=KP, kv=KV, ki=KI,
                       kd=KD, r=R, tmin=TMIN, tmax=np.inf, rule="min-lift", anchors=ANCHORS, attach=ATTACH):
    """(u, lambda): eq. 3 with the internal force of eq. 4 chosen by `rule`, plus eq. 12's corrective term."""
    e, edot = np.asarray(xd) - pose, np.asarray(vd) - rate
    w = kv * edot + kp * e + ki * integral
    _, J = kinematics(pose, anchors, attach)
    t_r = -np.linalg.pinv(J.T) @ w / r
    n = null_vector(J)
    lower, upper = np.max((tmin - t_r) / n), np.min((tmax - t_r) / n)  # n > 0 for a fully constrained robot
    if lower > upper:  # no lambda meets both bounds: keep every cable at or above tmin
        lam = lower
    else:
        lam = min(max(0.0, lower), upper) if rule == "min-lift" else 0.5 * (lower + upper)
    u = -r * (t_r + lam * n)
    if corrective:
        u = u + kd * (np.asarray(l1dot) - np.asarray(l2dot))
    return u, lam


def paper_reference(t):
    y = 0.4 + 2 * np.exp(-t) - 2.4 * np.exp(-t / 1.2)
    return np.array([0.0, y, 0.2 * np.sin(0.1 * np.pi * t)])
