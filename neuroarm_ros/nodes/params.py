# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Node parameters: one table of specs a node, defaults from ``config/nodes.yaml``.

Each node lists its parameters as :class:`ParamSpec` (type, unit, range, whether it may change
at run time); the default of every parameter lives once, in the ``ros__parameters`` section of
``config/nodes.yaml`` for that node (a ``/**`` section holds what all nodes share).
:func:`declare` declares them with a ``ParameterDescriptor`` (range enforced by rclpy) and
registers one set-parameters callback that refuses bad values with a reason, at start-up
(raising :class:`ParameterError`) and at run time (``SetParametersResult``). A parameter
given at start-up (``--params-file``, ``-p``) that the node does not have is refused too,
naming the ones it has: a misspelt name is never ignored (the names given to every node,
which a node without use for them accepts, excepted).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
import math
from pathlib import Path
from typing import Any, NamedTuple

from rcl_interfaces.msg import (
    FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType,
    SetParametersResult)
from rclpy.exceptions import ParameterException
from rclpy.node import Node
from rclpy.parameter import Parameter

__all__ = ['ParamSpec', 'ParameterError', 'declare', 'node_defaults', 'nodes_yaml',
           'unknown_overrides']

_TYPES = {
    'double': ParameterType.PARAMETER_DOUBLE,
    'integer': ParameterType.PARAMETER_INTEGER,
    'string': ParameterType.PARAMETER_STRING,
    'bool': ParameterType.PARAMETER_BOOL,
    'double_array': ParameterType.PARAMETER_DOUBLE_ARRAY,
    'string_array': ParameterType.PARAMETER_STRING_ARRAY,
}
#: The array types: an empty default is declared dynamically typed (rclpy types [] as bytes).
_ARRAYS = ('double_array', 'string_array')


class ParameterError(ValueError):
    """A parameter value is refused; the message names it and what is accepted."""


class ParamSpec(NamedTuple):
    """What a node declares about one parameter.

    Attributes:
        name: parameter name.
        type: one of double, integer, string, bool, double_array, string_array.
        description: meaning, with the unit in brackets, e.g. ``'[s] command timeout'``.
        low, high: inclusive range for double and integer (None: unbounded).
        choices: accepted strings, for string parameters (empty: any).
        read_only: structural parameters fixed at start-up.
        check: extra check ``value -> reason or None``.
    """

    name: str
    type: str
    description: str
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False
    check: Callable[[Any], str | None] | None = None

    def descriptor(self) -> ParameterDescriptor:
        """The ROS descriptor: type, description (with unit), range, read-only flag."""
        text = self.description
        if self.choices:
            text += f' (one of: {", ".join(self.choices)})'
        desc = ParameterDescriptor(name=self.name, type=_TYPES[self.type],
                                   description=text, read_only=self.read_only)
        if self.type == 'double' and (self.low is not None or self.high is not None):
            desc.floating_point_range = [FloatingPointRange(
                from_value=float(-math.inf if self.low is None else self.low),
                to_value=float(math.inf if self.high is None else self.high), step=0.0)]
        if self.type == 'integer' and (self.low is not None or self.high is not None):
            desc.integer_range = [IntegerRange(
                from_value=int(-2**63 if self.low is None else self.low),
                to_value=int(2**63 - 1 if self.high is None else self.high), step=1)]
        return desc

    def refuse(self, value: Any) -> str | None:
        """The reason to refuse ``value``, or None if it is fine."""
        if self.type == 'double' and not math.isfinite(value):
            return f'{self.name} must be finite, got {value}'
        if self.type in ('double', 'integer'):
            if self.low is not None and value < self.low:
                return f'{self.name} must be >= {self.low}, got {value}'
            if self.high is not None and value > self.high:
                return f'{self.name} must be <= {self.high}, got {value}'
        if self.type in _ARRAYS:
            # declared dynamically typed if the default is empty: any type can come
            if isinstance(value, (str, bytes)) or not hasattr(value, '__iter__'):
                return f'{self.name} must be a list, got {value!r}'
            if self.type == 'double_array' and not all(
                    isinstance(v, float) and math.isfinite(v) for v in value):
                return f'{self.name} must be finite numbers, got {list(value)}'
            if self.type == 'string_array' and not all(isinstance(v, str) for v in value):
                return f'{self.name} must be strings, got {list(value)}'
        if self.choices and value not in self.choices:
            return f'{self.name} must be one of {", ".join(self.choices)}, got {value!r}'
        if self.check is not None:
            return self.check(value)
        return None


def nodes_yaml() -> Path:
    """The shipped ``config/nodes.yaml`` (source tree, ament share or NEUROARM_CONFIG_DIR)."""
    from neuroarm_ros.model.config import config_dir
    return config_dir() / 'nodes.yaml'


def node_defaults(node_name: str, path: Path | None = None) -> dict[str, Any]:
    """The defaults of ``node_name``: its ``ros__parameters`` over those of ``/**``."""
    path = nodes_yaml() if path is None else path
    from neuroarm_ros.model.config import safe_load
    with open(path, encoding='utf-8') as stream:
        data = safe_load(stream) or {}
    values: dict[str, Any] = {}
    for key in ('/**', node_name):
        section = data.get(key) or {}
        values.update(section.get('ros__parameters') or {})
    return values


def declare(node: Node, node_name: str, specs: Sequence[ParamSpec],
            on_change: Callable[[dict[str, Any]], None] | None = None,
            accepted: Collection[str] = ()) -> dict[str, Any]:
    """Declare ``specs`` on ``node`` with their defaults; return the values in force.

    Args:
        node: the node.
        node_name: the section of config/nodes.yaml holding the defaults.
        specs: the node's parameter table.
        on_change: called with ``{name: value}`` after accepted run-time changes.
        accepted: names the node accepts at start-up without declaring them: those given
            to every node (``neuroarm run``'s ``mode``, a parameters file's ``/**``
            section), for a node that has no use for them.

    Raises:
        ParameterError: a value given at start-up is refused (one line, names the value).
    """
    defaults = node_defaults(node_name)
    by_name = {spec.name: spec for spec in specs}
    missing = [spec.name for spec in specs if spec.name not in defaults]
    if missing:
        raise ParameterError(f'{nodes_yaml()}: no default for {node_name}.{missing[0]}')

    def validate(params: list[Parameter]) -> SetParametersResult:
        for param in params:
            spec = by_name.get(param.name)
            if spec is None:
                continue
            reason = spec.refuse(param.value)
            if reason is not None:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(validate)
    values = {}
    for spec in specs:
        default = defaults[spec.name]
        if spec.type == 'double' and isinstance(default, int):
            default = float(default)
        if spec.type == 'double_array':
            default = [float(v) for v in default]
        descriptor = spec.descriptor()
        if spec.type in _ARRAYS and not default:
            # rclpy types [] as a byte array; let the override bring its array
            descriptor.dynamic_typing = True
        try:
            param = node.declare_parameter(spec.name, default, descriptor)
        except ParameterException as exc:
            raise ParameterError(f'{node.get_name()}: {_one_line(exc, spec)}') from None
        values[spec.name] = param.value
        if spec.type in _ARRAYS:
            values[spec.name] = [] if param.value is None else list(param.value)
    unknown = unknown_overrides(node, {*by_name, *accepted})
    if unknown:
        raise ParameterError(
            f'{node.get_name()}: unknown parameter {unknown[0]!r}'
            + (f' (and {", ".join(map(repr, unknown[1:]))})' if unknown[1:] else '')
            + f'; {node.get_name()} has: {", ".join(sorted(by_name))}')
    if on_change is not None:
        def changed(params: list[Parameter]) -> None:
            on_change({p.name: p.value for p in params if p.name in by_name})
        node.add_post_set_parameters_callback(changed)
    return values


#: Parameters every rclpy node has, whatever its table.
_RCLPY_PARAMETERS = frozenset({'use_sim_time', 'start_type_description_service'})


def unknown_overrides(node: Node, known) -> list[str]:
    """The start-up parameters (``--params-file``, ``-p``) of ``node`` not in ``known``.

    The ``/**`` section of a parameters file gives its values to every node; a name there
    that none of the graph's nodes has is refused by each.
    """
    overrides = getattr(node, '_parameter_overrides', None) or {}
    return sorted(name for name in overrides
                  if name not in known and name not in _RCLPY_PARAMETERS)


def _one_line(exc: Exception, spec: ParamSpec) -> str:
    """A one-line reason for a refused start-up value."""
    text = str(exc.args[0]) if exc.args else type(exc).__name__
    text = text.splitlines()[0] if text else type(exc).__name__
    return f'invalid parameter {spec.name} ({spec.type}, {spec.description}): {text}'
