# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""A GO signal gating Eq. 10*: a numpy probe on the 30 cm reaches between held postures.

docs/MODEL.md "Reaching at human speed", the GO signal. du/dt = G(t) f(u), f the rate of
Eq. 10* and G(t) = t^n / (beta^n + t^n) growing from 0 at the goal (the GO signal of
Bullock & Grossberg's VITE model). ``--clock gated``: delta and kappa are read at the
gated time s(t) = int_0^t G, so that u descends the same potential, only at the speed G
gives. The probe runs the numpy reference's coupled rate with its held delayed inputs at
the shipped dt and delays, and prints per configuration the movement time, speed peaks,
peak ratio, relative time to peak speed, curvature (the path's largest distance from the
chord over its length) and final error of the fitted column's 30 cm reaches up and down. Run:

    .venv/bin/python docs/science/go_signal_probe.py --n 2 --beta 0.2 0.4 --mu 2 4
    .venv/bin/python docs/science/go_signal_probe.py --net kappa=8000 --net kappa_exponent=0 \
        --beta 0 0.1 0.2 0.3 --mu 2 --w 20 --b 0 1
    .venv/bin/python docs/science/go_signal_probe.py --pair body.yaml network_go.yaml \
        --beta 0 --mu 1 --trace

``--beta 0`` adds no gating of the probe's own: with a network whose ``posture.go_time``
is set (network_go.yaml) the model's GO signal acts alone. ``--net NAME=VALUE`` sets
another network coefficient (a number, or a word: ``feedback=predicted``); the loop delays
are network fields too (``--net afferent_delay=0``). ``--body NAME=VALUE`` sets a body
coefficient: ``max_velocity`` (v-bar of Eq. 5, m/s: the force-velocity slope h'(0) = 3 / v-bar,
candidate h), ``activation_time_constant`` (tau of Eq. 6, s), or ``c_shoulder``, ``c_elbow``,
``c_wrist`` (the joints' viscosity of Eq. 3, N m s/rad).
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import sys

import numpy as np

from neuroarm_ros.model import Arm, load_arm
from neuroarm_ros.model.config import config_dir
from neuroarm_ros.model.fidelity import load_fidelity, peak_ratio, posture_at
from neuroarm_ros.model.goal_epoch import GoalEpoch
from neuroarm_ros.model.metrics import reach_metrics
from neuroarm_ros.model.muscles import force_length
from neuroarm_ros.model.reference import Held, coupled_rate, held_inputs, held_state
from neuroarm_ros.model.state import A, Q, QD, U


def config_file(name: str):
    """A config file by name: in config/, else in config/variants/ (the overlays)."""
    path = config_dir() / name
    return path if path.exists() else config_dir() / 'variants' / name


def _value(text: str):
    """A --net value: a number, else a word (feedback=predicted)."""
    try:
        return float(text)
    except ValueError:
        return text


def body_with(body, extra: dict):
    """``body`` with the ``--body`` coefficients of ``extra`` (NAME -> number)."""
    joints = list(body.joints)
    fields = {}
    for name, value in extra.items():
        if name.startswith('c_'):
            i = [j.name for j in joints].index(name[2:])
            joints[i] = dataclasses.replace(joints[i], c=float(value))
        else:
            fields[name] = float(value)
    return dataclasses.replace(body, joints=tuple(joints), **fields)


def muscle_viscosity(arm: Arm, rec: np.ndarray) -> np.ndarray:
    """The muscles' own viscosity per joint, (n, B, 3) N m s/rad: no loop delay in it.

    The diagonal of G^T diag(dF/dL-dot) G, dF/dL-dot = fbar k(xi) a h'(eta) / v-bar, the
    force-velocity slope of Eq. 5 at the state's activations and lengthening velocities.
    """
    m = arm.muscles
    q, qd, a = rec[..., Q], rec[..., QD], rec[..., A]
    xi = m.lengths(q) / m.optimal_length
    eta = m.velocities(qd) / m.max_velocity
    slope = m.max_force * force_length(xi) * a * 3.0 / np.cosh(3.0 * eta) ** 2 / m.max_velocity
    return np.einsum('...m,mj->...j', slope, m.G ** 2)


def go(t, n, beta):
    """G(t) = t^n / (beta^n + t^n); beta 0: 1."""
    if beta <= 0:
        return np.ones_like(np.asarray(t, dtype=float))
    tn = np.maximum(t, 0.0) ** n
    return tn / (beta ** n + tn)


def gated_time(t, n, beta):
    """s(t) = int_0^t G, by fine trapezoids."""
    if beta <= 0:
        return float(t)
    grid = np.linspace(0.0, t, 401)
    g = go(grid, n, beta)
    return float(np.sum(0.5 * (g[1:] + g[:-1]) * np.diff(grid)))


def integrate(arm: Arm, x, goal, w, origin, elapsed, n, beta, gated, steps):
    """RK4 of the 25 states with u's rate gated by G(t); the states per tick."""
    delays = arm.delays
    size = delays.total + 1
    ring = np.empty((size,) + x.shape)
    ring[0] = x
    rec = np.empty((steps + 1,) + x.shape)
    rec[0] = x
    held = Held()
    dt = arm.dt

    def hist(j):
        return ring[max(j, 0) % size]

    def rate(t, z):
        clock = gated_time(t, n, beta) if gated else t
        r = coupled_rate(arm, z, goal, clock, w, origin, elapsed, held)
        r[..., U] = go(t, n, beta) * r[..., U]
        return r

    for k in range(steps):
        if delays.longest:
            held = held_inputs(arm, hist, k, w, delays)
        t = k * dt
        k1 = rate(t, x)
        k2 = rate(t + 0.5 * dt, x + 0.5 * dt * k1)
        k3 = rate(t + 0.5 * dt, x + 0.5 * dt * k2)
        k4 = rate(t + dt, x + dt * k3)
        x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        ring[(k + 1) % size] = x
        rec[k + 1] = x
    return rec


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--pair', nargs=2, default=('body.yaml', 'network.yaml'),
                    metavar=('BODY', 'NETWORK'),
                    help='config files (in config/ or config/variants/)')
    ap.add_argument('--n', type=float, nargs='+', default=[2.0],
                    help="the probe's GO signal exponents n")
    ap.add_argument('--beta', type=float, nargs='+', default=[0.2],
                    help="the probe's GO signal times beta, s (0: none of the probe's)")
    ap.add_argument('--mu', type=float, nargs='+', default=[1.0, 4.0],
                    help="factors on the pair's mu")
    ap.add_argument('--w', type=float, nargs='+', default=[0.0],
                    help="w of W for both directions, N m/rad (0: the pair's)")
    ap.add_argument('--b', type=float, nargs='+', default=[-1.0],
                    help="the velocity term b of N, N m s/rad (-1: the pair's)")
    ap.add_argument('--lam', type=float, nargs='+', default=[-1.0],
                    help="lambda (-1: the pair's)")
    ap.add_argument('--clock', choices=('real', 'gated'), default='real',
                    help='delta and kappa at t (real) or at int_0^t G (gated)')

    ap.add_argument('--net', action='append', default=[], metavar='NAME=VALUE',
                    help='another network coefficient')
    ap.add_argument('--body', action='append', default=[], metavar='NAME=VALUE',
                    help='a body coefficient: max_velocity, activation_time_constant, '
                         'c_shoulder, c_elbow, c_wrist')
    ap.add_argument('--duration', type=float, default=0.0, help='s (0: the battery\'s)')
    ap.add_argument('--trace', action='store_true',
                    help="also the hand's speed and u's hand distance from the goal at "
                         '0.2-1.0 s')
    args = ap.parse_args(argv)
    base = load_arm(*(config_file(name) for name in args.pair))
    extra = {k: _value(v) for k, v in (item.split('=', 1) for item in args.net)}
    body = body_with(base.body, dict(item.split('=', 1) for item in args.body))
    base = Arm(body, dataclasses.replace(base.network, **extra))
    cfg = load_fidelity()
    cx, cz = cfg.sets['fitted'].vertical_centre
    lo, hi = np.array([cx, cz - 0.15]), np.array([cx, cz + 0.15])
    steps = int(round((args.duration or cfg.duration) / base.dt))
    print('| n | beta | mu x | w | b | lambda | MT up / down s | peaks | peak ratio | '
          'rel. peak time | curvature | final error mm |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for n, beta, mu, w, b, lam in itertools.product(args.n, args.beta, args.mu, args.w,
                                                    args.b, args.lam):
        p = {'mu': base.network.mu * mu}
        if b >= 0:
            p['damping'] = b
        if w > 0:
            p['w_up'] = p['w_down'] = w
        if lam >= 0:
            p['lam'] = lam
        arm = Arm(base.body, dataclasses.replace(base.network, **p))
        starts = np.array([posture_at(arm, lo), posture_at(arm, hi)])
        g = np.array([hi, lo])
        with np.errstate(all='ignore'):
            x = held_state(arm, starts, duration=cfg.hold, solver='compiled')
            epoch = GoalEpoch.begin(arm, g, arm.skeleton.hand(x[..., Q]), x[..., U], 0.0)
            rec = integrate(arm, x, g, epoch.w, epoch.origin, cfg.hold, n, beta,
                            args.clock == 'gated', steps)
        t = np.arange(steps + 1) * base.dt
        hand = arm.skeleton.hand(rec[..., Q])
        ms = [reach_metrics(t, hand[:, j], g[j]) for j in (0, 1)]

        def two(fmt, vals):
            return ' / '.join(format(v, fmt) for v in vals)

        print(f'| {n:g} | {beta:g} | {mu:g} | {arm.network.w_up:g} | {arm.network.damping:g} | '
              f'{arm.network.lam:g} | {two(".2f", [m.movement_time for m in ms])} | '
              f'{two("d", [m.speed_peaks for m in ms])} | '
              f'{two(".2f", [peak_ratio(m) for m in ms])} | '
              f'{two(".2f", [m.peak_time_rel for m in ms])} | '
              f'{two(".3f", [m.curvature for m in ms])} | '
              f'{two(".1f", [m.final_error * 1e3 for m in ms])} |', flush=True)
        if args.trace:
            uhand = arm.skeleton.hand(rec[..., U])
            gap = np.linalg.norm(uhand - g, axis=-1) * 100
            err = np.linalg.norm(hand - g, axis=-1) * 100
            speed = np.linalg.norm(np.gradient(hand, base.dt, axis=0), axis=-1)
            at = [int(round(m.offset / base.dt)) for m in ms]
            print(f'|   offset {ms[0].offset:.2f} / {ms[1].offset:.2f} s: hand to goal '
                  f'{err[at[0], 0]:.1f} / {err[at[1], 1]:.1f} cm |', flush=True)
            visc = muscle_viscosity(arm, rec)
            for s in (0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 1.0):
                k = int(round(s / base.dt))
                print(f'|   {s:.2f} s: speed up / down {speed[k, 0]:.2f} / {speed[k, 1]:.2f} '
                      f'm/s, hand to goal {err[k, 0]:.1f} / {err[k, 1]:.1f} cm, '
                      f"u's hand to goal {gap[k, 0]:.1f} / {gap[k, 1]:.1f} cm, muscle "
                      f'viscosity up {np.array2string(visc[k, 0], precision=2)} N m s/rad |',
                      flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
