# config/fits/go_signal_strong_stiff_curved.yaml with mu held at twice the stiff fit's or more
# and the movement times weighted 5 (docs/MODEL.md "Reaching at human speed", what the probes
# of candidates h and i found): that fit, from the same start, went back to mu x 1.15 and 30 cm
# reaches of 1.25-1.36 s; this one asks whether the scorecard keeps one speed peak and curved
# paths when u may not slow down. `NUMBA_NUM_THREADS=1 nice -n 19 neuroarm fit
# config/fits/go_signal_strong_stiff_curved_fast.yaml --workers 1 --out
# go_signal_strong_stiff_curved_fast` (40 generations of 8; `--resume` continues a stopped run).
fit:
  name: go_signal_strong_stiff_curved_fast
  base: {network: variants/network_go_strong_stiff.yaml, body: variants/body_go_strong_stiff.yaml}
  set:
    posture.delta_clock: goal
    feedback.torque: measured
    delays.afferent: 0.015
    delays.internal: 0.005
    delays.efferent: 0.010
  free:
    posture.kappa_hand_share: {start: 0.6, low: 0.3, high: 0.6, scale: linear}
    posture.go_time: {start: 0.35, low: 0.02, high: 0.6, scale: log}
    posture.go_exponent: {start: 2.33, low: 1.0, high: 6.0, scale: linear}
    posture.mu: {start: 0.00346, low: 0.00346, high: 0.0346, scale: log, paper: 0.01}
    posture.kappa: {start: 13600.0, low: 800.0, high: 35110.0, scale: log, paper: 800.0}
    posture.kappa_exponent: {start: 0.507, low: -2.0, high: 6.0, scale: linear, paper: -2.0, departure_scale: 2.0}
    posture.delta: {start: 786.0, low: 6.87, high: 68700.0, scale: log, paper: 500.0}
    posture.delta_exponent: {start: -5.42, low: -10.0, high: 0.0, scale: linear, paper: -2.0, departure_scale: 2.0}
    posture.w_up: {start: 30.0, low: 2.0, high: 60.0, scale: log, paper: 10.0}
    posture.w_down: {start: 30.0, low: 2.0, high: 60.0, scale: log, paper: 4.0}
    posture.lambda: {start: 10.0, low: 0.1, high: 1000.0, scale: log, paper: 100.0}
    posture.damping: {start: 3.24, low: 0.0, high: 8.0, scale: linear}
    joints.shoulder.c: {start: 2.34, low: 0.418, high: 41.8, scale: log, paper: 1.6}
    joints.elbow.c: {start: 2.33, low: 0.302, high: 30.2, scale: log, paper: 0.8}
  objective:
    fidelity:
      goal_set: fitted
      levels: [zero, default, scaled]
      weights:
        'thesis.*': 10.0
        'reach.*.speed_peaks': 10.0
        'equilibrium.early_speed': 10.0
        'reach.*.movement_time': 5.0
        'amplitude.mt_30cm': 5.0
        'reach.*.peak_ratio': 3.0
        'amplitude.*': 3.0
        'asymmetry.*': 3.0
      default_weight: 1.0
    held_out: held-out
    departure: 0.0
    invalid: 1000.0
  optimiser: {method: cma, popsize: 8, generations: 40, sigma: 0.3, seed: 1}
