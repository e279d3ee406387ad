# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The signals as CDR bytes: packed as rclpy serializes, read as the readers read messages."""

from __future__ import annotations

import math
import threading
import time

from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from neuroarm_ros.model import load_arm
from neuroarm_ros.nodes.cdr import (
    clock_layout, JOINT_STATE_FIELDS, joint_state_layout, JointStateDecoder, point_layout,
    PointDecoder, stamp_of)
from neuroarm_ros.nodes.convert import (
    JointStateReader, JointStateWriter, MessageRejected, point_from_msg)
from neuroarm_ros.nodes.qos import SIGNAL_QOS

ARM = load_arm()
#: The layouts the nodes publish: (names, filled fields).
LAYOUTS = [
    (ARM.joint_names, JOINT_STATE_FIELDS),       # joint_states
    (ARM.muscle_names, ('position', 'effort')),  # muscle_states
    (ARM.joint_names, ('position',)),            # posture_state
    (ARM.joint_names, ('effort',)),              # torque_command
    (ARM.muscle_names, ('position',)),           # motor_command, motoneuron_state
]


def _groups(rng, names, fields):
    return [rng.normal(size=len(names)) if f in fields else None for f in JOINT_STATE_FIELDS]


def _typed(names, ns, groups):
    writer = JointStateWriter(names)
    return writer.fill(ns, *groups)


@pytest.mark.parametrize('names, fields', LAYOUTS)
def test_packed_joint_state_is_the_message_bit_for_bit(names, fields):
    layout = joint_state_layout(names, fields)
    rng = np.random.default_rng(7)
    for _ in range(200):
        ns = int(rng.integers(0, 2**45))
        groups = _groups(rng, names, fields)
        groups[0] = None if groups[0] is None else groups[0] * 10.0 ** rng.integers(-300, 300)
        back = deserialize_message(layout.pack(ns, *groups), JointState)
        assert back == _typed(names, ns, groups)
        for field, group in zip(JOINT_STATE_FIELDS, groups):
            if group is not None:      # the very bits, -0.0 and subnormals included
                assert np.array(getattr(back, field)).tobytes() == group.tobytes()


def test_packed_point_and_clock_are_the_messages():
    layout = point_layout('shoulder')
    msg = PointStamped()
    msg.header.frame_id = 'shoulder'
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345
    msg.point.x, msg.point.z = 0.1, -0.0
    assert deserialize_message(layout.pack(12_000_000_345, (0.1, 0.0, -0.0)),
                               PointStamped) == msg
    clock = Clock()
    clock.clock.sec, clock.clock.nanosec = 3, 5_000_000
    assert deserialize_message(clock_layout().pack(3_005_000_000), Clock) == clock


def test_pack_takes_non_finite_values_as_the_message_does():
    layout = joint_state_layout(ARM.joint_names, ('position',))
    groups = [np.array([-0.0, math.inf, math.nan]), None, None]
    back = deserialize_message(layout.pack(0, *groups), JointState)
    assert np.array(back.position).tobytes() == groups[0].tobytes()
    typed = _typed(ARM.joint_names, 0, groups)
    assert np.array(typed.position).tobytes() == groups[0].tobytes()


@pytest.mark.parametrize('names, fields', LAYOUTS)
def test_decoder_reads_its_layout_from_the_bytes(names, fields):
    decoder = JointStateDecoder(names, 'topic', fields)
    layout = joint_state_layout(names, fields)
    rng = np.random.default_rng(3)
    groups = _groups(rng, names, fields)
    for data in (layout.pack(5_000_000, *groups),
                 serialize_message(_typed(names, 5_000_000, groups))):
        assert decoder.decode(data) == 5_000_000
        assert decoder._msg is None             # the fast path
        for field, group in zip(JOINT_STATE_FIELDS, groups):
            if group is None:
                with pytest.raises(MessageRejected, match=f'{field} has 0 entries'):
                    decoder.read(field)
            else:
                assert decoder.read(field).tobytes() == group.tobytes()


def _js(names, ns=0, **fields):
    msg = JointState()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
    msg.name = list(names)
    for field, values in fields.items():
        setattr(msg, field, [float(v) for v in values])
    return msg


NAMES = ARM.joint_names


