# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Message types by name and readable YAML of any message, without rclpy.

``rosidl_runtime_py`` (what ``ros2 topic echo`` uses) is not installable from
PyPI here, so this module does the same from what every generated Python
message class offers: ``get_fields_and_field_types()`` walked recursively, and
``importlib`` of ``<package>.msg`` for a type name such as
``geometry_msgs/msg/PointStamped``.
"""

from __future__ import annotations

import array
import importlib
import re
from typing import Any

import yaml

from neuroarm_ros.inspect.errors import UnknownFieldError, UnknownTypeError

__all__ = [
    'import_message_type',
    'is_message',
    'message_to_plain',
    'message_to_yaml',
    'resolve_field',
    'validate_field_path',
]

_TYPE_RE = re.compile(r'^([A-Za-z][A-Za-z0-9_]*)/(?:(msg)/)?([A-Z][A-Za-z0-9_]*)$')
_FIELD_RE = re.compile(r'^[a-z][a-z0-9_]*$')


def is_message(value: Any) -> bool:
    """Return True if ``value`` is a generated ROS 2 message (class or instance)."""
    return callable(getattr(value, 'get_fields_and_field_types', None))


def import_message_type(name: str) -> type:
    """Import the Python class of a message type name.

    Args:
        name: ``pkg/msg/Type`` as the graph reports it, or the short ``pkg/Type``.

    Returns:
        The generated message class.

    Raises:
        UnknownTypeError: If the name is malformed, its package is not
            installed, or the package has no such message.
    """
    match = _TYPE_RE.match(name or '')
    if match is None:
        raise UnknownTypeError(
            f'malformed message type {name!r}: expected pkg/msg/Type, '
            f'e.g. geometry_msgs/msg/PointStamped') from None
    package, _, type_name = match.groups()
    try:
        module = importlib.import_module(f'{package}.msg')
    except ImportError:
        raise UnknownTypeError(
            f'message type {package}/msg/{type_name} is not installed here '
            f'(cannot import {package}.msg)') from None
    cls = getattr(module, type_name, None)
    if cls is None or not isinstance(cls, type) or not is_message(cls):
        raise UnknownTypeError(
            f'package {package} has no message {type_name}') from None
    return cls


def _plain(value: Any, truncate_length: int | None) -> Any:
    if is_message(value):
        return {field: _plain(getattr(value, field), truncate_length)
                for field in value.get_fields_and_field_types()}
    if isinstance(value, (bytes, bytearray)):
        # An ``octet`` field is a bytes object of length 1; show numbers.
        if len(value) == 1:
            return value[0]
        value = list(value)
    if isinstance(value, str):
        if truncate_length is not None and len(value) > truncate_length:
            return value[:truncate_length] + '...'
        return value
    if isinstance(value, (list, tuple, array.array)) or hasattr(value, 'tolist'):
        if hasattr(value, 'tolist') and not isinstance(value, (list, tuple)):
            items = value.tolist()  # numpy array or scalar, array.array
            if not isinstance(items, list):
                return items
        else:
            items = list(value)
        truncated = truncate_length is not None and len(items) > truncate_length
        if truncated:
            items = items[:truncate_length]
        out = [_plain(item, truncate_length) for item in items]
        if truncated:
            out.append('...')
        return out
    return value


def message_to_plain(msg: Any, truncate_length: int | None = None) -> Any:
    """Convert a message (or a field value) to dicts, lists and scalars.

    Field order is the message definition's. Fixed arrays (numpy) and
    sequences (``array.array`` or lists) become lists; ``octet`` values become
    integers.

    Args:
        msg: A message instance, or any value found in one.
        truncate_length: Longest sequence or string shown in full; longer ones
            are cut and end with ``'...'``. None shows everything.

    Returns:
        A structure that ``yaml.safe_dump`` and ``json.dumps`` accept.
    """
    return _plain(msg, truncate_length)


def message_to_yaml(msg: Any, truncate_length: int | None = 128,
                    flow_style: bool = False) -> str:
    """Format a message as YAML text, as ``ros2 topic echo`` prints it.

    Args:
        msg: A message instance, or a field value.
        truncate_length: See :func:`message_to_plain`.
        flow_style: Print sequences inline (``[1.0, 2.0]``) instead of one a line.

    Returns:
        YAML text ending in a newline.
    """
    plain = message_to_plain(msg, truncate_length)
    text = yaml.safe_dump(plain, sort_keys=False, allow_unicode=True,
                          default_flow_style=None if flow_style else False,
                          width=10 ** 9)
    if text.endswith('\n...\n'):
        text = text[:-4]  # a lone scalar: drop YAML's document-end marker
    return text


def validate_field_path(msg_type: type, path: str) -> list[str]:
    """Check a dotted field path against a message type.

    Args:
        msg_type: The message class.
        path: For example ``header.stamp.sec``.

    Returns:
        The path split into field names.

    Raises:
        UnknownFieldError: If some part of the path is no field.
    """
    parts = path.split('.') if path else []
    value: Any = msg_type()
    for i, part in enumerate(parts):
        if not _FIELD_RE.match(part) or not is_message(value) \
                or part not in value.get_fields_and_field_types():
            where = '.'.join(parts[:i]) or msg_type.__name__
            known = (', '.join(value.get_fields_and_field_types())
                     if is_message(value) else 'none: not a message')
            raise UnknownFieldError(
                f'no field {part!r} in {where} (fields: {known})') from None
        value = getattr(value, part)
    return parts


def resolve_field(msg: Any, parts: list[str]) -> Any:
    """Return the value at a field path split by :func:`validate_field_path`."""
    value = msg
    for part in parts:
        value = getattr(value, part)
    return value
