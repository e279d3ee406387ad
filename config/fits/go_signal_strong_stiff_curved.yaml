# config/fits/go_signal_strong_stiff.yaml continued with the share held low, for curved paths
# (docs/MODEL.md "Reaching at human speed", what the probes of candidates h and i found):
# from its rounded best (config/variants/network_go_strong_stiff.yaml) at the probe's fastest
# point with one speed peak in both 30 cm reaches and a share of 0.6 or less (mu x 2, eta 0.6,
# beta 0.35 s, w 30 / 30, lambda 10: 0.89 / 0.95 s), eta kept in [0.3, 0.6], mu no lower than
# the stiff fit's, and the thesis, speed-peak and early-speed rows weighted 10 so that the fit
# cannot trade them for speed. `NUMBA_NUM_THREADS=1 nice -n 19 neuroarm fit
# config/fits/go_signal_strong_stiff_curved.yaml --workers 1 --out go_signal_strong_stiff_curved`
# (40 generations of 8; `--resume` continues a stopped run).
fit:
  name: go_signal_strong_stiff_curved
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
    posture.mu: {start: 0.00346, low: 0.00173, high: 0.0346, scale: log, paper: 0.01}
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
        'reach.*.movement_time': 3.0
        'reach.*.peak_ratio': 3.0
        'amplitude.*': 3.0
        'asymmetry.*': 3.0
      default_weight: 1.0
    held_out: held-out
    departure: 0.0
    invalid: 1000.0
  optimiser: {method: cma, popsize: 8, generations: 40, sigma: 0.3, seed: 1}
