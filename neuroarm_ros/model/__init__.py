# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The neuro-musculo-skeletal arm model as pure numpy (no rclpy).

Parts, one module each: config (loading and validation), skeleton (Eq. 1),
passive_torque (Eq. 2-3), muscles (Eq. 4-6), posture (Eq. 9-11, 10*),
motoneuron (Eq. 12-14), arm (the assembled model), reference (the coupled RK4
solver), pipeline (the stamped-tick solver the node graph equals), backend (the
single-sample steps a tick, numpy or compiled), metrics.
"""

from neuroarm_ros.model.arm import Arm, load_arm, PlantOutputs, PlantState
from neuroarm_ros.model.errors import ConfigError, GoalError, ModelError

__all__ = ['Arm', 'ConfigError', 'GoalError', 'ModelError', 'PlantOutputs', 'PlantState',
           'load_arm']
