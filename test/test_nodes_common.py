# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The shared node pieces: name matching, points and goals, parameters, sim time."""

from __future__ import annotations

import math

from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
import yaml

from neuroarm_ros import interface
from neuroarm_ros.model import load_arm
from neuroarm_ros.model.config import config_dir
from neuroarm_ros.nodes.bag_recorder import BagRecorder
from neuroarm_ros.nodes.common import COMMON_PARAMS, StartupError
from neuroarm_ros.nodes.convert import (
    goal_from_msg, GoalRejected, JointStateReader, JointStateWriter, MessageRejected)
from neuroarm_ros.nodes.goal_publisher import GoalPublisher
from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork
from neuroarm_ros.nodes.params import node_defaults
from neuroarm_ros.nodes.plant import Plant
from neuroarm_ros.nodes.posture_network import PostureNetwork
from neuroarm_ros.nodes.simtime import dt_ns, set_stamp, stamp_ns, to_time


NAMES = ('shoulder', 'elbow', 'wrist')
NODE_CLASSES = (Plant, PostureNetwork, MotoneuronNetwork, GoalPublisher)
#: Every node run_node runs: the graph's and the recorder (which accepts COMMON_PARAMS).
PROCESS_CLASSES = (*NODE_CLASSES, BagRecorder)


@pytest.fixture(scope='module')
def arm():
    return load_arm()


def _js(names, position):
    msg = JointState()
    msg.name = list(names)
    msg.position = [float(v) for v in position]
    return msg


def test_reader_same_order_passes_values_through():
    reader = JointStateReader(NAMES, 'joint_states')
    np.testing.assert_array_equal(reader.read(_js(NAMES, [1, 2, 3]), 'position'), [1, 2, 3])


def test_reader_reorders_by_name():
    reader = JointStateReader(NAMES, 'joint_states')
    msg = _js(('wrist', 'shoulder', 'elbow'), [3, 1, 2])
    np.testing.assert_array_equal(reader.read(msg, 'position'), [1, 2, 3])
    # the cached permutation is used again, and a switch back is noticed
    np.testing.assert_array_equal(reader.read(msg, 'position'), [1, 2, 3])
    np.testing.assert_array_equal(reader.read(_js(NAMES, [1, 2, 3]), 'position'), [1, 2, 3])


@pytest.mark.parametrize('names, values, match', [
    (('shoulder', 'elbow'), [1, 2], '2 names, expected 3'),
    (('shoulder', 'elbow', 'wrist', 'finger'), [1, 2, 3, 4], '4 names'),
    (('shoulder', 'elbow', 'knee'), [1, 2, 3], 'unknown names'),
    (('shoulder', 'shoulder', 'elbow'), [1, 2, 3], 'duplicated'),
    ((), [1, 2, 3], '0 names'),
    (NAMES, [1, 2], 'position has 2 entries'),
    (NAMES, [1, math.nan, 3], 'non-finite'),
    (NAMES, [1, math.inf, 3], 'non-finite'),
])
def test_reader_refuses_what_it_cannot_match(names, values, match):
    reader = JointStateReader(NAMES, 'joint_states')
    with pytest.raises(MessageRejected, match=match):
        reader.read(_js(names, values), 'position')


def test_writer_fills_stamp_and_arrays():
    writer = JointStateWriter(NAMES)
    msg = writer.fill(1_005_000_000, np.array([1.0, 2.0, 3.0]), None, np.zeros(3))
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (1, 5_000_000)
    assert list(msg.name) == list(NAMES)
    assert list(msg.position) == [1.0, 2.0, 3.0] and list(msg.effort) == [0.0] * 3


def test_simtime_round_trip():
    assert dt_ns(0.005) == 5_000_000
    assert stamp_ns(to_time(123_456_789_012)) == 123_456_789_012
    stamp = to_time(0)
    set_stamp(stamp, 7 * 5_000_000)
    assert stamp_ns(stamp) == 35_000_000


def _goal(x, z, frame='shoulder', y=0.0):
    msg = PointStamped()
    msg.header.frame_id = frame
    msg.point.x, msg.point.y, msg.point.z = x, y, z
    return msg


def test_goal_accepted_in_shoulder_frame(arm):
    np.testing.assert_array_equal(goal_from_msg(_goal(0.45, 0.2), arm), [0.45, 0.2])
    np.testing.assert_array_equal(goal_from_msg(_goal(0.45, 0.2, frame=''), arm), [0.45, 0.2])


@pytest.mark.parametrize('msg, match', [
    (_goal(math.nan, 0.2), 'not finite'),
    (_goal(0.4, math.inf), 'not finite'),
    (_goal(0.4, 0.2, y=math.nan), 'not finite'),
    (_goal(2.0, 0.0), 'outside the reachable workspace'),
    (_goal(0.45, 0.2, frame='world'), "frame 'world' unknown"),
])
def test_goal_refused(arm, msg, match):
    with pytest.raises(GoalRejected, match=match):
        goal_from_msg(msg, arm)


@pytest.mark.parametrize('cls', PROCESS_CLASSES)
def test_every_parameter_has_one_default_in_nodes_yaml(cls):
    defaults = node_defaults(cls.NAME)
    declared = {spec.name for spec in COMMON_PARAMS + cls.PARAMS}
    assert declared == set(defaults), 'config/nodes.yaml and the node table disagree'


