# Body for variants/network_go_strong_curved.yaml (docs/MODEL.md "Reaching at human speed",
# what the probes of candidates h and i found): an overlay on variants/body_go_strong_stiff.yaml
# (neuroarm_ros/model/config.py load_layered) changing only the refitted joint viscosity c of
# shoulder and elbow.
base: body_go_strong_stiff.yaml

joints:
  shoulder:
    c: {value: 2.91, unit: N m s/rad, source: "paper Table 1 1.6; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
  elbow:
    c: {value: 2.69, unit: N m s/rad, source: "paper Table 1 0.8; GO signal, slow-direction goal term held in [0.3, 0.6], stiff W, fit, MODEL.md 'Reaching at human speed', candidates h and i (what the probes found)"}
