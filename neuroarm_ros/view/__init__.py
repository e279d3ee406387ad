# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The live view of a running graph: a browser page and a Foxglove WebSocket server.

One process (``neuroarm view``, or ``neuroarm run --view``) joins the graph over rclpy and
serves

* a page on ``http://127.0.0.1:8080/`` (:mod:`.http`, the files in ``static/``): the stick
  figure, the hand path of the current reach with its minimum-jerk straight path, the hand
  speed, the activations and a status line, with goals set by a click and the plant's
  ``reset`` and ``pause`` as buttons. The page talks JSON over HTTP and server-sent events to
  this process, not the Foxglove protocol;
* the Foxglove WebSocket protocol on ``ws://127.0.0.1:8765`` (:mod:`.bridge`, through
  ``foxglove-sdk``): every topic of the graph as a channel with its ROS 2 schema
  (:mod:`.schema`), the messages as the CDR bytes rclpy receives.

:mod:`.state` is the page's picture of one arm (no rclpy); :mod:`.server` puts the pieces
together. Import :mod:`.server` explicitly: it needs rclpy and foxglove-sdk.
"""

from __future__ import annotations

from neuroarm_ros.view.schema import ros2msg_schema, SchemaError
from neuroarm_ros.view.state import ArmView

__all__ = ['ArmView', 'SchemaError', 'ros2msg_schema']
