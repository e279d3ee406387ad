# The default goal sequence of goal_publisher (neuroarm run without --goal).
# Points of the hand in frame shoulder: origin at the shoulder joint, x forward, z up, metres.
# The arm reaches about 0.77 m; these lie 0.30-0.65 m from the shoulder, in front of it.
frame: shoulder
goals:
  - [0.45, 0.20]    # forward and up
  - [0.55, -0.10]   # forward, a little below the shoulder
  - [0.35, 0.30]    # up, close to the head
  - [0.40, -0.35]   # down in front of the body
