# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The posture and motoneuron network nodes: inputs on topics -> outputs on topics; bad goals."""

from __future__ import annotations

import math
import time

from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState

from neuroarm_ros.model import load_arm
from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork
from neuroarm_ros.nodes.posture_network import PostureNetwork
from neuroarm_ros.nodes.qos import GOAL_QOS, SIGNAL_QOS
from neuroarm_ros.nodes.simtime import set_stamp, stamp_ns


GOAL = np.array([0.45, 0.20])


@pytest.fixture(scope='module')
def arm():
    return load_arm()


def _js(names, ns, position=None, effort=None):
    msg = JointState()
    msg.name = list(names)
    if position is not None:
        msg.position = [float(v) for v in position]
    if effort is not None:
        msg.effort = [float(v) for v in effort]
    set_stamp(msg.header.stamp, ns)
    return msg


def _point(x, z, ns=0, frame='shoulder'):
    msg = PointStamped()
    msg.header.frame_id = frame
    msg.point.x, msg.point.z = float(x), float(z)
    set_stamp(msg.header.stamp, ns)
    return msg


class _PostureRig:
    """A posture network with publishers for its inputs and probes on its outputs."""

    def __init__(self, ros, arm, mode='realtime', **params):
        overrides = [Parameter('mode', value=mode)]
        overrides += [Parameter(k, value=v) for k, v in params.items()]
        self.node = ros.add(PostureNetwork(arm, context=ros.context,
                                           parameter_overrides=overrides))
        self.js = ros.publisher(JointState, 'joint_states', SIGNAL_QOS)
        self.hand = ros.publisher(PointStamped, 'hand', SIGNAL_QOS)
        self.goal = ros.publisher(PointStamped, 'goal', GOAL_QOS)
        self.torque = ros.probe(JointState, 'torque_command', SIGNAL_QOS)
        self.state = ros.probe(JointState, 'posture_state', SIGNAL_QOS)
        ros.start()
        assert ros.wait_for(lambda: all(p.get_subscription_count() > 0
                                        for p in (self.js, self.hand, self.goal)), 5.0)
        self.arm = arm

    def tick(self, ns, state, names=None):
        out = self.arm.plant_outputs(state)
        names = names or self.arm.joint_names
        order = [self.arm.joint_names.index(n) for n in names]
        self.js.publish(_js(names, ns, state.q[order], out.T[order]))
        self.hand.publish(_point(*out.hand, ns=ns))


def test_posture_outputs_n_and_u_of_the_tick(ros, arm):
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rest = arm.rest_state()
    rig.tick(0, rest)
    assert rig.torque.wait(1, 5.0) and rig.state.wait(1, 5.0)
    out = arm.plant_outputs(rest)
    w = arm.weight(GOAL, out.hand)
    t_fb = arm.feedback_torque(out.T, np.zeros(8))
    u1 = arm.posture_step(rest.q, rest.q, out.hand, t_fb, GOAL, 0.0, w, arm.dt)
    n = arm.torque_command(u1, rest.q, w)
    msg = rig.torque.messages[0]
    assert stamp_ns(msg.header.stamp) == 0 and list(msg.name) == list(arm.joint_names)
    np.testing.assert_allclose(msg.effort, n, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rig.state.messages[0].position, rest.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rig.node.u, u1, rtol=0, atol=1e-12)


def test_posture_delta_origin_is_the_posture_when_the_goal_takes_effect(ros, arm):
    # docs/MODEL.md "The delta term": away from rest the origin (g - alpha)(u) of the goal's
    # first tick enters posture_step; a reset re-applies the goal from rest, origin ~0.
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    q = np.array([0.8, 1.3, 0.2])
    held = arm.rest_state()._replace(q=q)
    dt_ns = int(round(arm.dt * 1e9))
    rig.tick(dt_ns, held)
    assert rig.torque.wait(1, 5.0)
    out = arm.plant_outputs(held)
    w = arm.weight(GOAL, out.hand)
    t_fb = arm.feedback_torque(out.T, np.zeros(8))
    origin = arm.posture_origin(q)
    assert np.abs(origin).max() > 1.0
    np.testing.assert_allclose(rig.node.origin, origin, rtol=0, atol=1e-12)
    u1 = arm.posture_step(q, q, out.hand, t_fb, GOAL, 0.0, w, arm.dt, origin)
    literal = arm.posture_step(q, q, out.hand, t_fb, GOAL, 0.0, w, arm.dt)
    assert np.abs(u1 - literal).max() > 1e-3
    np.testing.assert_allclose(rig.node.u, u1, rtol=0, atol=1e-12)
    rig.tick(0, arm.rest_state())                  # earlier stamp: the plant was reset
    assert ros.wait_for(lambda: rig.node.resets == 1 and rig.node.t_goal_ns == 0, 5.0)
    assert np.abs(rig.node.origin).max() < 1e-12


