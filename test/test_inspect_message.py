# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Unit tests of type lookup and YAML formatting of ``neuroarm inspect echo`` (no graph)."""

from __future__ import annotations

import math

from geometry_msgs.msg import PointStamped, PoseWithCovariance
import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import Byte, Float64, String
import yaml

from neuroarm_ros.inspect.errors import UnknownFieldError, UnknownTypeError
from neuroarm_ros.inspect.message import (import_message_type, message_to_plain,
                                          message_to_yaml, resolve_field,
                                          validate_field_path)

__all__: list[str] = []


@pytest.mark.parametrize('name', ['geometry_msgs/msg/PointStamped', 'geometry_msgs/PointStamped'])
def test_import_by_name(name):
    """Long and short type names import the class."""
    assert import_message_type(name) is PointStamped


@pytest.mark.parametrize('name, match', [
    ('PointStamped', 'malformed'),
    ('geometry_msgs/msg/', 'malformed'),
    ('', 'malformed'),
    ('geometry_msgs/srv/PointStamped', 'malformed'),
    ('nope_msgs/msg/Thing', 'not installed'),
    ('std_msgs/msg/Nope', 'has no message'),
])
def test_bad_type_names_are_one_clear_error(name, match):
    """Malformed or missing types raise UnknownTypeError."""
    with pytest.raises(UnknownTypeError, match=match):
        import_message_type(name)


def test_yaml_round_trip_keeps_values_and_field_order():
    """The YAML loads back to the message values in definition order."""
    msg = JointState(name=['shoulder', 'elbow'], position=[0.25, -0.5], effort=[1e-3, 2.0])
    msg.header.frame_id = 'a: b'
    msg.header.stamp.sec = 12
    text = message_to_yaml(msg)
    back = yaml.safe_load(text)
    assert list(back) == ['header', 'name', 'position', 'velocity', 'effort']
    assert back == {
        'header': {'stamp': {'sec': 12, 'nanosec': 0}, 'frame_id': 'a: b'},
        'name': ['shoulder', 'elbow'],
        'position': [0.25, -0.5],
        'velocity': [],
        'effort': [1e-3, 2.0],
    }
    assert '- shoulder\n- elbow\n' in text  # block style, one item a line


def test_flow_style_prints_sequences_inline():
    """Flow style puts a sequence on one line."""
    msg = JointState(name=['a'], position=[1.0, 2.0])
    assert 'position: [1.0, 2.0]' in message_to_yaml(msg, flow_style=True)


def test_fixed_arrays_octets_and_special_values():
    """Fixed arrays, octets, nan, inf and bool-like strings survive."""
    pose = PoseWithCovariance()
    pose.covariance[0] = 0.5
    plain = message_to_plain(pose)
    assert plain['covariance'][0] == 0.5 and len(plain['covariance']) == 36
    assert plain['pose']['orientation'] == {'x': 0.0, 'y': 0.0, 'z': 0.0, 'w': 1.0}
    assert message_to_plain(Byte(data=b'\x05')) == {'data': 5}
    back = yaml.safe_load(message_to_yaml(Float64(data=math.nan)))
    assert math.isnan(back['data'])
    assert yaml.safe_load(message_to_yaml(Float64(data=-math.inf))) == {'data': -math.inf}
    assert yaml.safe_load(message_to_yaml(String(data='yes'))) == {'data': 'yes'}


def test_long_sequences_and_strings_are_truncated():
    """Sequences and strings beyond the limit end in ...."""
    msg = JointState(position=[float(k) for k in range(200)])
    msg.header.frame_id = 'f' * 300
    cut = message_to_plain(msg, truncate_length=128)
    assert len(cut['position']) == 129 and cut['position'][-1] == '...'
    assert cut['position'][127] == 127.0
    assert cut['header']['frame_id'] == 'f' * 128 + '...'
    full = message_to_plain(msg, truncate_length=None)
    assert len(full['position']) == 200


def test_field_paths():
    """Field paths resolve, and bad ones name the known fields."""
    parts = validate_field_path(PointStamped, 'point.x')
    msg = PointStamped()
    msg.point.x = 0.3
    assert resolve_field(msg, parts) == 0.3
    assert message_to_yaml(resolve_field(msg, parts)) == '0.3\n'
    assert validate_field_path(PointStamped, 'header.stamp.sec') == ['header', 'stamp', 'sec']
    with pytest.raises(UnknownFieldError, match="no field 'w' in point"):
        validate_field_path(PointStamped, 'point.w')
    with pytest.raises(UnknownFieldError, match="no field 'sec' in header"):
        validate_field_path(PointStamped, 'header.sec')
    with pytest.raises(UnknownFieldError, match='not a message'):
        validate_field_path(PointStamped, 'point.x.y')
