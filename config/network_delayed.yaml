# Coefficients of the nervous model (Eq. 9-14) for a loop with physiological delays: fit
# round 5 (docs/MODEL.md "Fit round 5"), reproduced by docs/science/round5_search.py.
# Every number: {value, unit, source}. Use it with neuroarm reference / fidelity and
# --body config/body_delayed.yaml --network config/network_delayed.yaml; the node graph
# runs one tick per hop and refuses a network config with loop delays.

posture:  # Eq. 9-11, 10*
  mu: {value: 0.00274, unit: rad s^-1 per (N m), source: "paper 0.01; fit round 5 (MODEL.md)"}
  delta: {value: 1780.0, unit: dimensionless (weights N m of Eq. 10), source: "paper 500; fit round 5"}
  delta_exponent: {value: -6.96, unit: dimensionless, source: "paper -2; fit round 5"}
  delta_clock: {value: goal, unit: "goal | sequence", source: "paper Sec. 3: delta(t), kappa(t) from the goal at t = 0; MODEL.md 'The delta clock'"}
  kappa: {value: 800.0, unit: N m per position_unit^2, source: "paper Sec. 3 (as printed: fitted 2130 buys no row, MODEL.md Fit round 5)"}
  kappa_exponent: {value: 5.61, unit: dimensionless, source: "paper -2 read as growth (MODEL.md Coefficients); fit round 5"}
  kappa_max: {value: 35110.0, unit: N m per position_unit^2, source: "as config/network.yaml (the RK4 limit at 5 ms, MODEL.md Coefficients)"}
  position_unit: {value: 1.0, unit: m, source: "chosen: the unit of x and J in the kappa term; MODEL.md Units"}
  w_up: {value: 14.7, unit: N m/rad, source: "paper 10; fit round 5"}
  w_down: {value: 14.9, unit: N m/rad, source: "paper 4 (downward motion); fit round 5"}
  lambda: {value: 20.2, unit: dimensionless, source: "paper 100; fit round 5"}
  damping: {value: 0.0, unit: N m s/rad, source: "paper: Eq. 11 has no velocity term"}

motoneuron:  # Eq. 12-14
  mu_prime: {value: 0.000313, unit: s^-1 per unit of I_v gradient, source: "paper 0.02; fit round 5: the inner loop's gain under the delays (MODEL.md)"}
  xi: {value: 25.0, unit: dimensionless, source: "paper Sec. 3 (printed as gamma; as printed: fitted 37.1 buys no row)"}
  kappa_prime: {value: 25.2, unit: per (N m)^2, source: "paper 5; fit round 5"}

feedback:
  torque: {value: measured, unit: "measured | commanded", source: "chosen: MODEL.md Feedback"}

integration:
  dt: {value: 0.005, unit: s, source: "paper Sec. 3 (RK4, 5 ms)"}

# Loop delays (docs/MODEL.md "Loop delays"), s, whole multiples of integration.dt; 30 ms in all.
delays:
  afferent: {value: 0.015, unit: s, source: "proprioceptive conduction to the networks: about half of the 20-25 ms short-latency stretch reflex loop (Exp Brain Res doi 10.1007/s00221-008-1647-7, REFERENCE.md)"}
  internal: {value: 0.005, unit: s, source: "posture (cortical) -> motoneuron (spinal) network: fast corticospinal conduction, about 0.3 m at 60 m/s; one tick, the least the graph can carry"}
  efferent: {value: 0.010, unit: s, source: "motoneuron conduction plus electromechanical delay beyond the activation lag tau: 10-25 ms (REFERENCE.md), the short end"}