def test_posture_second_goal_continues_the_delta_clock(ros, arm):
    # docs/MODEL.md "The delta clock": kappa(t) starts again with each goal, delta(t) runs
    # from the first goal on; a reset starts both again.
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rest = arm.rest_state()
    dt_ns = int(round(arm.dt * 1e9))
    for k in range(3):
        rig.tick(k * dt_ns, rest)
        assert rig.torque.wait(k + 1, 5.0)
    time.sleep(1.0 / rig.node.p['max_goal_rate'])
    second = np.array([0.40, -0.30])
    rig.goal.publish(_point(*second))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    u = rig.node.u.copy()
    rig.tick(3 * dt_ns, rest)
    assert rig.torque.wait(4, 5.0)
    assert rig.node.t_sequence_ns == 0 and rig.node.t_goal_ns == 3 * dt_ns
    out = arm.plant_outputs(rest)
    w = arm.weight(second, out.hand)
    t_fb = arm.feedback_torque(out.T, np.zeros(8))
    origin = arm.posture_origin(u)
    expected = arm.posture_step(u, rest.q, out.hand, t_fb, second, 0.0, w, arm.dt, origin,
                                3 * arm.dt)
    np.testing.assert_allclose(rig.node.u, expected, rtol=0, atol=1e-12)
    rig.tick(dt_ns, rest)                          # earlier stamp: the plant was reset
    assert ros.wait_for(lambda: rig.node.resets == 1 and rig.node.t_goal_ns == dt_ns, 5.0)
    assert rig.node.t_sequence_ns == dt_ns         # a new movement sequence


def test_posture_goal_takes_effect_at_the_tick_of_its_stamp(ros, arm):
    """A goal stamped t_3 switches at tick 3 however early it came; an old stamp, next tick."""
    rig = _PostureRig(ros, arm, max_goal_rate=1000.0)
    cmd = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
    assert ros.wait_for(lambda: cmd.get_subscription_count() > 0, 5.0)
    rest, dt_ns = arm.rest_state(), int(round(arm.dt * 1e9))
    second, third = np.array([0.40, -0.30]), np.array([0.50, 0.10])

    def tick(k):
        rig.tick(k * dt_ns, rest)
        assert rig.torque.wait(k + 1, 5.0), k
        cmd.publish(_js(arm.muscle_names, k * dt_ns, np.full(8, 0.1)))
        assert ros.wait_for(lambda: rig.node._cmd_ns == k * dt_ns, 5.0)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    tick(0)
    rig.goal.publish(_point(*second, ns=3 * dt_ns))     # early: for tick 3
    assert ros.wait_for(lambda: rig.node.accepted_goals == 2, 5.0)
    tick(1)
    tick(2)
    np.testing.assert_array_equal(rig.node.goal, GOAL)
    tick(3)
    np.testing.assert_array_equal(rig.node.goal, second)
    rig.goal.publish(_point(*third, ns=dt_ns))          # its tick is long computed: late
    assert ros.wait_for(lambda: rig.node.late_goals == 1, 5.0)
    tick(4)
    assert [(k, tuple(g)) for k, g in rig.node.goal_ticks] == [
        (0, tuple(GOAL)), (3, tuple(second)), (4, tuple(third))]
    assert rig.node.waited_out == 0


def test_posture_matches_reordered_joint_states_by_name(ros, arm):
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rest = arm.rest_state()
    rig.tick(0, rest, names=('wrist', 'shoulder', 'elbow'))
    assert rig.state.wait(1, 5.0)
    np.testing.assert_allclose(rig.state.messages[0].position, rest.q, rtol=0, atol=1e-12)
    assert sum(rig.node.rejected.values()) == 0


