# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Quality-of-service profiles of the neuroarm topics, one place for all nodes.

* Signals of the loop (joint_states, hand, muscle_states, posture_state, torque_command,
  motor_command, motoneuron_state): reliable, volatile, keep last 100. Reliable because
  lockstep waits for every command; a reliable writer drops what its history cannot hold
  before a reader acknowledges it, and 100 samples (0.5 s at 200 Hz, 50 ms of a lockstep
  burst) keep a recorder loss-free through scheduling stalls on a loaded machine.
* ``goal``: reliable, transient local, depth 1, so a late subscriber gets the current goal.
* ``clock``: best effort, keep last 1, as rclpy's TimeSource and rclcpp's ClockQoS expect.
* ``arm_markers`` and ``diagnostics``: reliable, keep last 1 / 10.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ['CLOCK_QOS', 'DIAGNOSTICS_QOS', 'GOAL_QOS', 'MARKER_QOS', 'SIGNAL_QOS']

#: The loop's signals: every tick matters (lockstep waits for each command).
SIGNAL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)

#: The goal: latched, so a node started later still gets the goal in force.
GOAL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)

#: Simulation time, as gazebo_ros and rclpy's TimeSource use it.
CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                       reliability=ReliabilityPolicy.BEST_EFFORT,
                       durability=DurabilityPolicy.VOLATILE)

#: Visualisation: only the newest picture matters.
MARKER_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)

#: Diagnostics at 1 Hz (plus event-driven updates).
DIAGNOSTICS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE)
