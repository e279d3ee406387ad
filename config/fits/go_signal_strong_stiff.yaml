# Candidate g held to a strong share, with a stiffer W and a larger velocity term (docs/MODEL.md
# "Reaching at human speed", candidates h and i: what the swing probe left): started at the
# probe's fastest configuration with one speed peak in both 30 cm reaches (config/fits/
# go_signal_slow_strong.yaml's best with eta 0.6, beta 0.45 s, w 30 / 30, b 3.5, lambda 10:
# 0.94 / 1.05 s), the share kept in [0.4, 1] and b in [0, 8], to see what the scorecard
# allows there. `NUMBA_NUM_THREADS=1 nice -n 19 neuroarm fit
# config/fits/go_signal_strong_stiff.yaml --workers 1 --out go_signal_strong_stiff`
# (24 generations of 8; `--resume` continues a stopped run).
fit:
  name: go_signal_strong_stiff
  base: {network: variants/network_go_slow_strong.yaml, body: variants/body_go_slow_strong.yaml}
  set:
    posture.delta_clock: goal
    feedback.torque: measured
    delays.afferent: 0.015
    delays.internal: 0.005
    delays.efferent: 0.010
  free:
    posture.kappa_hand_share: {start: 0.6, low: 0.4, high: 1.0, scale: linear}
    posture.go_time: {start: 0.45, low: 0.02, high: 0.6, scale: log}
    posture.go_exponent: {start: 2.24, low: 1.0, high: 6.0, scale: linear}
    posture.mu: {start: 0.00548, low: 0.000548, high: 0.0548, scale: log, paper: 0.01}
    posture.kappa: {start: 19800.0, low: 800.0, high: 35110.0, scale: log, paper: 800.0}
    posture.kappa_exponent: {start: -0.154, low: -2.0, high: 6.0, scale: linear, paper: -2.0, departure_scale: 2.0}
    posture.delta: {start: 687.0, low: 6.87, high: 68700.0, scale: log, paper: 500.0}
    posture.delta_exponent: {start: -5.66, low: -10.0, high: 0.0, scale: linear, paper: -2.0, departure_scale: 2.0}
    posture.w_up: {start: 30.0, low: 2.0, high: 60.0, scale: log, paper: 10.0}
    posture.w_down: {start: 30.0, low: 2.0, high: 60.0, scale: log, paper: 4.0}
    posture.lambda: {start: 10.0, low: 0.1, high: 1000.0, scale: log, paper: 100.0}
    posture.damping: {start: 3.5, low: 0.0, high: 8.0, scale: linear}
    joints.shoulder.c: {start: 4.18, low: 0.418, high: 41.8, scale: log, paper: 1.6}
    joints.elbow.c: {start: 3.02, low: 0.302, high: 30.2, scale: log, paper: 0.8}
  objective:
    fidelity:
      goal_set: fitted
      levels: [zero, default, scaled]
      weights:
        'reach.*.movement_time': 3.0
        'reach.*.speed_peaks': 3.0
        'reach.*.peak_ratio': 3.0
        'amplitude.*': 3.0
        'asymmetry.*': 3.0
        'thesis.*': 3.0
      default_weight: 1.0
    held_out: held-out
    departure: 0.0
    invalid: 1000.0
  optimiser: {method: cma, popsize: 8, generations: 24, sigma: 0.3, seed: 1}
