# Candidate g held to a share in [0.3, 0.6] for curved paths, with a stiff W and the velocity
# term (docs/MODEL.md "Reaching at human speed", what the probes of candidates h and i found):
# fitted by `neuroarm fit config/fits/go_signal_strong_stiff_curved_fast.yaml` (CMA-ES, 40
# generations of 8, on the fitted set, the thesis, speed-peak and early-speed rows weighted 10,
# the movement times 5, mu held at twice the stiff fit's or more), best rounded to 3 digits.
# Use with config/variants/body_go_strong_curved.yaml:
#   neuroarm fidelity --body config/variants/body_go_strong_curved.yaml \
#                     --network config/variants/network_go_strong_curved.yaml
# An overlay on variants/network_go_strong_stiff.yaml (model/config.py load_layered).
base: network_go_strong_stiff.yaml

posture:
  mu: {value: 0.00512, unit: rad s^-1 per (N m), source: "paper 0.01; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  delta: {value: 817.0, unit: dimensionless (weights N m of Eq. 10), source: "paper 500; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  delta_exponent: {value: -5.37, unit: dimensionless, source: "paper -2 (500/(t+1)^2); GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  kappa: {value: 5950.0, unit: N m per position_unit^2, source: "paper 800; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  kappa_exponent: {value: 0.510, unit: dimensionless, source: "paper -2 read as growth; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  w_up: {value: 20.1, unit: N m/rad, source: "paper 10; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  w_down: {value: 19.1, unit: N m/rad, source: "paper 4; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  lambda: {value: 12.8, unit: dimensionless, source: "paper 100; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  damping: {value: 2.34, unit: N m s/rad, source: "paper 0 (Eq. 11 has no velocity term); velocity-sensitive spindle feedback (the damping of Feldman's lambda model); GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  kappa_hand_share: {value: 0.539, unit: dimensionless, source: "paper 0 (Eq. 10's goal term kappa J^T r); a hand-space stiffness of the passive motion paradigm [MussaIvaldi1988]; GO signal, slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found) (held in [0.3, 0.6])"}
  go_time: {value: 0.570, unit: s, source: "paper: no GO signal (0); the GO signal of the VITE model [BullockGrossberg1988]; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  go_exponent: {value: 2.83, unit: dimensionless, source: "[BullockGrossberg1988]: a GO signal growing from 0; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