def test_posture_rejects_wrong_length_joint_states(ros, arm):
    rig = _PostureRig(ros, arm)
    rig.js.publish(_js(('shoulder', 'elbow'), 0, [0.1, 0.2], [0.0, 0.0]))
    assert ros.wait_for(lambda: rig.node.rejected['joint_states'] == 1, 5.0)
    time.sleep(0.05)
    assert len(rig.torque) == 0


def test_posture_outage_is_a_gap_in_simulation_time_not_a_pause(ros, arm):
    # docs/MODEL.md "Outages": commands back after more than outage_timeout (0.25 s) of
    # simulation without them -> the goal applies anew; a wall-time pause is no outage.
    rig = _PostureRig(ros, arm)
    cmd = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
    assert ros.wait_for(lambda: cmd.get_subscription_count() > 0, 5.0)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rest, dt_ns = arm.rest_state(), int(round(arm.dt * 1e9))
    for k in (0, 1):
        rig.tick(k * dt_ns, rest)
        assert rig.torque.wait(k + 1, 5.0)
        cmd.publish(_js(arm.muscle_names, k * dt_ns, np.full(8, 0.1)))
        assert ros.wait_for(lambda: rig.node._cmd_ns == k * dt_ns, 5.0)
        time.sleep(0.4)                               # wall time: a pause of the plant
    assert rig.node.outages == 0 and rig.node._next_goal is None
    late = 100 * dt_ns                                # 0.5 s of simulation later
    rig.tick(late, rest)
    assert rig.torque.wait(3, 5.0)
    cmd.publish(_js(arm.muscle_names, late, np.full(8, 0.1)))
    assert ros.wait_for(lambda: rig.node.outages == 1, 5.0)
    np.testing.assert_array_equal(rig.node._next_goal, GOAL)
    rig.tick(late + dt_ns, rest)
    assert ros.wait_for(lambda: rig.node.t_goal_ns == late + dt_ns, 5.0)
    assert rig.node.t_sequence_ns == 0                # a later goal of the same sequence


def test_posture_with_damping_reads_joint_velocities_for_n(ros, damped_network):
    # With damping b > 0, N = W (u - q) - alpha(q) + g(q) - b qd needs qd, so
    # joint_states without velocities are refused; with them N carries -b qd.
    arm = load_arm(network=damped_network)
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    state = arm.rest_state()._replace(qd=np.array([0.5, -0.3, 0.2]))
    out = arm.plant_outputs(state)
    rig.js.publish(_js(arm.joint_names, 0, state.q, out.T))          # no velocity
    assert ros.wait_for(lambda: rig.node.rejected['joint_states'] == 1, 5.0)
    msg = _js(arm.joint_names, 0, state.q, out.T)
    msg.velocity = [float(v) for v in state.qd]
    rig.js.publish(msg)
    rig.hand.publish(_point(*out.hand, ns=0))
    assert rig.torque.wait(1, 5.0)
    w = arm.weight(GOAL, out.hand)
    t_fb = arm.feedback_torque(out.T, np.zeros(8))
    u1 = arm.posture_step(state.q, state.q, out.hand, t_fb, GOAL, 0.0, w, arm.dt, qd=state.qd)
    n = arm.torque_command(u1, state.q, w, state.qd)
    np.testing.assert_allclose(rig.torque.messages[0].effort, n, rtol=0, atol=1e-12)
    still = arm.torque_command(u1, state.q, w)
    np.testing.assert_allclose(n - still, -arm.network.damping * state.qd, atol=1e-12)


@pytest.mark.parametrize('bad, reason', [
    (_point(math.nan, 0.2), 'not finite'),
    (_point(0.4, math.inf), 'not finite'),
    (_point(1.5, 0.0), 'outside the reachable workspace'),
    (_point(0.45, 0.2, frame='world'), "frame 'world' unknown"),
])
def test_bad_goal_is_rejected_counted_and_the_last_valid_goal_kept(ros, arm, bad, reason):
    rig = _PostureRig(ros, arm, max_goal_rate=1000.0)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rig.goal.publish(bad)
    assert ros.wait_for(lambda: rig.node.rejected['goal'] == 1, 5.0)
    assert reason in rig.node.inputs.last_reject
    np.testing.assert_array_equal(rig.node._next_goal, GOAL)
    rig.tick(0, arm.rest_state())
    assert rig.torque.wait(1, 5.0), 'the node stopped working after a bad goal'
    np.testing.assert_array_equal(rig.node.goal, GOAL)


