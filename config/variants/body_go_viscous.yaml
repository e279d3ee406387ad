# Body for variants/network_go_damped.yaml with the muscles' own viscosity raised (docs/MODEL.md
# "Reaching at human speed", candidate h): the force-velocity slope of Eq. 5, h'(0) / v-bar,
# five times the paper's, a damping of the muscles that does not pass through the delayed
# loop. An overlay on variants/body_go_damped.yaml (neuroarm_ros/model/config.py
# load_layered) changing only v-bar. Measured, not shipped:
#   neuroarm fidelity --body config/variants/body_go_viscous.yaml \
#                     --network config/variants/network_go_damped.yaml
base: body_go_damped.yaml

muscle_model:
  max_velocity: {value: 0.6, unit: m/s, source: "paper 3.0 (Sec. 2.1); candidate h, MODEL.md 'Reaching at human speed': Hill's hyperbola [Hill1938] with a/F0 = 0.25 has the slope 5 F0/v_max at v = 0, Eq. 5's tanh form 3 F0/v-bar; v_max = 10 optimal lengths/s [Zajac1989] is 0.6-1.3 m/s for these muscles' 0.059-0.134 m; v-bar 0.6 m/s gives Eq. 5 Hill's slope at v_max 1 m/s"}
