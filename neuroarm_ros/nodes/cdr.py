# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The hot messages on the wire: CDR bytes packed and read without a message object.

At 200 Hz rclpy spends more per message converting between Python message objects and C
(a generated ``__init__`` and checking setters a field, a message) than the nodes spend on
the arithmetic. The graph's own signals have a fixed layout (fixed names, fixed array
lengths, a fixed frame), so each is one :class:`struct.Struct` (:class:`CdrLayout`):

* publishing: :meth:`CdrLayout.pack` gives the serialized message (``Publisher.publish``
  accepts bytes) -- the same message rclpy would serialize, field for field; the alignment
  padding, which rclpy's serializer leaves as whatever was in its buffer, is zero;
* subscribing (``raw=True``): :class:`JointStateDecoder` and :class:`PointDecoder` read a
  message of the graph's layout (the expected names in order, the expected array lengths,
  the frame) straight from its bytes. Any other message is deserialized and goes through
  :class:`~neuroarm_ros.nodes.convert.JointStateReader` /
  :func:`~neuroarm_ros.nodes.convert.point_from_msg` as before, so what is accepted,
  refused (with which reason) and reordered is unchanged.

Layouts are plain little-endian CDR (encapsulation ``00 01 00 00``, what Fast DDS writes):
alignment relative to the end of the encapsulation, strings as a uint32 length (with the
terminating NUL) and the bytes, sequences as a uint32 count and the elements. Each layout
checks itself against rclpy at construction: rclpy deserializes its bytes to exactly the
message meant (``test/test_nodes_cdr.py`` also compares the bytes with what a typed
publication puts on the wire: equal but for the padding).
"""

from __future__ import annotations

from collections.abc import Sequence
import math
import struct

from geometry_msgs.msg import PointStamped
import numpy as np
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from neuroarm_ros.nodes.convert import JointStateReader, MessageRejected, point_from_msg
from neuroarm_ros.nodes.simtime import set_stamp, stamp_ns

__all__ = ['CDR_LE', 'CdrLayout', 'JOINT_STATE_FIELDS', 'JointStateDecoder', 'PointDecoder',
           'clock_layout', 'joint_state_layout', 'point_layout', 'stamp_of']

#: The encapsulation header of little-endian plain CDR.
CDR_LE = b'\x00\x01\x00\x00'
#: The JointState arrays, in message order.
JOINT_STATE_FIELDS = ('position', 'velocity', 'effort')
_STAMP = struct.Struct('<iI')


def stamp_of(data: bytes, msg_type) -> int:
    """The stamp (integer ns) of serialized ``data`` of a message that begins with a stamp."""
    if data[:4] == CDR_LE and len(data) >= 12:
        sec, nanosec = _STAMP.unpack_from(data, 4)
        return sec * 1_000_000_000 + nanosec
    msg = deserialize_message(data, msg_type)
    return stamp_ns(msg.clock if isinstance(msg, Clock) else msg.header.stamp)


class CdrLayout:
    """The serialized form of one fixed-layout message: a stamp, constants, float64 values.

    Built by :func:`joint_state_layout`, :func:`point_layout`, :func:`clock_layout`.

    Attributes:
        fields: the names of the value groups, in message order.
        data: the bytes of the last :meth:`pack` (what a resend publishes again).
    """

    def __init__(self) -> None:
        """An empty layout: the encapsulation and the stamp (body offsets 0-7)."""
        self._fmt = ['<4siI']
        self._args: list = [CDR_LE, 0, 0]
        self._fixed: list[int] = [0]
        self._pos = 8           # body offset (after the encapsulation)
        self._slots: dict[str, slice] = {}
        self.fields: tuple[str, ...] = ()
        self.struct: struct.Struct | None = None
        self.data = b''

    # --- building ---------------------------------------------------------------------------
    def _align(self, size: int) -> None:
        pad = -self._pos % size
        if pad:
            self._fmt.append(f'{pad}x')
            self._pos += pad

    def _const(self, data: bytes) -> None:
        self._fmt.append(f'{len(data)}s')
        self._fixed.append(len(self._args))
        self._args.append(data)
        self._pos += len(data)

    def _u32(self, value: int) -> None:
        self._align(4)
        self._const(struct.pack('<I', value))

    def _string(self, text: str) -> None:
        data = text.encode() + b'\0'
        self._u32(len(data))
        self._const(data)

    def _doubles(self, field: str, n: int) -> None:
        if n:
            self._align(8)
            self._fmt.append(f'{n}d')
            self._slots[field] = slice(len(self._args), len(self._args) + n)
            self._args.extend([0.0] * n)
            self._pos += 8 * n
        self.fields += (field,)

    def _done(self, typed, values: dict[str, list[float]]) -> CdrLayout:
        """Compile; check against rclpy with ``typed`` holding ``values``, stamped."""
        self.struct = struct.Struct(''.join(self._fmt))
        self._fixed_parts = tuple((i, self._args[i]) for i in self._fixed)
        ns = 1_234_567_890_123
        set_stamp(typed.clock if isinstance(typed, Clock) else typed.header.stamp, ns)
        data = self.pack(ns, *[values[f] for f in self.fields])
        back = deserialize_message(data, type(typed))
        if back != typed:
            raise ValueError(f'{type(typed).__name__}: packed bytes are not its serialization')
        self.pack(0, *[[0.0] * len(values[f]) for f in self.fields])
        return self

    # --- use --------------------------------------------------------------------------------
    def pack(self, ns: int, *values) -> bytes:
        """The serialized message stamped ``ns`` (integer) with a value group a field.

        Each group is a sequence of floats (an array or a list) of the field's length,
        written bit for bit (non-finite values too, as the generated message takes them).
        """
        args = self._args
        args[1], args[2] = divmod(ns, 1_000_000_000)
        for field, group in zip(self.fields, values):
            slot = self._slots.get(field)
            if slot is None:
                continue
            args[slot] = group.tolist() if isinstance(group, np.ndarray) else list(group)
        self.data = data = self.struct.pack(*args)
        return data

    def unpack(self, data: bytes) -> tuple | None:
        """The parts of ``data`` (for :meth:`stamp`, :meth:`values`); None: another layout."""
        if len(data) < self.struct.size:
            return None
        # (rclpy's serialize_message may add bytes after the message: not part of it)
        parts = self.struct.unpack_from(data)
        for i, expected in self._fixed_parts:
            if parts[i] != expected:
                return None
        return parts

    @staticmethod
    def stamp(parts: tuple) -> int:
        """Integer ns of the time in unpacked ``parts``."""
        return parts[1] * 1_000_000_000 + parts[2]

    def values(self, parts: tuple, field: str) -> tuple | None:
        """The values of ``field`` in unpacked ``parts`` (None: empty in this layout)."""
        slot = self._slots.get(field)
        return None if slot is None else parts[slot]


def joint_state_layout(names: Sequence[str], fields: Sequence[str],
                       frame_id: str = '') -> CdrLayout:
    """sensor_msgs/JointState with ``names``; ``fields`` of ``len(names)`` entries, the rest empty.

    :meth:`CdrLayout.pack` takes one group for each of position, velocity, effort (any
    value for an empty one, e.g. None).
    """
    layout, n = CdrLayout(), len(names)
    layout._string(frame_id)
    layout._u32(n)
    for name in names:
        layout._string(name)
    typed = JointState()
    typed.header.frame_id = frame_id
    typed.name = list(names)
    values = {}
    for field in JOINT_STATE_FIELDS:
        count = n if field in fields else 0
        layout._u32(count)
        layout._doubles(field, count)
        values[field] = [math.pi * (i + 1) * (-1) ** i for i in range(count)]
        setattr(typed, field, values[field])
    return layout._done(typed, values)


def point_layout(frame_id: str) -> CdrLayout:
    """geometry_msgs/PointStamped in ``frame_id``; one group ``point``: (x, y, z)."""
    layout = CdrLayout()
    layout._string(frame_id)
    layout._doubles('point', 3)
    typed = PointStamped()
    typed.header.frame_id = frame_id
    typed.point.x, typed.point.y, typed.point.z = math.pi, -math.e, 0.1
    return layout._done(typed, {'point': [math.pi, -math.e, 0.1]})


def clock_layout() -> CdrLayout:
    """rosgraph_msgs/Clock: the stamp only."""
    return CdrLayout()._done(Clock(), {})


class JointStateDecoder:
    """Reads serialized JointState bytes by name, as :class:`JointStateReader` reads messages.

    Args:
        names: the expected names, in the order the values are returned.
        topic: the topic (names the error).
        fields: the fields the graph's publisher of the topic fills (``len(names)`` entries
            each, the others empty): a message of this layout is read from its bytes, any
            other is deserialized and read by :class:`JointStateReader`.
    """

    def __init__(self, names: Sequence[str], topic: str,
                 fields: Sequence[str] = JOINT_STATE_FIELDS):
        """Prepare the fast path for messages of the graph's own layout."""
        self.reader = JointStateReader(names, topic)
        self.topic = topic
        self.n = len(names)
        self._layout = joint_state_layout(names, fields)
        self._parts: tuple = ()
        self._msg: JointState | None = None

    def decode(self, data: bytes) -> int:
        """Take serialized ``data`` for :meth:`read`; return its stamp (integer ns).

        Raises:
            rclpy.exceptions.RCLError (and the like): bytes rclpy cannot deserialize.
        """
        parts = self._layout.unpack(data)
        if parts is not None:
            self._parts, self._msg = parts, None
            return CdrLayout.stamp(parts)
        self._msg = deserialize_message(data, JointState)
        return stamp_ns(self._msg.header.stamp)

    def read(self, field: str) -> np.ndarray:
        """The values of ``field`` of the decoded message in expected name order.

        Raises:
            MessageRejected: as :meth:`JointStateReader.read` (names, length, finiteness).
        """
        if self._msg is not None:
            return self.reader.read(self._msg, field)
        values = self._layout.values(self._parts, field)
        if values is None:      # empty in the graph's layout
            raise MessageRejected(f'{self.topic}: {field} has 0 entries for {self.n} names')
        for v in values:
            if not math.isfinite(v):
                raise MessageRejected(f'{self.topic}: {field} holds a non-finite value')
        return np.array(values)


class PointDecoder:
    """Reads serialized PointStamped bytes as :func:`point_from_msg` reads messages."""

    def __init__(self, topic: str, frame_id: str):
        """Prepare the fast path for points in ``frame_id`` (the graph's frame)."""
        self.topic = topic
        self._layout = point_layout(frame_id)

    def decode(self, data: bytes) -> tuple[int, np.ndarray]:
        """Stamp (integer ns) and (x, z) of serialized ``data``.

        Raises:
            MessageRejected: unknown frame or a non-finite coordinate (the text of
                :func:`point_from_msg`).
        """
        parts = self._layout.unpack(data)
        if parts is None:
            msg = deserialize_message(data, PointStamped)
            return stamp_ns(msg.header.stamp), point_from_msg(msg, self.topic)
        x, y, z = self._layout.values(parts, 'point')
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            raise MessageRejected(f'{self.topic}: point ({x}, {y}, {z}) is not finite')
        return CdrLayout.stamp(parts), np.array([x, z])
