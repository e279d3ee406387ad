# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Errors of the model library: each message names the value and what is accepted."""

from __future__ import annotations

__all__ = ['ConfigError', 'GoalError', 'ModelError']


class ModelError(ValueError):
    """Base class of the model library's errors."""


class ConfigError(ModelError):
    """A configuration file is missing, malformed or holds an invalid value."""


class GoalError(ModelError):
    """A goal point is not finite or lies outside the reachable workspace."""
