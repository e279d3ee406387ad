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
from neuroarm_ros.nodes.tickjoin import input_delays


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


def _by_stamp(probe):
    return {stamp_ns(m.header.stamp): m for m in probe.messages}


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
        self.cmd = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
        self.torque = ros.probe(JointState, 'torque_command', SIGNAL_QOS)
        self.state = ros.probe(JointState, 'posture_state', SIGNAL_QOS)
        ros.start()
        assert ros.wait_for(lambda: all(p.get_subscription_count() > 0 for p in (
            self.js, self.hand, self.goal, self.cmd)), 5.0)
        self.arm = arm
        self.ros = ros
        self.dt_ns = int(round(arm.dt * 1e9))
        #: ticks from the plant's state to the posture network's tick that uses it
        self.a = input_delays(arm.delays)['posture_network']['joint_states']
        #: ticks from a motor command to the posture network's tick that uses it
        self.ae = input_delays(arm.delays)['posture_network']['motor_command']

    def torque_at(self, tick, timeout=5.0):
        """The torque_command of ``tick`` (waits for it)."""
        ns = tick * self.dt_ns
        assert self.ros.wait_for(lambda: ns in _by_stamp(self.torque), timeout), tick
        return _by_stamp(self.torque)[ns]

    def state_at(self, tick, timeout=5.0):
        """The posture_state (u) of ``tick`` (waits for it)."""
        ns = tick * self.dt_ns
        assert self.ros.wait_for(lambda: ns in _by_stamp(self.state), timeout), tick
        return np.array(_by_stamp(self.state)[ns].position)

    def command(self, tick, y):
        """Publish the motor command y of ``tick``."""
        self.cmd.publish(_js(self.arm.muscle_names, tick * self.dt_ns, y))

    def drive(self, tick, state, y):
        """The plant's tick and the motor command of the same tick; wait for tick + a."""
        self.tick(tick * self.dt_ns, state)
        self.command(tick, y)
        return self.torque_at(tick + self.a)

    def tick(self, ns, state, names=None):
        out = self.arm.plant_outputs(state)
        names = names or self.arm.joint_names
        order = [self.arm.joint_names.index(n) for n in names]
        self.js.publish(_js(names, ns, state.q[order], out.T[order]))
        self.hand.publish(_point(*out.hand, ns=ns))


