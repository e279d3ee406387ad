# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The goal publisher: latched goals, moving on when settled or timed out, reset."""

from __future__ import annotations

import time

from geometry_msgs.msg import PointStamped
import pytest
from rclpy.parameter import Parameter

from neuroarm_ros.model import load_arm
from neuroarm_ros.nodes.goal_publisher import GoalPublisher
from neuroarm_ros.nodes.qos import GOAL_QOS, SIGNAL_QOS
from neuroarm_ros.nodes.simtime import set_stamp


DT = 5_000_000


@pytest.fixture(scope='module')
def arm():
    return load_arm()


def _hand(x, z, ns):
    msg = PointStamped()
    msg.header.frame_id = 'shoulder'
    msg.point.x, msg.point.z = float(x), float(z)
    set_stamp(msg.header.stamp, ns)
    return msg


@pytest.fixture
def rig(ros, arm, tmp_path):
    path = tmp_path / 'goals.yaml'
    path.write_text('frame: shoulder\ngoals:\n  - [0.45, 0.20]\n  - [0.55, -0.10]\n')
    node = ros.add(GoalPublisher(arm, context=ros.context, parameter_overrides=[
        Parameter('goals_file', value=str(path)), Parameter('settle_time', value=0.1),
        Parameter('timeout', value=1.0), Parameter('exit_when_done', value=True)]))
    goals = ros.probe(PointStamped, 'goal', GOAL_QOS)      # joins late: gets the latched goal
    hand = ros.publisher(PointStamped, 'hand', SIGNAL_QOS)
    ros.start()
    assert ros.wait_for(lambda: hand.get_subscription_count() > 0, 5.0)
    return node, goals, hand


def test_first_goal_is_latched_for_late_subscribers(rig):
    node, goals, _ = rig
    assert goals.wait(1, 5.0)
    msg = goals.messages[0]
    assert msg.header.frame_id == 'shoulder'
    assert (msg.point.x, msg.point.z) == (0.45, 0.20)


def test_settled_hand_moves_on_then_timeout_ends_the_sequence(ros, rig):
    node, goals, hand = rig
    assert goals.wait(1, 5.0)
    ns = 0
    for _ in range(30):                     # 0.15 s within 5 mm of goal 1: reached
        hand.publish(_hand(0.453, 0.20, ns))
        ns += DT
        time.sleep(0.001)
    assert goals.wait(2, 5.0)
    assert (goals.last.point.x, goals.last.point.z) == (0.55, -0.10)
    assert ros.wait_for(lambda: len(node.reaches) == 1, 5.0)
    assert node.reaches[0].reached and abs(node.reaches[0].error - 0.003) < 1e-9
    assert 'reach 1/2 (0.450, 0.200) m: reached' in node.reaches[0].describe(2)
    for _ in range(260):                    # 1.3 s far from goal 2 (goal_lead 0.2 s on)
        hand.publish(_hand(0.20, -0.70, ns))
        ns += DT
        time.sleep(0.001)
    assert ros.wait_for(lambda: len(node.reaches) == 2, 5.0)
    assert not node.reaches[1].reached and node.done
    assert ros.wait_for(node.finished.done, 5.0)        # exit_when_done


def test_plant_reset_restarts_the_sequence(ros, rig):
    node, goals, hand = rig
    # Each goal must have reached the probe before the next is published: the goal topic
    # keeps only the newest goal (depth 1), so goals published back to back can merge.
    assert goals.wait(1, 5.0)
    ns = 0
    for _ in range(30):
        hand.publish(_hand(0.45, 0.20, ns))
        ns += DT
        time.sleep(0.001)
    assert ros.wait_for(lambda: node.index == 1, 5.0)
    assert goals.wait(2, 5.0)
    hand.publish(_hand(0.20, -0.70, 0))     # time jumped back: the plant was reset
    assert ros.wait_for(lambda: node.index == 0, 5.0)
    assert goals.wait(3, 5.0)
    assert (goals.last.point.x, goals.last.point.z) == (0.45, 0.20)
