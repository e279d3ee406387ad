# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""ROS 2 message schemas as ``ros2msg`` text, the form Foxglove and MCAP expect.

The text is the type's own ``.msg`` definition followed by each type it uses, every one
after a line of 80 ``=`` and ``MSG: pkg/msg/Type`` (the layout rosbag2 stores in its MCAP
schemas). Types of ROS 2 Jazzy's standard packages come from the rosbags typestore the
bag writer uses; any other type from the ``.msg`` files installed with its package
(``share/<pkg>/msg/<Type>.msg`` in the ament index). No rclpy.
"""

from __future__ import annotations

import functools
import os
from pathlib import Path
import sys

__all__ = ['ros2msg_schema', 'SchemaError']


class SchemaError(LookupError):
    """No message definition can be found for a type."""


def _msg_file(msgtype: str) -> Path:
    """The installed ``.msg`` file of ``pkg/msg/Type``."""
    pkg, _, name = msgtype.split('/')
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    for prefix in prefixes:
        path = Path(prefix) / 'share' / pkg / 'msg' / f'{name}.msg'
        if path.is_file():
            return path
    raise SchemaError(f'no message definition for {msgtype} (no share/{pkg}/msg/{name}.msg '
                      'in the ament prefixes)')


@functools.lru_cache(maxsize=None)
def ros2msg_schema(msgtype: str) -> str:
    """The ros2msg schema text of ``msgtype`` (``pkg/msg/Type``) with its dependencies.

    Raises:
        SchemaError: the type is unknown to the typestore and has no installed ``.msg``.
    """
    from rosbags.typesys import get_types_from_msg, get_typestore, Stores

    from neuroarm_ros.bag.writer import jazzy_typestore
    if msgtype.count('/') != 2:
        raise SchemaError(f'{msgtype!r} is not a message type name (pkg/msg/Type)')
    store = jazzy_typestore()
    if msgtype not in store.fielddefs:
        store = get_typestore(Stores.EMPTY)
        store.register(jazzy_typestore().fielddefs)
        pending = [msgtype]
        while pending:
            name = pending.pop()
            if name in store.fielddefs:
                continue
            types = get_types_from_msg(_msg_file(name).read_text(), name)
            store.register(types)
            for _, fields in types.values():
                for _, desc in fields:
                    pending.extend(_referenced(desc))
    try:
        return store.generate_msgdef(msgtype, ros_version=2)[0]
    except Exception as exc:   # noqa: B902 - rosbags raises several kinds
        raise SchemaError(f'no message definition for {msgtype}: {exc}') from None


def _referenced(desc) -> list[str]:
    """The message type names a rosbags field description refers to."""
    found = []
    stack = [desc]
    while stack:
        item = stack.pop()
        if isinstance(item, tuple):
            stack.extend(item)
        elif isinstance(item, str) and item.count('/') == 2:
            found.append(item)
    return found
