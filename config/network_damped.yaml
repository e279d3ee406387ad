# The nervous model with a velocity term in N (Eq. 11): N = W (u - q) - alpha(q) + g(q) - b qd.
# A departure from the paper, NOT the default: docs/MODEL.md "A velocity term in N". Use it
# with `neuroarm reference --network config/network_damped.yaml` (or load_arm(network=...)).
# Every number: {value, unit, source}; units as in config/network.yaml (docs/MODEL.md "Units").
# Time functions as there: delta(t) = delta * (t + 1)^delta_exponent from the first goal of a
# movement sequence, kappa(t) = kappa * (t + 1)^kappa_exponent from the current goal, in s.
# The fitted values: docs/science/damped_torque.py (a (1+1) evolution strategy, seeds 1-4).

posture:  # Eq. 9-11, 10*
  mu: {value: 0.00606, unit: rad s^-1 per (N m), source: "paper 0.01; fitted with damping: docs/science/damped_torque.py"}
  delta: {value: 3163.0, unit: dimensionless (weights N m of Eq. 10), source: "paper 500; fitted with damping: docs/science/damped_torque.py"}
  delta_exponent: {value: -5.07, unit: dimensionless, source: "paper -2; as config/network.yaml (MODEL.md Coefficients)"}
  kappa: {value: 879.1, unit: N m per position_unit^2, source: "paper 800; fitted with damping: docs/science/damped_torque.py"}
  kappa_exponent: {value: 6.390, unit: dimensionless, source: "paper -2 read as growth (MODEL.md Coefficients); fitted with damping: docs/science/damped_torque.py"}
  kappa_max: {value: 37330.0, unit: N m per position_unit^2, source: "fitted with damping: docs/science/damped_torque.py; mu kappa_max |J|^2 dt <= 0.94, below the RK4 limit 2.79 at 5 ms"}
  position_unit: {value: 1.0, unit: m, source: "chosen: as config/network.yaml (MODEL.md Units)"}
  w_up: {value: 9.47, unit: N m/rad, source: "paper 10; fitted with damping: docs/science/damped_torque.py"}
  w_down: {value: 8.30, unit: N m/rad, source: "paper 4 (Sec. 3, downward motion); fitted with damping, kept at most w_up: docs/science/damped_torque.py; downward = goal below the hand when set"}
  lambda: {value: 100.0, unit: dimensionless, source: paper Sec. 3}
  damping: {value: 1.122, unit: N m s/rad, source: "departure (paper: none): b of N = W (u - q) - alpha(q) + g(q) - b qd, fitted: docs/science/damped_torque.py; MODEL.md 'A velocity term in N'"}

motoneuron:  # Eq. 12-14
  mu_prime: {value: 0.02, unit: s^-1 per unit of I_v gradient, source: paper Sec. 3}
  xi: {value: 25.0, unit: dimensionless, source: "paper Sec. 3 (printed as gamma)"}
  kappa_prime: {value: 25.69, unit: per (N m)^2, source: "paper 5; fitted with damping: docs/science/damped_torque.py"}

feedback:
  torque: {value: measured, unit: "measured | commanded", source: "chosen: MODEL.md Feedback"}

integration:
  dt: {value: 0.005, unit: s, source: "paper Sec. 3 (RK4, 5 ms)"}
