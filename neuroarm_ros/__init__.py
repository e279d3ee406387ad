# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""neuroarm_ros: the Ogihara & Yamazaki neuro-musculo-skeletal arm as a ROS 2 service."""

__all__: list[str] = []
