# Reaching scenarios for `neuroarm reference --scenario NAME` and the behaviour tests.
# Goals in metres in the shoulder frame (x forward, z up); start: `rest` (the equilibrium of
# gravity and passive joints, muscles silent) or joint angles (rad) held still by the muscles.

scenarios:
  forward:
    description: "Fig. 3, first reach: from the arm at rest to a target in front at shoulder height"
    goal: {value: [0.55, 0.0], unit: m, source: "chosen: in front at shoulder height, 0.55 m (Fig. 3 gives no numbers)"}
    start: {value: rest, unit: rest or rad, source: "paper Fig. 3: motion from the arm at rest"}
    duration: {value: 3.0, unit: s, source: "chosen: the 3 s by which the hand must be on the goal"}
  upward:
    description: "Fig. 3, second reach: from the arm at rest to a target in front above shoulder height"
    goal: {value: [0.45, 0.25], unit: m, source: "chosen: in front, 0.25 m above the shoulder (Fig. 3 gives no numbers)"}
    start: {value: rest, unit: rest or rad, source: "paper Fig. 3: motion from the arm at rest"}
    duration: {value: 3.0, unit: s, source: "chosen: as forward"}
  downward:
    description: "Downward reach (w = 4): from the hand held in front at shoulder height to a low target"
    goal: {value: [0.40, -0.30], unit: m, source: "chosen: 0.35 m below the start, in front"}
    start: {value: [0.8, 1.3, 0.2], unit: rad, source: "chosen: hand held at (0.59, 0.03) m, joints inside Table 1 ranges"}
    duration: {value: 3.0, unit: s, source: "chosen: as forward"}