def test_goal_flood_at_1khz_is_rate_limited_and_the_node_keeps_working(ros, arm):
    """At max_goal_rate 10 Hz accepted goals are >= 0.1 s apart (wall).

    So at any speed no more than 1 + 10 per second of the flood's wall span are accepted.
    """
    rig = _PostureRig(ros, arm)        # max_goal_rate 10 Hz (config/nodes.yaml)
    rate = rig.node.p['max_goal_rate']
    first = np.array([0.45, 0.20])
    rig.goal.publish(_point(*first))
    assert ros.wait_for(lambda: rig.node.accepted_goals == 1, 5.0)
    started = time.monotonic()
    for i in range(200):               # 0.2 s at 1 kHz of different, valid goals
        rig.goal.publish(_point(0.40 + 0.0002 * i, 0.10))
        time.sleep(0.001)
    ros.wait_for(lambda: rig.node.rejected['goal'] >= 100, 5.0)     # most of them, usually
    span = time.monotonic() - started
    accepted = rig.node.accepted_goals - 1
    refused = rig.node.rejected['goal']
    assert 0 <= accepted <= 1 + span * rate, f'{accepted} goals accepted in {span:.2f} s'
    assert accepted + refused <= 200
    if refused:
        assert f'more than {rate:g} goals/s' in rig.node.inputs.last_reject
    rig.tick(0, arm.rest_state())
    assert rig.torque.wait(1, 5.0), 'the node stopped working after the flood'


def test_lockstep_posture_waits_for_a_goal_then_for_the_previous_command(ros, arm):
    rig = _PostureRig(ros, arm, mode='lockstep', input_timeout=10.0)
    cmd = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
    rest = arm.rest_state()
    rig.tick(0, rest)
    time.sleep(0.1)
    assert len(rig.torque) == 0, 'lockstep computed before any goal'
    rig.goal.publish(_point(*GOAL))
    assert rig.torque.wait(1, 5.0)
    rig.tick(5_000_000, rest)          # tick 1 needs the motor command stamped t_0
    time.sleep(0.1)
    assert len(rig.torque) == 1
    assert ros.wait_for(lambda: cmd.get_subscription_count() > 0, 5.0)
    cmd.publish(_js(arm.muscle_names, 0, np.full(8, 0.2)))
    assert rig.torque.wait(2, 5.0)
    assert stamp_ns(rig.torque.messages[1].header.stamp) == 5_000_000


def test_motoneuron_outputs_y_of_the_tick_matched_by_name(ros, arm):
    node = ros.add(MotoneuronNetwork(arm, context=ros.context))
    js = ros.publisher(JointState, 'joint_states', SIGNAL_QOS)
    torque = ros.publisher(JointState, 'torque_command', SIGNAL_QOS)
    cmd = ros.probe(JointState, 'motor_command', SIGNAL_QOS)
    state = ros.probe(JointState, 'motoneuron_state', SIGNAL_QOS)
    ros.start()
    assert ros.wait_for(lambda: js.get_subscription_count() and torque.get_subscription_count(),
                        5.0)
    t = np.array([1.0, -2.0, 0.5])
    n = np.array([4.0, 3.0, -1.0])
    rest = arm.rest_state()
    js.publish(_js(arm.joint_names, 0, rest.q, t))
    names = ('elbow', 'wrist', 'shoulder')
    torque.publish(_js(names, 0, None, n[[1, 2, 0]]))
    assert cmd.wait(1, 5.0) and state.wait(1, 5.0)
    v1 = arm.motoneuron_step(np.zeros(8), n, arm.feedback_torque(t, np.zeros(8)), arm.dt)
    msg = cmd.messages[0]
    assert stamp_ns(msg.header.stamp) == 0 and list(msg.name) == list(arm.muscle_names)
    np.testing.assert_allclose(msg.position, arm.motor_command(v1), rtol=0, atol=1e-12)
    np.testing.assert_allclose(state.messages[0].position, 0.0)
    torque.publish(_js(('shoulder', 'elbow'), 5_000_000, None, [1.0, 2.0]))
    assert ros.wait_for(lambda: node.rejected['torque_command'] == 1, 5.0)
    assert len(cmd) == 1
