# Fit round 4 (docs/MODEL.md "Earlier fits"), the coefficients before fit round 5: fitted
# without loop delays, with the delta clock of the movement sequence. A baseline of the
# fidelity comparisons and the Pareto table (docs/MODEL.md "Fit round 5"); use it with
# --body config/body_round4.yaml --network config/network_round4.yaml.
# Every number: {value, unit, source}. Read in the units said here: docs/MODEL.md "Units".
# Time functions (Sec. 3): delta(t) = delta * (t + 1)^delta_exponent, t = time since the
# first goal of the movement sequence; kappa(t) = kappa * (t + 1)^kappa_exponent, t = time
# since the current goal was set; in s (docs/MODEL.md "The delta clock").
posture:  # Eq. 9-11, 10*
  mu: {value: 0.0064, unit: rad s^-1 per (N m), source: "paper 0.01; changed: MODEL.md Coefficients (fit round 4)"}
  delta: {value: 3093.0, unit: dimensionless (weights N m of Eq. 10), source: "paper 500; changed: MODEL.md Coefficients (smooth start of u)"}
  delta_exponent: {value: -5.07, unit: dimensionless, source: "paper -2 (500/(t+1)^2); changed: MODEL.md Coefficients (with -2 the delta term holds the hand off the goal at 3 s)"}
  kappa: {value: 800.0, unit: N m per position_unit^2, source: "paper Sec. 3 (the scale at t = 0; its exponent is changed, next)"}
  kappa_exponent: {value: 5.918, unit: dimensionless, source: "paper -2 read as growth (Sec. 3: kappa must overtake delta); MODEL.md Coefficients"}
  kappa_max: {value: 35110.0, unit: N m per position_unit^2, source: "chosen: reached at t = 0.89 s; mu kappa_max |J|^2 dt <= 0.93 (|J|^2 <= 0.83 m^2), below the RK4 limit 2.79 at 5 ms; MODEL.md Coefficients"}
  position_unit: {value: 1.0, unit: m, source: "chosen: the unit of x and J in the kappa term; MODEL.md Units"}
  w_up: {value: 10.0, unit: N m/rad, source: paper Sec. 3}
  w_down: {value: 7.93, unit: N m/rad, source: "paper 4 (downward motion); changed: MODEL.md Coefficients (fit round 4); downward = goal below the hand when set"}
  lambda: {value: 100.0, unit: dimensionless, source: paper Sec. 3}
  delta_clock: {value: sequence, unit: "goal | sequence", source: "paper Sec. 3 gives delta(t), kappa(t) for one reach from t = 0; MODEL.md 'The delta clock'"}
  damping: {value: 0.0, unit: N m s/rad, source: "paper: Eq. 11 has no velocity term (0); b of N = W (u - q) - alpha(q) + g(q) - b qd, an option for experiments: MODEL.md 'A velocity term in N'"}

motoneuron:  # Eq. 12-14
  mu_prime: {value: 0.02, unit: s^-1 per unit of I_v gradient, source: paper Sec. 3}
  xi: {value: 25.0, unit: dimensionless, source: "paper Sec. 3 (printed as gamma)"}
  kappa_prime: {value: 27.2, unit: per (N m)^2, source: "paper 5; changed: MODEL.md Coefficients (tighter torque tracking by the motoneurons)"}

feedback:
  torque: {value: measured, unit: "measured | commanded | predicted", source: "chosen: MODEL.md Feedback (predicted: MODEL.md 'The efference copy')"}

integration:
  dt: {value: 0.005, unit: s, source: "paper Sec. 3 (RK4, 5 ms)"}

# Loop delays (docs/MODEL.md "Loop delays"), s, each a whole multiple of integration.dt.
# 0: the path is continuous (the paper's joint integration); d >= 1 tick: the consumer sees
# the signal of t - d dt, held over each RK4 step (neuroarm_ros/model/delays.py).
delays:
  afferent: {value: 0.0, unit: s, source: "paper Sec. 3: Eq. 1, 6, 10*, 13 integrated jointly (no delay)"}
  internal: {value: 0.0, unit: s, source: "paper Sec. 3: Eq. 1, 6, 10*, 13 integrated jointly (no delay)"}
  efferent: {value: 0.0, unit: s, source: "paper Sec. 3: Eq. 1, 6, 10*, 13 integrated jointly (no delay)"}
