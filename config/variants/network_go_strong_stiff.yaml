# Candidate g held to a strong share with a stiffer W and a larger velocity term (docs/MODEL.md
# "Reaching at human speed", what the probes of candidates h and i found): fitted by
# `neuroarm fit config/fits/go_signal_strong_stiff.yaml` (CMA-ES, 24 generations of 8, on the
# fitted set, timing and thesis rows weighted 3, from the probe's fastest single-peaked
# point), best rounded to 3 digits. Use with config/variants/body_go_strong_stiff.yaml:
#   neuroarm fidelity --body config/variants/body_go_strong_stiff.yaml \
#                     --network config/variants/network_go_strong_stiff.yaml
# An overlay on variants/network_go_slow_strong.yaml (model/config.py load_layered).
base: network_go_slow_strong.yaml

posture:
  mu: {value: 0.00173, unit: rad s^-1 per (N m), source: "paper 0.01; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  delta: {value: 786.0, unit: dimensionless (weights N m of Eq. 10), source: "paper 500; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  delta_exponent: {value: -5.42, unit: dimensionless, source: "paper -2 (500/(t+1)^2); GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  kappa: {value: 13600.0, unit: N m per position_unit^2, source: "paper 800; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  kappa_exponent: {value: 0.507, unit: dimensionless, source: "paper -2 read as growth; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  w_up: {value: 26.0, unit: N m/rad, source: "paper 10; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  w_down: {value: 23.9, unit: N m/rad, source: "paper 4; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  lambda: {value: 25.0, unit: dimensionless, source: "paper 100; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  damping: {value: 3.24, unit: N m s/rad, source: "paper 0 (Eq. 11 has no velocity term); velocity-sensitive spindle feedback (the damping of Feldman's lambda model); GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  kappa_hand_share: {value: 0.853, unit: dimensionless, source: "paper 0 (Eq. 10's goal term kappa J^T r); a hand-space stiffness of the passive motion paradigm [MussaIvaldi1988]; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found) (held in [0.4, 1])"}
  go_time: {value: 0.497, unit: s, source: "paper: no GO signal (0); the GO signal of the VITE model [BullockGrossberg1988]; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  go_exponent: {value: 2.33, unit: dimensionless, source: "[BullockGrossberg1988]: a GO signal growing from 0; GO signal, strong slow-direction goal term, stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
