# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The motoneurons' inner loop v -> y -> a -> T -> v, linearised: how much gain it takes.

One mode of Eq. 13 with the feedback readings of docs/MODEL.md ("Feedback", "The efference
copy"): dv/dt = -l v - g fb, g = mu' kappa' sigma^2 y' (sigma^2 an eigenvalue of
(G^T Fbar)(G^T Fbar)^T, y' = dy/dv <= 1.5), tau da/dt = y_applied - a (Eq. 6), with

- measured:  fb = a_j (the activation of tick j = k+1-d_aff, held over the RK4 step);
- predicted: fb = a_j + y_now - y_{j-d_eff} (the efference copy of the command's change);
- commanded: fb = y_{j-d_eff};
- forward (not in the model; the alternative of a forward model of Eq. 6): fb = a_j +
  ah_now - ah_{j-d_eff}, tau d(ah)/dt = y_now - ah, a copy of the activation lag;

and y_applied = y_{k+1-d_eff}, held (the loop delays of model/delays.py; the force-length
and force-velocity factors taken as 1). The RK4 step of 5 ms with the held inputs is
linear in the ring of the last ticks' (v, a); its spectral radius says whether the loop
is stable. Prints, for each reading and loop delay, the largest stable g (s^-1), the
decay time of the slowest mode at a few gains, and the response of the activation to a
step of N (the torque the command is asked for) at the shipped delays:

    .venv/bin/python docs/science/inner_loop.py
"""

from __future__ import annotations

import numpy as np

DT = 0.005
TAU = 0.07


def step_matrix(g: float, reading: str, d_aff: int, d_eff: int, leak: float = 0.0):
    """The one-step map of the ring of (v, a) over the last n ticks, as a matrix."""
    n = d_aff + d_eff + 2                 # ticks kept: k, k-1, ..., k-n+1
    size = 2 * n

    def hist(z, j_back):                  # (v, a) of tick k - j_back
        j_back = min(j_back, n - 1)
        return z[2 * j_back], z[2 * j_back + 1]

    def step(z):
        # Signals held over the step from tick k (z[0], z[1] are v_k, a_k).
        y_app = hist(z, d_eff - 1)[0] if d_eff else None
        if d_aff:
            v_j, a_j = hist(z, d_aff - 1)
            y_jm = hist(z, d_aff - 1 + d_eff)[0]
        v, a = z[0], z[1]

        def rate(v, a):
            ya = v if y_app is None else y_app
            if d_aff:
                aj, yj = a_j, y_jm
            else:
                aj, yj = a, ya
            fb = {'measured': aj, 'predicted': aj + v - yj, 'commanded': yj}[reading]
            return -leak * v - g * fb, (ya - a) / TAU

        k1 = rate(v, a)
        k2 = rate(v + DT / 2 * k1[0], a + DT / 2 * k1[1])
        k3 = rate(v + DT / 2 * k2[0], a + DT / 2 * k2[1])
        k4 = rate(v + DT * k3[0], a + DT * k3[1])
        out = np.empty(size)
        out[0] = v + DT / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        out[1] = a + DT / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        out[2:] = z[:-2]
        return out

    return np.stack([step(e) for e in np.eye(size)], axis=1)


def radius(g: float, reading: str, d_aff: int, d_eff: int) -> float:
    """Spectral radius of the one-step map."""
    return float(np.max(np.abs(np.linalg.eigvals(step_matrix(g, reading, d_aff, d_eff)))))


def largest_stable(reading: str, d_aff: int, d_eff: int) -> float:
    """The largest g (s^-1, on a log grid of 2 %) below which the loop is stable."""
    gains = np.exp(np.arange(np.log(1.0), np.log(5000.0), 0.02))
    last = 0.0
    for g in gains:
        if radius(g, reading, d_aff, d_eff) >= 1.0:
            return last
        last = g
    return last


def step_response(g: float, reading: str, d_aff: int, d_eff: int, duration: float = 1.5):
    """Activation a(t) after a unit step of N at t = 0 (None if it does not settle)."""
    n = int(round(duration / DT))
    v, a, ah = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1)

    def at(arr, j):
        return arr[max(j, 0)]

    for k in range(n):
        y_app = at(v, k + 1 - d_eff) if d_eff else None
        j = k + 1 - d_aff

        def rate(x):
            vv, aa, hh = x
            ya = vv if y_app is None else y_app
            if d_aff:
                aj, yj, hj = at(a, j), at(v, j - d_eff), at(ah, j - d_eff)
            else:
                aj, yj, hj = aa, ya, hh
            fb = {'measured': aj, 'predicted': aj + vv - yj, 'commanded': yj,
                  'forward': aj + hh - hj}[reading]
            return np.array([-g * (fb - 1.0), (ya - aa) / TAU, (vv - hh) / TAU])

        x = np.array([v[k], a[k], ah[k]])
        k1 = rate(x)
        k2 = rate(x + DT / 2 * k1)
        k3 = rate(x + DT / 2 * k2)
        k4 = rate(x + DT * k3)
        v[k + 1], a[k + 1], ah[k + 1] = x + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    if not np.all(np.isfinite(a)) or np.max(np.abs(a[-40:] - 1.0)) > 0.2:
        return None
    return v, a


def main() -> int:
    print('largest stable g, s^-1 (RK4, 5 ms, held inputs)')
    for d_aff, d_eff in ((0, 0), (3, 2), (4, 3)):
        loop = (d_aff + d_eff) * DT * 1e3
        row = ', '.join(f'{r} {largest_stable(r, d_aff, d_eff):.0f}'
                        for r in ('measured', 'predicted', 'commanded'))
        print(f'  afferent {d_aff}, efferent {d_eff} ticks ({loop:g} ms): {row}')
    print('slowest mode decay time, ms (inf: unstable), delays (3, 2) ticks')
    for g in (25.0, 83.0, 200.0, 400.0, 1050.0):
        row = []
        for r in ('measured', 'predicted'):
            rho = radius(g, r, 3, 2)
            row.append(f'{r} {(-DT / np.log(rho) * 1e3 if rho < 1 else np.inf):.0f}')
        print(f'  g {g:g}: ' + ', '.join(row))
    print('step of N, delays (3, 2) ticks: a at 90 %, overshoot, within 5 % after, y at most')
    t = np.arange(int(round(1.5 / DT)) + 1) * DT
    for g in (25.0, 50.0, 83.0, 150.0, 400.0):
        for r in ('measured', 'predicted', 'forward'):
            out = step_response(g, r, 3, 2)
            if out is None:
                print(f'  g {g:g} {r}: unstable')
                continue
            v, a = out
            late = np.nonzero(np.abs(a - 1.0) > 0.05)[0]
            print(f'  g {g:g} {r}: {t[np.argmax(a >= 0.9)] * 1e3:.0f} ms, '
                  f'{(a.max() - 1) * 100:.0f} %, {t[late[-1] + 1] * 1e3:.0f} ms, '
                  f'{v.max():.2f}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