@pytest.mark.parametrize('msg', [
    _js(NAMES, 10, position=[1, 2, 3]),                                  # another layout
    _js(NAMES[::-1], 10, position=[3, 2, 1], velocity=[0] * 3, effort=[1] * 3),  # reordered
    _js(NAMES[:2], 10, position=[1, 2]),
    _js((*NAMES[:2], 'knee'), 10, position=[1, 2, 3]),
    _js(NAMES, 10, position=[1, 2], velocity=[0] * 3, effort=[1] * 3),
    _js(NAMES, 10, position=[1, math.nan, 3], velocity=[0] * 3, effort=[1] * 3),
    _js(NAMES, 10, position=[1, 2, 3], velocity=[0] * 3, effort=[1, math.inf, 3]),
])
def test_decoder_accepts_refuses_and_reorders_as_the_reader(msg):
    decoder = JointStateDecoder(NAMES, 'joint_states', JOINT_STATE_FIELDS)
    reader = JointStateReader(NAMES, 'joint_states')
    assert decoder.decode(serialize_message(msg)) == 10
    for field in JOINT_STATE_FIELDS:
        try:
            expected = reader.read(msg, field)
        except MessageRejected as exc:
            with pytest.raises(MessageRejected, match=f'^{exc}$'.replace('[', r'\[')
                               .replace(']', r'\]').replace('(', r'\(').replace(')', r'\)')):
                decoder.read(field)
        else:
            np.testing.assert_array_equal(decoder.read(field), expected)


@pytest.mark.parametrize('frame, point', [
    ('shoulder', (0.4, 0.0, -0.2)), ('', (0.4, 0.0, -0.2)), ('world', (0.4, 0.0, -0.2)),
    ('shoulder', (math.nan, 0.0, 0.1)), ('shoulder', (0.1, math.inf, 0.1)),
])
def test_point_decoder_is_point_from_msg(frame, point):
    msg = PointStamped()
    msg.header.frame_id = frame
    msg.header.stamp.sec = 2
    msg.point.x, msg.point.y, msg.point.z = point
    decoder = PointDecoder('hand', 'shoulder')
    try:
        expected = point_from_msg(msg, 'hand')
    except MessageRejected as exc:
        with pytest.raises(MessageRejected) as got:
            decoder.decode(serialize_message(msg))
        assert str(got.value) == str(exc)
    else:
        ns, xz = decoder.decode(serialize_message(msg))
        assert ns == 2_000_000_000
        np.testing.assert_array_equal(xz, expected)


def test_stamp_of():
    assert stamp_of(serialize_message(_js(NAMES, 1_005_000_000)), JointState) == 1_005_000_000


def _meaningful(data: bytes, layout) -> bytes:
    """``data`` with the layout's padding bytes zeroed (rclpy leaves them uninitialised)."""
    out, pos = bytearray(data[:layout.struct.size]), 0
    for item in layout.struct.format[1:].replace('s', 's ').replace('x', 'x ').replace(
            'I', 'I ').replace('i', 'i ').replace('d', 'd ').split():
        count, code = int(item[:-1] or 1), item[-1]
        size = {'s': 1, 'x': 1, 'i': 4, 'I': 4, 'd': 8}[code] * count
        if code == 'x':
            out[pos:pos + size] = bytes(size)
        pos += size
    return bytes(out)


def test_packed_bytes_are_what_a_typed_publication_puts_on_the_wire(ros_context):
    """The recorder gets the same bytes from the packed and the typed message (but padding)."""
    node = rclpy.create_node('cdr_wire', context=ros_context)
    got: list[bytes] = []
    node.create_subscription(JointState, 'cdr_wire', got.append, SIGNAL_QOS, raw=True)
    pub = node.create_publisher(JointState, 'cdr_wire', SIGNAL_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        deadline = time.monotonic() + 10.0
        while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            time.sleep(0.01)
        rng = np.random.default_rng(11)
        sent = []
        for names, fields in LAYOUTS:
            layout = joint_state_layout(names, fields)
            groups = _groups(rng, names, fields)
            pub.publish(_typed(names, 7_000_000, groups))
            pub.publish(layout.pack(7_000_000, *groups))
            sent.append(layout)
        deadline = time.monotonic() + 10.0
        while len(got) < 2 * len(sent) and time.monotonic() < deadline:
            time.sleep(0.01)
        assert len(got) == 2 * len(sent)
        for i, layout in enumerate(sent):
            typed, packed = got[2 * i], got[2 * i + 1]
            assert len(typed) == len(packed) == layout.struct.size
            assert _meaningful(typed, layout) == _meaningful(packed, layout) == packed
    finally:
        executor.shutdown()
        thread.join(timeout=5.0)
        node.destroy_node()