class _UniqueKeyLoader(yaml.SafeLoader):
    """A YAML loader that refuses a key given twice in one mapping (safe_load keeps the last)."""

    def construct_mapping(self, node, deep=False):
        keys = [self.construct_object(k, deep=deep) for k, _ in node.value]
        twice = sorted({k for k in keys if keys.count(k) > 1})
        assert not twice, f'config/nodes.yaml line {node.start_mark.line + 1}: {twice} twice'
        return super().construct_mapping(node, deep=deep)


def test_nodes_yaml_holds_exactly_one_default_for_every_param_spec():
    """Each ParamSpec of each node has one default in config/nodes.yaml, and nothing else is.

    Common parameters in the ``/**`` section, a node's own in its section, never both; no
    section of a node the graph (and its recorder) does not have; no parameter no node
    declares.
    """
    text = (config_dir() / 'nodes.yaml').read_text(encoding='utf-8')
    doc = yaml.load(text, Loader=_UniqueKeyLoader)
    sections = {name: (section or {}).get('ros__parameters') for name, section in doc.items()}
    assert {cls.NAME for cls in NODE_CLASSES} == set(interface.NODE_NAMES)
    assert BagRecorder.NAME == interface.RECORDER
    assert set(sections) == {'/**', *interface.NODE_NAMES, interface.RECORDER}
    assert all(isinstance(params, dict) for params in sections.values()), sections
    common = [spec.name for spec in COMMON_PARAMS]
    assert sorted(sections['/**']) == sorted(common) and len(set(common)) == len(common)
    for cls in PROCESS_CLASSES:
        own = [spec.name for spec in cls.PARAMS]
        assert len(set(own)) == len(own), f'{cls.NAME}: a ParamSpec given twice'
        assert not set(own) & set(common), f'{cls.NAME}: shadows a common parameter'
        assert sorted(sections[cls.NAME]) == sorted(own), cls.NAME


@pytest.mark.parametrize('cls', NODE_CLASSES)
def test_node_declares_defaults_with_descriptors(ros_context, arm, cls):
    node = cls(arm, context=ros_context)
    try:
        defaults = node_defaults(cls.NAME)
        for spec in COMMON_PARAMS + cls.PARAMS:
            value = node.get_parameter(spec.name).value
            expected = defaults[spec.name]
            if spec.type == 'double_array':
                value = [] if value is None else list(value)
            assert value == expected, spec.name
            desc = node.describe_parameter(spec.name)
            assert desc.description and desc.read_only == spec.read_only
            if spec.type == 'double' and spec.low is not None:
                assert desc.floating_point_range[0].from_value == spec.low
    finally:
        node.destroy_node()


@pytest.mark.parametrize('cls, name, value, match', [
    (Plant, 'command_timeout', -1.0, 'command_timeout'),
    (Plant, 'marker_rate', 100.0, 'marker_rate'),
    (Plant, 'mode', 'fast', 'must be one of realtime, lockstep'),
    (Plant, 'command_timeout', 'soon', 'command_timeout'),
    (PostureNetwork, 'max_goal_rate', 0.0, 'max_goal_rate'),
    (GoalPublisher, 'goal', [5.0, 5.0], 'outside the reachable workspace'),
    (GoalPublisher, 'goal', 5.0, 'goal must be a list'),
    (GoalPublisher, 'goals_file', '/nonexistent/goals.yaml', 'cannot read goals'),
    (MotoneuronNetwork, 'network_config', '/nonexistent/network.yaml', 'motoneuron_network'),
    (PostureNetwork, 'network_config', str(config_dir() / 'variants' / 'network_round4.yaml'),
     'realtime needs every loop delay >= 1 tick'),
])
def test_invalid_start_up_value_is_refused_in_one_line(
        ros_context, arm, cls, name, value, match):
    use_arm = None if name.endswith('_config') else arm
    with pytest.raises(StartupError, match=match) as info:
        cls(use_arm, context=ros_context, parameter_overrides=[Parameter(name, value=value)])
    assert '\n' not in str(info.value)


def test_run_time_change_refused_with_reason_or_applied(ros_context, arm):
    node = Plant(arm, context=ros_context)
    try:
        result = node.set_parameters([Parameter('command_timeout', value=-0.5)])[0]
        assert not result.successful and 'command_timeout' in result.reason
        result = node.set_parameters([Parameter('command_timeout', value=0.2)])[0]
        assert result.successful and node.p['command_timeout'] == 0.2
        result = node.set_parameters([Parameter('mode', value='lockstep')])[0]
        assert not result.successful          # read only
        assert node.p['mode'] == 'realtime'
    finally:
        node.destroy_node()


def test_goals_file_errors_name_the_goal(tmp_path, arm):
    from neuroarm_ros.nodes.goal_publisher import load_goals
    path = tmp_path / 'goals.yaml'
    path.write_text('goals:\n  - [0.45, 0.2]\n  - [3.0, 0.0]\n')
    with pytest.raises(StartupError, match='goal 2: goal .* outside'):
        load_goals(path, arm)
    path.write_text('goals: 3\n')
    with pytest.raises(StartupError, match='non-empty list'):
        load_goals(path, arm)
    path.write_text('frame: world\ngoals: [[0.45, 0.2]]\n')
    with pytest.raises(StartupError, match="frame 'world'"):
        load_goals(path, arm)


def test_shipped_goals_are_in_the_documented_region(arm):
    from neuroarm_ros.model.config import config_dir
    from neuroarm_ros.nodes.goal_publisher import load_goals
    goals = load_goals(config_dir() / 'goals.yaml', arm)
    assert 3 <= len(goals) <= 4
    for x, z in goals:
        assert 0.30 <= math.hypot(x, z) <= 0.65 and -0.45 <= z <= 0.40 and x > 0