def test_posture_outputs_n_and_u_of_the_tick(ros, arm):
    """Tick 0: u_0 = q_0 and N_0; ticks 1..a use P_0 and y_0 (before tick 0: tick 0)."""
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rest = arm.rest_state()
    out = arm.plant_outputs(rest)
    w = arm.weight(GOAL, out.hand)
    rig.tick(0, rest)
    msg = rig.torque_at(0)
    assert list(msg.name) == list(arm.joint_names)
    np.testing.assert_allclose(msg.effort, arm.torque_command(rest.q, rest.q, w), atol=1e-12)
    np.testing.assert_allclose(rig.state_at(0), rest.q, rtol=0, atol=1e-12)
    time.sleep(0.05)
    assert len(rig.torque) == 1, 'tick 1 computed without the motor command it uses'
    y0 = np.full(8, 0.1)
    rig.command(0, y0)
    t_fb = arm.feedback_torque(out.T, y0)
    u = rest.q
    for m in range(1, rig.a + 1):
        u = arm.posture_step(u, rest.q, out.hand, t_fb, GOAL, (m - 1) * arm.dt, w, arm.dt)
        np.testing.assert_allclose(rig.torque_at(m).effort, arm.torque_command(u, rest.q, w),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(rig.state_at(m), u, rtol=0, atol=1e-12)
    time.sleep(0.05)
    assert len(rig.torque) == rig.a + 1, 'a tick computed before the plant state it uses'


def test_posture_delta_origin_is_the_posture_when_the_goal_takes_effect(ros, arm):
    # docs/MODEL.md "The delta term": away from rest the origin (g - alpha)(u) of the goal's
    # first tick enters posture_step; a reset re-applies the goal from rest, origin ~0.
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    q = np.array([0.8, 1.3, 0.2])
    held = arm.rest_state()._replace(q=q)
    rig.tick(rig.dt_ns, held)                      # joins at tick 1: its origin
    rig.torque_at(1)
    out = arm.plant_outputs(held)
    w = arm.weight(GOAL, out.hand)
    origin = arm.posture_origin(q)
    assert np.abs(origin).max() > 1.0
    np.testing.assert_allclose(rig.node.origin, origin, rtol=0, atol=1e-12)
    y = np.full(8, 0.1)
    rig.command(1, y)
    t_fb = arm.feedback_torque(out.T, y)
    u2 = arm.posture_step(q, q, out.hand, t_fb, GOAL, 0.0, w, arm.dt, origin)
    literal = arm.posture_step(q, q, out.hand, t_fb, GOAL, 0.0, w, arm.dt)
    assert np.abs(u2 - literal).max() > 1e-3
    np.testing.assert_allclose(rig.state_at(2), u2, rtol=0, atol=1e-12)
    rig.tick(0, arm.rest_state())                  # earlier stamp: the plant was reset
    assert ros.wait_for(lambda: rig.node.resets == 1 and rig.node.t_goal_ns == 0, 5.0)
    assert np.abs(rig.node.origin).max() < 1e-12


def test_posture_second_goal_continues_the_delta_clock(ros, arm):
    # docs/MODEL.md "The delta clock": kappa(t) starts again with each goal; delta(t) runs
    # from the first goal on in a movement sequence (config delta_clock); a reset starts both
    # again. The step from the goal's tick g is its first: w from the hand the network sees
    # then (the plant's of tick g + 1 - a), the origin from u_g.
    rig = _PostureRig(ros, arm)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rest, y = arm.rest_state(), np.full(8, 0.1)
    for k in range(3):
        rig.drive(k, rest, y)
    g = 3 + rig.a                                  # not computed yet: the next tick is g
    time.sleep(1.0 / rig.node.p['max_goal_rate'])
    second = np.array([0.40, -0.30])
    rig.goal.publish(_point(*second, ns=g * rig.dt_ns))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rig.drive(3, rest, y)
    rig.drive(4, rest, y)
    assert rig.node.t_sequence_ns == 0 and rig.node.t_goal_ns == g * rig.dt_ns
    out = arm.plant_outputs(rest)
    u_g = rig.state_at(g)
    expected = arm.posture_step(u_g, rest.q, out.hand, arm.feedback_torque(out.T, y), second,
                                0.0, arm.weight(second, out.hand), arm.dt,
                                arm.posture_origin(u_g), g * arm.dt)
    np.testing.assert_allclose(rig.state_at(g + 1), expected, rtol=0, atol=1e-12)
    rig.tick(rig.dt_ns, rest)                      # earlier stamp: the plant was reset
    assert ros.wait_for(lambda: rig.node.resets == 1 and rig.node.t_goal_ns == rig.dt_ns, 5.0)
    assert rig.node.t_sequence_ns == rig.dt_ns     # a new movement sequence


def test_posture_after_a_reset_a_goal_before_the_first_tick_waits_for_its_stamp(ros, arm):
    """The goal in force applies from tick 0 of the new run; one stamped later, at its tick.

    The goal publisher restarts its sequence when it sees the reset, stamped ``goal_lead``
    on; that goal can reach the network before the new run's first tick is computed (here:
    after the reset's joint_states, before its hand). It must not take the old goal's place
    at tick 0, or the run waits for its tick (lockstep: the plant went stale).
    """
    rig = _PostureRig(ros, arm, max_goal_rate=1000.0)
    rest, y = arm.rest_state(), np.full(8, 0.1)
    out = arm.plant_outputs(rest)
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    for k in range(3):
        rig.drive(k, rest, y)
    rig.js.publish(_js(arm.joint_names, 0, rest.q, out.T))    # the reset, its hand to come
    assert ros.wait_for(lambda: rig.node.resets == 1, 5.0)
    rig.torque.clear()
    second, switch = np.array([0.40, -0.30]), 6
    rig.goal.publish(_point(*second, ns=switch * rig.dt_ns))
    assert ros.wait_for(lambda: rig.node.accepted_goals == 2, 5.0)
    rig.hand.publish(_point(*out.hand, ns=0))
    np.testing.assert_allclose(
        rig.torque_at(0).effort,
        arm.torque_command(rest.q, rest.q, arm.weight(GOAL, out.hand)), rtol=0, atol=1e-12)
    for k in range(switch):
        rig.drive(k, rest, y)
    assert rig.node.goal_ticks == [(0, tuple(GOAL)), (switch, tuple(second))]


def test_posture_goal_takes_effect_at_the_tick_of_its_stamp(ros, arm):
    """A goal stamped t_g switches at tick g however early it came; an old stamp, next tick."""
    rig = _PostureRig(ros, arm, max_goal_rate=1000.0)
    rest, y = arm.rest_state(), np.full(8, 0.1)
    second, third = np.array([0.40, -0.30]), np.array([0.50, 0.10])
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rig.drive(0, rest, y)
    g = rig.a + 2
    rig.goal.publish(_point(*second, ns=g * rig.dt_ns))     # early: for tick g
    assert ros.wait_for(lambda: rig.node.accepted_goals == 2, 5.0)
    rig.drive(1, rest, y)
    rig.drive(2, rest, y)
    np.testing.assert_array_equal(rig.node.goal, GOAL)      # computed up to tick a + 2 = g
    rig.drive(3, rest, y)
    np.testing.assert_array_equal(rig.node.goal, second)    # the step from g: u_{g+1}
    rig.goal.publish(_point(*third, ns=rig.dt_ns))          # its tick is long computed: late
    assert ros.wait_for(lambda: rig.node.late_goals == 1, 5.0)
    rig.drive(4, rest, y)
    assert [(k, tuple(goal)) for k, goal in rig.node.goal_ticks] == [
        (0, tuple(GOAL)), (g, tuple(second)), (g + 1, tuple(third))]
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
    rig.goal.publish(_point(*GOAL))
    assert ros.wait_for(lambda: rig.node._next_goal is not None, 5.0)
    rest, y = arm.rest_state(), np.full(8, 0.1)
    for k in (0, 1):
        rig.drive(k, rest, y)
        time.sleep(0.4)                               # wall time: a pause of the plant
    assert rig.node.outages == 0 and rig.node._next_goal is None
    late = 100                                        # 0.5 s of simulation later
    rig.tick(late * rig.dt_ns, rest)                  # the ticks between: lost, skipped
    assert ros.wait_for(lambda: rig.node.skipped > 0, 5.0)
    rig.command(late + rig.a - rig.ae, y)             # what the tick using P_late needs
    assert ros.wait_for(lambda: rig.node.outages == 1, 5.0)
    rig.torque_at(late + rig.a)
    assert rig.node.t_goal_ns == (late + rig.a - 1) * rig.dt_ns   # applied anew, that step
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
    w = arm.weight(GOAL, out.hand)
    n = arm.torque_command(state.q, state.q, w, state.qd)
    np.testing.assert_allclose(rig.torque_at(0).effort, n, rtol=0, atol=1e-12)
    still = arm.torque_command(state.q, state.q, w)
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


def test_lockstep_posture_waits_for_a_goal_then_for_the_motor_command(ros, arm):
    """And at the start of a run for y_0 and y_1: proof that both network links deliver."""
    rig = _PostureRig(ros, arm, mode='lockstep', input_timeout=10.0)
    rest = arm.rest_state()
    rig.tick(0, rest)
    time.sleep(0.1)
    assert len(rig.torque) == 0, 'lockstep computed before any goal'
    rig.goal.publish(_point(*GOAL))
    time.sleep(0.1)
    assert len(rig.torque) == 0, 'tick 0 computed before motor_command was proven'
    rig.command(0, np.full(8, 0.2))
    rig.torque_at(0)
    rig.tick(rig.dt_ns, rest)          # tick 1 uses y_0, and waits for y_1 (the answer to N_0)
    time.sleep(0.1)
    assert len(rig.torque) == 1, 'tick 1 computed before torque_command was proven'
    rig.command(1, np.full(8, 0.2))
    rig.torque_at(1 + rig.a)


def test_motoneuron_outputs_y_of_the_tick_matched_by_name(ros, arm):
    """Tick 0: v_0 = 0 at once; tick 1 from N_{1-i}, T_{1-a}, y_0 (before 0: tick 0)."""
    node = ros.add(MotoneuronNetwork(arm, context=ros.context))
    js = ros.publisher(JointState, 'joint_states', SIGNAL_QOS)
    torque = ros.publisher(JointState, 'torque_command', SIGNAL_QOS)
    cmd = ros.probe(JointState, 'motor_command', SIGNAL_QOS)
    state = ros.probe(JointState, 'motoneuron_state', SIGNAL_QOS)
    ros.start()
    assert ros.wait_for(lambda: js.get_subscription_count() and torque.get_subscription_count(),
                        5.0)
    d = input_delays(arm.delays)['motoneuron_network']
    dt_ns = int(round(arm.dt * 1e9))
    t = np.array([1.0, -2.0, 0.5])
    n = np.array([4.0, 3.0, -1.0])
    rest = arm.rest_state()
    js.publish(_js(arm.joint_names, 0, rest.q, t))
    assert cmd.wait(1, 5.0) and state.wait(1, 5.0)
    y0 = arm.motor_command(np.zeros(8))
    assert stamp_ns(cmd.messages[0].header.stamp) == 0
    np.testing.assert_allclose(cmd.messages[0].position, y0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(state.messages[0].position, 0.0)
    names = ('elbow', 'wrist', 'shoulder')
    torque.publish(_js(names, max(1 - d['torque_command'], 0) * dt_ns, None, n[[1, 2, 0]]))
    if d['joint_states'] == 0:
        js.publish(_js(arm.joint_names, dt_ns, rest.q, t))
    assert cmd.wait(2, 5.0)
    v1 = arm.motoneuron_step(np.zeros(8), n, arm.feedback_torque(t, y0), arm.dt)
    msg = _by_stamp(cmd)[dt_ns]
    assert list(msg.name) == list(arm.muscle_names)
    np.testing.assert_allclose(msg.position, arm.motor_command(v1), rtol=0, atol=1e-12)
    torque.publish(_js(('shoulder', 'elbow'), 2 * dt_ns, None, [1.0, 2.0]))
    assert ros.wait_for(lambda: node.rejected['torque_command'] == 1, 5.0)
    assert len(cmd) == 2


def test_motoneuron_answers_a_resent_tick_with_every_command_held_oldest_first(ros, arm):
    """A plant whose motor_command link matched after y_0 went out still gets y_0."""
    ros.add(MotoneuronNetwork(arm, context=ros.context))
    js = ros.publisher(JointState, 'joint_states', SIGNAL_QOS)
    torque = ros.publisher(JointState, 'torque_command', SIGNAL_QOS)
    cmd = ros.probe(JointState, 'motor_command', SIGNAL_QOS)
    ros.start()
    assert ros.wait_for(lambda: js.get_subscription_count() and torque.get_subscription_count(),
                        5.0)
    dt_ns = int(round(arm.dt * 1e9))
    d = input_delays(arm.delays)['motoneuron_network']
    rest = arm.rest_state()
    t = np.zeros(3)
    js.publish(_js(arm.joint_names, 0, rest.q, t))
    assert cmd.wait(1, 5.0)
    torque.publish(_js(arm.joint_names, max(1 - d['torque_command'], 0) * dt_ns, None,
                       np.ones(3)))
    if d['joint_states'] == 0:
        js.publish(_js(arm.joint_names, dt_ns, rest.q, t))
    assert cmd.wait(2, 5.0)
    newest = 0 if d['joint_states'] else dt_ns
    js.publish(_js(arm.joint_names, newest, rest.q, t))      # the plant resends its tick
    assert cmd.wait(4, 5.0)
    stamps = [stamp_ns(m.header.stamp) for m in cmd.messages]
    assert stamps == [0, dt_ns, 0, dt_ns]
    np.testing.assert_array_equal(cmd.messages[2].position, cmd.messages[0].position)
    np.testing.assert_array_equal(cmd.messages[3].position, cmd.messages[1].position)
