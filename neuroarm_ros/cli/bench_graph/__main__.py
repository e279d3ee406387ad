# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``python -m neuroarm_ros.cli.bench_graph``: the bench without the ``neuroarm`` dispatcher."""

import sys
import threading

from neuroarm_ros.cli.bench_graph import main

threading.current_thread().name = 'bench'
sys.exit(main())
