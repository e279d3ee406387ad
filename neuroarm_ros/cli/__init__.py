# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The ``neuroarm`` command line: one module a verb, dispatched by :mod:`.main`."""

__all__: list[str] = []
