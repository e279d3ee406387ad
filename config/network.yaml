# Coefficients of the nervous model (Eq. 9-14) and of the integration (Sec. 3).
# Every number: {value, unit, source}. Read in the units said here: docs/MODEL.md "Units".
# Time functions (Sec. 3): delta(t) = delta * (t + 1)^delta_exponent,
# kappa(t) = kappa * (t + 1)^kappa_exponent, t = time since the goal was set, in s.

posture:  # Eq. 9-11, 10*
  mu: {value: 0.01, unit: rad s^-1 per (N m), source: paper Sec. 3}
  delta: {value: 500.0, unit: dimensionless (weights N m of Eq. 10), source: paper Sec. 3}
  delta_exponent: {value: -2.0, unit: dimensionless, source: "paper Sec. 3, 500/(t+1)^2"}
  kappa: {value: 800.0, unit: N m per position_unit^2, source: paper Sec. 3}
  kappa_exponent: {value: -2.0, unit: dimensionless, source: "paper Sec. 3, 800/(t+1)^2"}
  kappa_max: {value: 33800.0, unit: N m per position_unit^2, source: "chosen: mu kappa |J|^2 dt <= 1.4 with |J|^2 <= 0.83 m^2 (straight arm), half the RK4 stability limit 2.79 at 5 ms"}
  position_unit: {value: 1.0, unit: m, source: "chosen: the unit of x and J in the kappa term; MODEL.md Units"}
  w_up: {value: 10.0, unit: N m/rad, source: paper Sec. 3}
  w_down: {value: 4.0, unit: N m/rad, source: "paper Sec. 3 (downward motion); downward = goal below the hand when set"}
  lambda: {value: 100.0, unit: dimensionless, source: paper Sec. 3}

motoneuron:  # Eq. 12-14
  mu_prime: {value: 0.02, unit: s^-1 per unit of I_v gradient, source: paper Sec. 3}
  xi: {value: 25.0, unit: dimensionless, source: "paper Sec. 3 (printed as gamma)"}
  kappa_prime: {value: 5.0, unit: per (N m)^2, source: paper Sec. 3}

feedback:
  torque: {value: measured, unit: "measured | commanded", source: "chosen: MODEL.md Feedback"}

integration:
  dt: {value: 0.005, unit: s, source: "paper Sec. 3 (RK4, 5 ms)"}
