# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Live inspection of any ROS 2 graph: what ``neuroarm inspect`` is made of.

- :mod:`.rate`: period statistics from receipt times (no rclpy), as
  ros2cli's ``ROSTopicHz``.
- :mod:`.message`: message types by name and YAML of any message (no rclpy).
- :mod:`.graph`: the rclpy session that lists topics and chooses QoS; import
  it explicitly, it is not imported here so the pure parts work without rclpy.
- :mod:`.errors`: the one-line errors.
"""

from __future__ import annotations

from neuroarm_ros.inspect.errors import (InspectError, InspectTimeoutError, UnknownFieldError,
                                         UnknownTopicError, UnknownTypeError)
from neuroarm_ros.inspect.message import (import_message_type, message_to_plain,
                                          message_to_yaml)
from neuroarm_ros.inspect.rate import format_rate_stats, RateStatistics, RateStats

__all__ = [
    'InspectError',
    'InspectTimeoutError',
    'RateStatistics',
    'RateStats',
    'UnknownFieldError',
    'UnknownTopicError',
    'UnknownTypeError',
    'format_rate_stats',
    'import_message_type',
    'message_to_plain',
    'message_to_yaml',
]
