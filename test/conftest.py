# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Shared pytest configuration: the launch-free ROS fixtures of neuroarm_ros.testing."""

pytest_plugins = ['neuroarm_ros.testing']
