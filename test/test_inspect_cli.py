# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Tests of ``neuroarm inspect`` argument parsing and QoS choice (no graph needed)."""

from __future__ import annotations

import argparse

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from neuroarm_ros.cli import inspect as inspect_verb
from neuroarm_ros.inspect.graph import (choose_qos, configure_environment, Endpoint,
                                        qos_summary)

__all__: list[str] = []


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='neuroarm inspect')
    inspect_verb.add_arguments(parser)
    return parser


def test_graph_options_work_before_and_after_the_command():
    """--domain, --timeout and --namespace parse in either position."""
    before = _parser().parse_args(['--domain', '7', '--timeout', '2', '-n', 'arm1',
                                   'echo', 'joint_states'])
    after = _parser().parse_args(['echo', 'joint_states', '--domain', '7', '--timeout', '2',
                                  '--namespace', '/arm1/'])
    for args in (before, after):
        assert (args.domain, args.timeout, args.namespace) == (7, 2.0, '/arm1')
    plain = _parser().parse_args(['topics'])
    assert (plain.domain, plain.timeout, plain.namespace) == (None, None, '/')


@pytest.mark.parametrize('argv', [
    ['goal', 'nan', '0.1'],
    ['goal', '0.3'],
    ['goal', '0.3', '0.1', '--frame', ' '],
    ['--domain', '300', 'topics'],
    ['topics', '--timeout', '0'],
    ['hz', '/x', '--window', '0'],
    ['echo', '/x', 'nope_msgs/msg/Thing'],
    ['echo', '/x', '--count', '-1'],
    ['--namespace', 'bad name', 'topics'],
    ['frobnicate'],
])
def test_bad_arguments_exit_with_status_2(argv, capsys):
    """Bad arguments end in argparse's status 2, without a traceback."""
    with pytest.raises(SystemExit) as exc:
        _parser().parse_args(argv)
    assert exc.value.code == 2
    assert 'Traceback' not in capsys.readouterr().err


def test_goal_accepts_negative_coordinates_and_a_frame():
    """Negative positionals are numbers, not options."""
    args = _parser().parse_args(['goal', '-0.25', '0.4', '--frame', 'world'])
    assert (args.x, args.z, args.frame, args.topic) == (-0.25, 0.4, 'world', 'goal')


def test_once_and_count_together_are_refused(capsys):
    """--once and --count conflict: status 2."""
    args = _parser().parse_args(['echo', '/x', '--once', '--count', '3'])
    assert inspect_verb.run(args) == 2
    assert 'not both' in capsys.readouterr().err


def _endpoint(reliable: bool, latched: bool) -> Endpoint:
    qos = QoSProfile(
        depth=1,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
    return Endpoint('/n', 'std_msgs/msg/Float64', 'publisher', qos)


@pytest.mark.parametrize('pubs, subs, reliable, latched, source', [
    ([(True, True)], [], True, True, 'publishers'),
    ([(True, True), (True, False)], [], True, False, 'publishers'),
    ([(False, False), (True, True)], [], False, False, 'publishers'),
    ([], [(True, True)], True, True, 'subscriptions'),
    ([], [], True, False, 'defaults'),
])
def test_qos_follows_the_publishers(pubs, subs, reliable, latched, source):
    """The subscription QoS is what every publisher (or subscription) satisfies."""
    choice = choose_qos([_endpoint(*p) for p in pubs], [_endpoint(*s) for s in subs])
    assert (choice.profile.reliability == ReliabilityPolicy.RELIABLE) is reliable
    assert (choice.profile.durability == DurabilityPolicy.TRANSIENT_LOCAL) is latched
    assert choice.source == source


def test_qos_options_override_the_choice():
    """Explicit --qos-* options win over the graph."""
    choice = choose_qos([_endpoint(True, True)], reliability='best_effort',
                        durability='volatile', depth=3)
    assert choice.profile.reliability == ReliabilityPolicy.BEST_EFFORT
    assert choice.profile.durability == DurabilityPolicy.VOLATILE
    assert choice.profile.depth == 3
    assert qos_summary(choice.profile).startswith('BEST_EFFORT VOLATILE history=KEEP_LAST(3)')


def test_inspect_goes_on_the_network_boundary_of_neuroarm_ros_network():
    """The session's environment is the network module's: this machine only by default."""
    env = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET', 'ROS_LOCALHOST_ONLY': '0'}
    notes = configure_environment(env)
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'SYSTEM_DEFAULT'
    assert env['FASTRTPS_DEFAULT_PROFILES_FILE'].endswith('fastdds_localhost.xml')
    assert 'ROS_LOCALHOST_ONLY' not in env and 'this machine only' in notes[0]
