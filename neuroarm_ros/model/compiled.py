# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The reference solver's compiled path: the coupled rate and its RK4 loop, by numba.

:func:`neuroarm_ros.model.reference.coupled_rate` (numpy, built from the model's parts) is
the specification; this module computes the same 25 derivatives (Eq. 1-6, 10*, 11, 13, 14)
with scalar arithmetic for one reach at a time and runs the whole RK4 loop (Sec. 3) inside
compiled code, the reaches of a batch in parallel. Per evaluation numpy spends ~120 us in
call overhead on 3- and 8-element arrays; compiled, one evaluation takes well under 1 us.
The time functions delta(t) and kappa(t) are not restated here: they are tabulated by
:class:`~neuroarm_ros.model.posture.PostureNetwork` at the RK4 stage times and passed in.
``test/test_model_compiled.py`` holds this module to the numpy model, term by term and over
whole reaches. Without numba installed, :data:`AVAILABLE` is False and the solver uses numpy.
"""

from __future__ import annotations

import math

import numpy as np

try:  # numba is a dependency (setup.py); the model stays usable without it.
    import numba
except ImportError:  # pragma: no cover - exercised only where numba is missing
    numba = None

__all__ = ['AVAILABLE', 'PARALLEL_MIN_BATCH', 'integrate', 'kernel_parameters', 'rate',
           'set_threads', 'stage_coefficients', 'threads']

#: Whether the compiled path can be used.
AVAILABLE = numba is not None

# Layout of the packed parameter arrays (see kernel_parameters).
_B_P00, _B_P01, _B_P02, _B_P11, _B_P12, _B_P22 = range(6)
_B_IB0, _B_IB1, _B_IB2, _B_GK0, _B_GK1, _B_GK2, _B_L0, _B_L1, _B_L2, _B_VMAX, _B_TAU = (
    range(6, 17))
_M_G, _M_GF, _M_FMAX, _M_LEN0, _M_OPT = 0, 3, 6, 7, 8
(_N_MU, _N_LAM, _N_UNIT2, _N_MUP, _N_XI, _N_KP, _N_MEASURED) = range(7)


def kernel_parameters(arm) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The arm's constants as the kernel reads them: (body, joints, muscles, network).

    body (17,): P entries, suffix inertias, g * G_k, link lengths, v_max, tau;
    joints (7, 3): k1..k6 of Eq. 2 and c of Eq. 3; muscles (8, 9): moment-arm row G_i,
    G_i * Fbar_i, Fbar_i, L_i at q = 0, optimal length; network (7,): mu, lambda,
    1/position_unit^2, mu', xi, kappa', 1 if the feedback is the measured torque.
    """
    sk, pj, ms, p = arm.skeleton, arm.passive, arm.muscles, arm.network
    body = np.array([sk.P[0, 0], sk.P[0, 1], sk.P[0, 2], sk.P[1, 1], sk.P[1, 2], sk.P[2, 2],
                     *sk._ibar, *(sk.gravity * sk.Gk), *sk.lengths, ms.max_velocity, ms.tau])
    joints = np.array([pj.k1, pj.k2, pj.k3, pj.k4, pj.k5, pj.k6, pj.c], dtype=float)
    muscles = np.column_stack((ms.G, ms.GtFbar.T, ms.max_force, ms._len0, ms.optimal_length))
    network = np.array([p.mu, p.lam, 1.0 / p.position_unit ** 2, p.mu_prime, p.xi,
                        p.kappa_prime, 1.0 if p.feedback == 'measured' else 0.0])
    return body, joints, muscles, network


def _rate(x, goal, w, origin, delta, kappa, body, joints, muscles, network, out):
    """Write d/dt of the packed state x (25,) into out (25,): Eq. 1, 6, 10*, 13.

    Same terms, same order as reference.coupled_rate; origin (3,) is (g - alpha)(u0) of the
    posture held when the goal was set (docs/MODEL.md "The delta term"); delta and kappa
    are the values of delta(t) and kappa(t) at this instant.
    """
    q0, q1, q2 = x[0], x[1], x[2]
    qd0, qd1, qd2 = x[3], x[4], x[5]
    u0, u1, u2 = x[14], x[15], x[16]
    vmax = body[_B_VMAX]
    # Muscles: y (Eq. 14), F (Eq. 5), T = -G^T F (Eq. 4), -G^T Fbar y, da/dt (Eq. 6).
    t0 = t1 = t2 = 0.0
    c0 = c1 = c2 = 0.0
    for i in range(8):
        g_0 = muscles[i, _M_G]
        g_1 = muscles[i, _M_G + 1]
        g_2 = muscles[i, _M_G + 2]
        vi = x[17 + i]
        y = 2.0 / (1.0 + math.exp(-3.0 * vi)) - 1.0 if vi > 0.0 else 0.0
        xi = (muscles[i, _M_LEN0] + (q0 * g_0 + q1 * g_1 + q2 * g_2)) / muscles[i, _M_OPT]
        eta = (qd0 * g_0 + qd1 * g_1 + qd2 * g_2) / vmax
        k = max(0.32 + 0.71 * math.exp(-1.11 * (xi - 1.0)) * math.sin(3.72 * (xi - 0.66)),
                0.0)
        f = muscles[i, _M_FMAX] * k * (2.0 / (1.0 + math.exp(-6.0 * eta))) * x[6 + i]  # 1+tanh
        t0 -= f * g_0
        t1 -= f * g_1
        t2 -= f * g_2
        c0 -= y * muscles[i, _M_GF]
        c1 -= y * muscles[i, _M_GF + 1]
        c2 -= y * muscles[i, _M_GF + 2]
        out[6 + i] = (y - x[6 + i]) / body[_B_TAU]
    if network[_N_MEASURED] == 1.0:      # the torque the networks see (MODEL.md Feedback)
        fb0, fb1, fb2 = t0, t1, t2
    else:
        fb0, fb1, fb2 = c0, c1, c2
    # Gravity g(q), passive alpha(q), beta(qd) (Eq. 1-3).
    # sin and cos of the absolute link angles phi and of q1, q1 + q2 by the addition rules.
    cq0, sq0 = math.cos(q0), math.sin(q0)
    c1_, s1 = math.cos(q1), math.sin(q1)
    cq2, s2 = math.cos(q2), math.sin(q2)
    sp1 = sq0 * c1_ + cq0 * s1
    cp1 = cq0 * c1_ - sq0 * s1
    sp2 = sp1 * cq2 + cp1 * s2
    cp2 = cp1 * cq2 - sp1 * s2
    s12 = s1 * cq2 + c1_ * s2
    c12 = c1_ * cq2 - s1 * s2
    gg2 = body[_B_GK2] * sp2
    gg1 = gg2 + body[_B_GK1] * sp1
    gg0 = gg1 + body[_B_GK0] * sq0
    al0 = (joints[0, 0] * math.exp(-joints[1, 0] * (q0 - joints[2, 0]))
           - joints[3, 0] * math.exp(-joints[4, 0] * (joints[5, 0] - q0)))
    al1 = (joints[0, 1] * math.exp(-joints[1, 1] * (q1 - joints[2, 1]))
           - joints[3, 1] * math.exp(-joints[4, 1] * (joints[5, 1] - q1)))
    al2 = (joints[0, 2] * math.exp(-joints[1, 2] * (q2 - joints[2, 2]))
           - joints[3, 2] * math.exp(-joints[4, 2] * (joints[5, 2] - q2)))
    # Skeleton (Eq. 1): M qdd = T + alpha - beta - h - g, M and h in closed form.
    pm00, pm01, pm02 = body[_B_P00], body[_B_P01], body[_B_P02]
    pm11, pm12, pm22 = body[_B_P11], body[_B_P12], body[_B_P22]
    w0 = qd0
    w1 = w0 + qd1
    w2 = w1 + qd2
    w0, w1, w2 = w0 * w0, w1 * w1, w2 * w2
    r0 = pm01 * s1 * w1 + pm02 * s12 * w2
    r1 = pm12 * s2 * w2 - pm01 * s1 * w0
    r2 = -pm02 * s12 * w0 - pm12 * s2 * w1
    h2 = -r2
    h1 = h2 - r1
    h0 = h1 - r0
    b0 = t0 + al0 - joints[6, 0] * qd0 - h0 - gg0
    b1 = t1 + al1 - joints[6, 1] * qd1 - h1 - gg1
    b2 = t2 + al2 - joints[6, 2] * qd2 - h2 - gg2
    ib2 = body[_B_IB2]
    e01 = pm01 * c1_
    e12 = pm12 * cq2
    e02 = pm02 * c12
    m22 = pm22 + ib2
    m12 = e12 + (pm22 + ib2)
    m11 = 2.0 * e12 + (pm11 + pm22 + body[_B_IB1])
    m02 = e02 + m12
    m01 = e01 + e02 + m11
    m00 = 2.0 * (e01 + e02 + e12) + (pm00 + pm11 + pm22 + body[_B_IB0])
    d00 = m11 * m22 - m12 * m12
    d01 = m12 * m02 - m01 * m22
    d02 = m01 * m12 - m11 * m02
    d11 = m00 * m22 - m02 * m02
    d12 = m02 * m01 - m00 * m12
    d22 = m00 * m11 - m01 * m01
    inv_det = 1.0 / (m00 * d00 + m01 * d01 + m02 * d02)
    out[0], out[1], out[2] = qd0, qd1, qd2
    out[3] = (d00 * b0 + d01 * b1 + d02 * b2) * inv_det
    out[4] = (d01 * b0 + d11 * b1 + d12 * b2) * inv_det
    out[5] = (d02 * b0 + d12 * b1 + d22 * b2) * inv_det
    # Posture network (Eq. 10*, 11).
    qt0, qt1, qt2 = gg0 - al0, gg1 - al1, gg2 - al2
    n0 = w * (u0 - q0) + qt0
    n1 = w * (u1 - q1) + qt1
    n2 = w * (u2 - q2) + qt2
    lam_w = -network[_N_LAM] * w
    gr0 = lam_w * (fb0 - n0)
    gr1 = lam_w * (fb1 - n1)
    gr2 = lam_w * (fb2 - n2)
    ll0, ll1, ll2 = body[_B_L0], body[_B_L1], body[_B_L2]
    hx = ll0 * sq0 + ll1 * sp1 + ll2 * sp2
    hz = -(ll0 * cq0 + ll1 * cp1 + ll2 * cp2)
    cf0, sf0 = math.cos(u0), math.sin(u0)
    cu1, su1 = math.cos(u1), math.sin(u1)
    cu2, su2 = math.cos(u2), math.sin(u2)
    sf1 = sf0 * cu1 + cf0 * su1
    cf1 = cf0 * cu1 - sf0 * su1
    sf2 = sf1 * cu2 + cf1 * su2
    cf2 = cf1 * cu2 - sf1 * su2
    jx2 = ll2 * cf2
    jx1 = ll1 * cf1 + jx2
    jx0 = ll0 * cf0 + jx1
    jz2 = ll2 * sf2
    jz1 = ll1 * sf1 + jz2
    jz0 = ll0 * sf0 + jz1
    e0, e1, e2 = u0 - q0, u1 - q1, u2 - q2
    rx = (jx0 * e0 + jx1 * e1 + jx2 * e2) - (goal[0] - hx)
    rz = (jz0 * e0 + jz1 * e1 + jz2 * e2) - (goal[1] - hz)
    ug2 = body[_B_GK2] * sf2
    ug1 = ug2 + body[_B_GK1] * sf1
    ug0 = ug1 + body[_B_GK0] * sf0
    ua0 = (joints[0, 0] * math.exp(-joints[1, 0] * (u0 - joints[2, 0]))
           - joints[3, 0] * math.exp(-joints[4, 0] * (joints[5, 0] - u0)))
    ua1 = (joints[0, 1] * math.exp(-joints[1, 1] * (u1 - joints[2, 1]))
           - joints[3, 1] * math.exp(-joints[4, 1] * (joints[5, 1] - u1)))
    ua2 = (joints[0, 2] * math.exp(-joints[1, 2] * (u2 - joints[2, 2]))
           - joints[3, 2] * math.exp(-joints[4, 2] * (joints[5, 2] - u2)))
    ku = kappa * network[_N_UNIT2]
    gr0 = gr0 + delta * (ug0 - ua0 - origin[0]) + ku * (jx0 * rx + jz0 * rz)
    gr1 = gr1 + delta * (ug1 - ua1 - origin[1]) + ku * (jx1 * rx + jz1 * rz)
    gr2 = gr2 + delta * (ug2 - ua2 - origin[2]) + ku * (jx2 * rx + jz2 * rz)
    mu = network[_N_MU]
    out[14] = -mu * gr0
    out[15] = -mu * gr1
    out[16] = -mu * gr2
    # Motoneuron network (Eq. 13): dv/dt = -mu' (2 xi v - kappa' (G^T Fbar)^T (T_fb - N)).
    er0, er1, er2 = fb0 - n0, fb1 - n1, fb2 - n2
    mup, two_xi, kp = network[_N_MUP], 2.0 * network[_N_XI], network[_N_KP]
    for i in range(8):
        drive = (er0 * muscles[i, _M_GF] + er1 * muscles[i, _M_GF + 1]
                 + er2 * muscles[i, _M_GF + 2])
        out[17 + i] = -mup * (two_xi * x[17 + i] - kp * drive)


def _integrate(x0, goals, w, origin, coeff, clamp, dt, steps, stride, body, joints, muscles,
               network, rec):
    """RK4 (integrate.rk4_step, Sec. 3) of every reach in the batch; records into rec.

    x0 (B, 25) are the packed initial states, goals (B, 2) m, w (B,) N m/rad, origin (B, 3)
    N m the posture network's (g - alpha)(u0); coeff
    (steps, 3, 2) holds delta and kappa at each step's stage times t, t + dt/2, t + dt;
    clamp (25,) multiplies every derivative (0 holds a state still, as held_state does);
    rec (steps // stride + 1, B, 25) receives x0 and every stride-th state. The other
    arguments are those of :func:`kernel_parameters`.
    """
    n = x0.shape[0]
    half = 0.5 * dt
    sixth = dt / 6.0
    for b in numba.prange(n):
        x = x0[b].copy()
        xs = np.empty(25)
        k1 = np.empty(25)
        k2 = np.empty(25)
        k3 = np.empty(25)
        k4 = np.empty(25)
        goal = goals[b]
        wb = w[b]
        ob = origin[b]
        rec[0, b] = x
        for k in range(steps):
            rate(x, goal, wb, ob, coeff[k, 0, 0], coeff[k, 0, 1], body, joints, muscles, network,
                 k1)
            for j in range(25):
                k1[j] *= clamp[j]
                xs[j] = x[j] + half * k1[j]
            rate(xs, goal, wb, ob, coeff[k, 1, 0], coeff[k, 1, 1], body, joints, muscles, network,
                 k2)
            for j in range(25):
                k2[j] *= clamp[j]
                xs[j] = x[j] + half * k2[j]
            rate(xs, goal, wb, ob, coeff[k, 1, 0], coeff[k, 1, 1], body, joints, muscles, network,
                 k3)
            for j in range(25):
                k3[j] *= clamp[j]
                xs[j] = x[j] + dt * k3[j]
            rate(xs, goal, wb, ob, coeff[k, 2, 0], coeff[k, 2, 1], body, joints, muscles, network,
                 k4)
            for j in range(25):
                k4[j] *= clamp[j]
                x[j] = x[j] + sixth * (((k1[j] + 2.0 * k2[j]) + 2.0 * k3[j]) + k4[j])
            if (k + 1) % stride == 0:
                rec[(k + 1) // stride, b] = x


#: Batches smaller than this run on one thread (starting the thread pool costs more).
PARALLEL_MIN_BATCH = 8

if AVAILABLE:
    rate = numba.njit(cache=True, error_model='numpy')(_rate)
    _serial = numba.njit(cache=True, error_model='numpy')(_integrate)
    _parallel = numba.njit(cache=True, error_model='numpy', parallel=True)(_integrate)
else:  # pragma: no cover
    rate = _rate


def threads() -> int:
    """Threads the compiled batch runs on (numba's pool; default every core)."""
    return numba.get_num_threads() if AVAILABLE else 1


def set_threads(n: int) -> None:
    """Run the compiled batch on ``n`` threads (at most numba's pool, i.e. the cores)."""
    if AVAILABLE:
        numba.set_num_threads(min(int(n), numba.config.NUMBA_NUM_THREADS))


def stage_coefficients(arm, steps: int) -> np.ndarray:
    """delta(t) and kappa(t) of the posture network at every RK4 stage time, (steps, 3, 2).

    Stage times as in the numpy solver: t = k dt, t + dt/2, t + dt.
    """
    dt = arm.dt
    t = np.arange(steps) * dt
    times = np.stack((t, t + 0.5 * dt, t + dt), axis=-1)
    return np.stack((arm.posture.delta(times), arm.posture.kappa(times)), axis=-1)


def integrate(arm, x0: np.ndarray, goals: np.ndarray, w: np.ndarray, steps: int,
              stride: int = 1, clamp: np.ndarray | None = None,
              origin: np.ndarray | None = None) -> np.ndarray:
    """Run ``steps`` RK4 steps of every reach; the recorded states (steps//stride + 1, B, 25).

    Args:
        arm: the model.
        x0: (B, 25) packed initial states (reference.py layout).
        goals: (B, 2) m.
        w: (B,) coefficient of W = w I, N m/rad.
        steps: RK4 steps of arm.dt.
        stride: record every stride-th step.
        clamp: (25,) factor on the derivatives (default all ones).
        origin: (B, 3) N m, (g - alpha)(u0) of the posture network (default zeros).
    """
    if not AVAILABLE:  # pragma: no cover
        raise RuntimeError('the compiled solver needs numba (pip install numba)')
    x0 = np.ascontiguousarray(x0, dtype=float)
    goals = np.ascontiguousarray(np.broadcast_to(goals, x0.shape[:1] + (2,)), dtype=float)
    w = np.ascontiguousarray(np.broadcast_to(w, x0.shape[:1]), dtype=float)
    clamp = np.ones(25) if clamp is None else np.ascontiguousarray(clamp, dtype=float)
    origin = np.zeros(x0.shape[:1] + (3,)) if origin is None else np.ascontiguousarray(
        np.broadcast_to(origin, x0.shape[:1] + (3,)), dtype=float)
    rec = np.empty((steps // stride + 1,) + x0.shape)
    run = _parallel if x0.shape[0] >= PARALLEL_MIN_BATCH else _serial
    run(x0, goals, w, origin, stage_coefficients(arm, steps), clamp, float(arm.dt), int(steps),
        int(stride), *kernel_parameters(arm), rec)
    return rec
