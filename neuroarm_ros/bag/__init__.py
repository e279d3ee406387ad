# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Bags of neuroarm runs: writing with bounded crash loss, repair, reading, analysis.

No rclpy anywhere in this subpackage: ``neuroarm analyze`` runs where ROS is not
installed. Modules: ``writer`` (BagWriter: MCAP/sqlite3, splits, periodic sealing),
``repair`` (rebuild a bag after a SIGKILL), ``reader`` (open, read, info),
``analysis`` (reaches and metrics), ``figures`` (the Fig. 3 layout), ``export`` (CSV),
``synthetic`` (bags from simulated arrays), ``errors``, ``metadata``.
"""

from __future__ import annotations

from neuroarm_ros.bag.errors import BagContentError, BagError, BagExistsError
from neuroarm_ros.bag.errors import BagFormatError, BagNotClosedError, BagNotFoundError
from neuroarm_ros.bag.repair import repair_bag
from neuroarm_ros.bag.writer import BagWriter

__all__ = [
    'BagContentError',
    'BagError',
    'BagExistsError',
    'BagFormatError',
    'BagNotClosedError',
    'BagNotFoundError',
    'BagWriter',
    'repair_bag',
]
