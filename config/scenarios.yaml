# Reaching scenarios for `neuroarm reference --scenario NAME` and the behaviour tests.
# Goals in metres in the shoulder frame (x forward, z up); start: `rest` (the equilibrium of
# gravity and passive joints, muscles silent) or joint angles (rad) held still by the muscles.

scenarios:
  forward:
    description: "Fig. 3, first reach: from the arm at rest to a target in front at shoulder height"
    goal: {value: [0.55, 0.0], unit: m, source: "chosen: in front at shoulder height, 0.55 m (Fig. 3 gives no numbers)"}
    start: {value: rest, unit: "rest, rad, or a scenario name", source: "paper Fig. 3: motion from the arm at rest"}
    duration: {value: 3.0, unit: s, source: "chosen: the 3 s by which the hand must be on the goal"}
  upward:
    description: "Fig. 3, second reach: from the arm at rest to a target in front above shoulder height"
    goal: {value: [0.45, 0.25], unit: m, source: "chosen: in front, 0.25 m above the shoulder (Fig. 3 gives no numbers)"}
    start: {value: rest, unit: "rest, rad, or a scenario name", source: "paper Fig. 3: motion from the arm at rest"}
    duration: {value: 3.0, unit: s, source: "chosen: as forward"}
  downward:
    description: "Downward reach (w = w_down): from the hand where the forward reach left it, in front at shoulder height, to a low target"
    goal: {value: [0.40, -0.30], unit: m, source: "chosen: 0.33 m below and 0.15 m behind the start"}
    start: {value: forward, unit: "rest, rad, or a scenario name", source: "chosen: reaches chained as the goal publisher chains them (MODEL.md Start postures)"}
    duration: {value: 3.0, unit: s, source: "chosen: as forward"}
