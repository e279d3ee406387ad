# ros__parameters of the neuroarm nodes: the one place for their defaults.
# The nodes read their defaults from here; `--ros-args --params-file FILE` (or
# `neuroarm run --params FILE`) overrides any of them. Units as in each node's
# parameter description (`ros2 param describe /plant command_timeout`).

/**:
  ros__parameters:
    mode: realtime          # realtime | lockstep (all nodes: the networks wait in lockstep)
    body_config: ''         # path of a body YAML; '' = config/body.yaml
    network_config: ''      # path of a network YAML; '' = config/network.yaml
    realtime_priority: 20   # realtime: SCHED_RR priority of each node process where permitted (root, CAP_SYS_NICE or an rtprio limit), else normal scheduling; 0 = normal (docs/TIMING.md)

plant:
  ros__parameters:
    command_timeout: 0.05   # s wall, realtime: no command of the tick this long after it was published -> stale, y = 0 (docs/TIMING.md)
    catch_up_window: 0.1    # s wall, realtime: a plant held up by its own process by at most this much catches up without a missed deadline (docs/TIMING.md)
    lockstep_timeout: 1.0   # s wall: lockstep, no motoneuron network publishing: wait for a tick's command before stepping on
    resend_period: 0.1      # s wall: the plant re-publishes a waiting tick this often
    real_time_factor: 1.0   # realtime: simulation s per wall s (1 = 200 Hz)
    duration: 0.0           # s simulation: stop stepping here; 0 = never
    start_subscribers: 2    # first step once joint_states has this many subscriptions
                            # (the two networks; neuroarm run adds 1 for the recorder)
    marker_rate: 30.0       # Hz wall, at most 30

posture_network:
  ros__parameters:
    max_goal_rate: 10.0     # Hz wall: goals coming faster are refused
    input_timeout: 0.25     # s wall: wait for the previous tick's motor command (lockstep: only with no motoneuron network)
    outage_timeout: 0.25    # s of simulation: a longer gap in motor-command stamps is an outage, the goal applies anew (chosen: y = 0 for 0.38 s recovers without it, 0.42 s does not; MODEL.md Outages)

motoneuron_network:
  ros__parameters: {}

goal_publisher:
  ros__parameters:
    goal: []                # [x, z] m in frame shoulder; [] = the sequence of goals_file
    goals_file: ''          # path of a goals YAML; '' = config/goals.yaml
    tolerance: 0.01         # m
    settle_time: 0.3        # s simulation
    timeout: 5.0            # s simulation
    goal_lead: 0.2          # s simulation, from the hand state that ended a reach to the next goal
    loop: false
    exit_when_done: false

bag_recorder:              # the recorder takes the /** names too, and has no use for them
  ros__parameters:
    bag: ''                  # path of the bag directory; '' = bags/<local time> below the working directory
    storage: mcap            # mcap | sqlite3 (mcap: what Jazzy's ros2 bag record writes)
    topics: []               # names to record; [] = the graph's topic table (neuroarm_ros/interface.py)
    compression: ''          # '' | zstd (MCAP chunks, about 3x smaller)
    regex: ''                # also record discovered topics whose full name matches; '' = none
    all_topics: false        # record every discovered topic (hidden ones excepted)
    split_duration: 0.0      # s of message time per file; 0 = one file
    split_size: 0            # bytes per file; 0 = one file
    flush_interval: 0.25     # s wall between seals of data to disk: a crash loses at most this (bag/writer.py DEFAULT_FLUSH_INTERVAL)
    depth: 1000              # messages a topic's subscription queue holds: the signals' publisher depth (5 s at 200 Hz, docs/INTERFACE.md Topics)
    executor: events         # events | single (rclpy's EventsExecutor: about 2x the throughput, docs/TIMING.md)
    discovery_period: 0.5    # s wall between graph discoveries (regex, all_topics, topics outside the table)
