# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The plant node's contract: what it publishes, how it steps, its services and faults."""

from __future__ import annotations

import math
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import MarkerArray

from neuroarm_ros.model import backend, load_arm, PlantState
from neuroarm_ros.nodes.diagnostics import parse_status
from neuroarm_ros.nodes.pacing import HOPS
from neuroarm_ros.nodes.plant import Plant
from neuroarm_ros.nodes.qos import CLOCK_QOS, SIGNAL_QOS
from neuroarm_ros.nodes.simtime import set_stamp, stamp_ns
from neuroarm_ros.nodes.tickjoin import command_tick


DT = 5_000_000


@pytest.fixture(scope='module')
def arm():
    return load_arm()


def _plant(ros, arm, mode='lockstep', **params):
    overrides = [Parameter('mode', value=mode), Parameter('start_subscribers', value=0)]
    overrides += [Parameter(k, value=v) for k, v in params.items()]
    return ros.add(Plant(arm, context=ros.context, parameter_overrides=overrides))


def _command(names, y, ns):
    msg = JointState()
    msg.name = list(names)
    msg.position = [float(v) for v in y]
    set_stamp(msg.header.stamp, ns)
    return msg


def _at(probe, ns):
    return [m for m in probe.messages if stamp_ns(m.header.stamp) == ns]


def test_publishes_tick_zero_at_rest_on_every_topic(ros, arm):
    js = ros.probe(JointState, 'joint_states', SIGNAL_QOS)
    hand = ros.probe(PointStamped, 'hand', SIGNAL_QOS)
    muscles = ros.probe(JointState, 'muscle_states', SIGNAL_QOS)
    clock = ros.probe(Clock, 'clock', CLOCK_QOS)
    markers = ros.probe(MarkerArray, 'arm_markers', 10)
    _plant(ros, arm, resend_period=0.02)    # lockstep without networks: resends tick 0
    ros.start()
    for probe in (js, hand, muscles, clock, markers):
        assert probe.wait(1, timeout=5.0), probe.topic
    rest = arm.rest_state()
    out = arm.plant_outputs(rest)
    msg = js.messages[0]
    assert stamp_ns(msg.header.stamp) == 0 and list(msg.name) == list(arm.joint_names)
    np.testing.assert_allclose(msg.position, rest.q, atol=1e-12)
    np.testing.assert_allclose(msg.velocity, 0.0)
    np.testing.assert_allclose(msg.effort, out.T, atol=1e-12)
    h = hand.messages[0]
    assert h.header.frame_id == 'shoulder' and h.point.y == 0.0
    np.testing.assert_allclose((h.point.x, h.point.z), out.hand, atol=1e-12)
    m = muscles.messages[0]
    assert list(m.name) == list(arm.muscle_names)
    np.testing.assert_allclose(m.position, 0.0)
    assert stamp_ns(clock.messages[0].clock) == 0
    arm_marker = markers.messages[0].markers[0]
    assert arm_marker.header.frame_id == 'shoulder' and len(arm_marker.points) == 4
    # lockstep: no command, no step, but the tick is resent
    assert js.wait(3, timeout=2.0)
    assert all(stamp_ns(m.header.stamp) == 0 for m in js.messages)


def test_lockstep_steps_on_the_command_each_step_uses(ros, arm):
    """The step from tick k uses the motor command of tick k + 1 - e (before 0: tick 0)."""
    js = ros.probe(JointState, 'joint_states', SIGNAL_QOS)
    pub = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
    plant = _plant(ros, arm)
    ros.start()
    assert ros.wait_for(lambda: pub.get_subscription_count() > 0, 5.0)
    y = np.linspace(0.1, 0.8, 8)
    first = command_tick(0, arm.delays)
    pub.publish(_command(arm.muscle_names, y, 100 * DT))    # too far ahead: ignored
    names = list(arm.muscle_names)
    order = names[::-1]                                        # reordered by name
    pub.publish(_command(order, y[::-1], first * DT))
    # every step that uses this command: those from the ticks k with command_tick(k) == first
    steps = sum(command_tick(k, arm.delays) == first for k in range(10))
    assert js.wait(1, timeout=5.0, where=lambda m: stamp_ns(m.header.stamp) == steps * DT)
    expected = arm.rest_state()
    for _ in range(steps):
        expected = arm.plant_step(expected, y, arm.dt)
    got = _at(js, steps * DT)[0]
    np.testing.assert_allclose(got.position, expected.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got.velocity, expected.qd, rtol=0, atol=1e-12)
    pub.publish(_command(names, y, first * DT))                # a duplicate: no more steps
    time.sleep(0.1)
    assert plant.k == steps and plant.rejected_commands == 0


@pytest.mark.parametrize('names, values', [
    (('shoulder_flexor',), [0.5]),                               # wrong number of entries
    (None, [0.1] * 7),                                           # position shorter than names
    ('unknown', [0.1] * 8),                                      # unknown names
    (None, [math.nan] + [0.1] * 7),                              # not finite
])
def test_command_that_cannot_be_matched_is_rejected_and_counted(ros, arm, names, values):
    diagnostics = ros.probe(DiagnosticArray, 'diagnostics', 10)
    pub = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
    plant = _plant(ros, arm)
    ros.start()
    assert ros.wait_for(lambda: pub.get_subscription_count() > 0, 5.0)
    if names is None:
        names = arm.muscle_names
    elif names == 'unknown':
        names = [f'muscle_{i}' for i in range(8)]
    msg = _command(names, [0.0] * len(names), 0)
    msg.position = values
    pub.publish(msg)
    assert ros.wait_for(lambda: plant.rejected_commands == 1, 5.0)
    assert plant.k == 0, 'a rejected command must not step the plant'
    plant.publish_diagnostics()
    assert diagnostics.wait(1, 5.0, where=lambda m: parse_status(m.status[0]).get(
        'rejected_commands') == '1')


def test_realtime_commands_go_stale_and_y_becomes_zero(ros, arm):
    """No command for command_timeout: stale, y = 0, the activations decay."""
    pub = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
    plant = _plant(ros, arm, mode='realtime')
    ros.start()
    assert ros.wait_for(lambda: pub.get_subscription_count() > 0, 5.0)
    y = np.full(8, 0.3)
    deadline = time.monotonic() + 0.3
    while time.monotonic() < deadline:        # a motoneuron stand-in at ~200 Hz
        pub.publish(_command(arm.muscle_names, y, plant.t_ns))
        time.sleep(0.005)
    assert np.max(plant.state.a) > 0.05
    assert ros.wait_for(lambda: plant.stale, timeout=5.0)
    assert plant.stale_events >= 1 and plant.pacer.stale_steps >= 0
    a_stale = float(np.max(plant.state.a))
    assert ros.wait_for(lambda: np.max(plant.state.a) < 0.5 * a_stale, timeout=2.0)
    assert plant.status()[0] == DiagnosticStatus.WARN


def test_reset_returns_to_rest_at_time_zero_and_pause_holds(ros, arm):
    js = ros.probe(JointState, 'joint_states', SIGNAL_QOS)
    plant = _plant(ros, arm, mode='realtime')
    ros.start()
    assert ros.wait_for(lambda: plant.k >= 20, 5.0)
    response = ros.call(SetBool, 'pause', SetBool.Request(data=True))
    assert response.success and plant.paused
    k = plant.k
    time.sleep(0.1)
    assert plant.k == k, 'paused plant stepped'
    ros.call(SetBool, 'pause', SetBool.Request(data=False))
    assert ros.wait_for(lambda: plant.k > k + 5, 5.0)
    js.clear()
    response = ros.call(Trigger, 'reset', Trigger.Request())
    assert response.success and plant.resets == 1
    assert js.wait(1, 5.0, where=lambda m: stamp_ns(m.header.stamp) == 0)
    first = _at(js, 0)[0]
    np.testing.assert_allclose(first.position, arm.rest_posture(), atol=1e-12)


class _DivergingSteps:
    """The arm's default steps, except that plant_step returns NaN from the 5th step on."""

    def __init__(self, arm):
        self._steps = backend.steps_for(arm)
        self.plant_outputs = self._steps.plant_outputs
        self.posture_step = self._steps.posture_step
        self.count = 0
        self.fail = True

    def plant_step(self, state, y, dt=None):
        self.count += 1
        if self.fail and self.count >= 5:
            nan = np.full(3, np.nan)
            return PlantState(nan, nan, np.full(8, np.nan))
        return self._steps.plant_step(state, y, dt)


def test_diverged_state_is_never_published_plant_holds_and_reports(ros, arm):
    js = ros.probe(JointState, 'joint_states', SIGNAL_QOS)
    diagnostics = ros.probe(DiagnosticArray, 'diagnostics', 10)
    bad = _DivergingSteps(arm)
    plant = ros.add(Plant(arm, steps=bad, context=ros.context,
                          parameter_overrides=[Parameter('mode', value='realtime'),
                                               Parameter('start_subscribers', value=0)]))
    assert plant.steps is bad
    ros.start()
    assert ros.wait_for(lambda: plant.diverged, 5.0)
    # tick 4, the last finite one, reaches the probe however late the scheduler delivers
    # it; a tick after it, were one published, would have 0.1 s more to arrive
    assert js.wait(1, 5.0, where=lambda m: stamp_ns(m.header.stamp) == 4 * DT)
    time.sleep(0.1)
    assert plant.k == 4
    assert all(np.all(np.isfinite(m.position)) for m in js.messages)
    assert max(stamp_ns(m.header.stamp) for m in js.messages) == 4 * DT
    assert diagnostics.wait(1, 5.0, where=lambda m: m.status[0].level == DiagnosticStatus.ERROR)
    bad.fail = False
    ros.call(Trigger, 'reset', Trigger.Request())
    assert ros.wait_for(lambda: plant.k >= 5, 5.0) and not plant.diverged


def test_realtime_waits_for_a_late_command_and_counts_the_missed_deadline(ros, arm):
    """A command after its deadline is waited for and stepped with, never replaced by y = 0."""
    js = ros.probe(JointState, 'joint_states', SIGNAL_QOS)
    pub = ros.publisher(JointState, 'motor_command', SIGNAL_QOS)
    plant = _plant(ros, arm, mode='realtime', command_timeout=5.0)
    ros.start()
    assert ros.wait_for(lambda: pub.get_subscription_count() > 0, 5.0)
    y = np.linspace(0.1, 0.8, 8)
    assert ros.wait_for(lambda: plant.missed_deadlines == 1, 5.0)
    time.sleep(0.05)                       # more deadlines pass: still one miss, waiting
    assert plant.k == 0 and plant.missed_deadlines == 1 and not plant.stale
    pub.publish(_command(arm.muscle_names, y, command_tick(0, arm.delays) * DT))
    assert js.wait(1, timeout=5.0, where=lambda m: stamp_ns(m.header.stamp) == DT)
    expected = arm.plant_step(arm.rest_state(), y, arm.dt)
    np.testing.assert_allclose(_at(js, DT)[0].position, expected.q, rtol=0, atol=1e-12)
    status = plant.status()[2]
    hops = sum(status[f'missed_{hop}'] for hop in HOPS)
    # the total also counts a miss of tick 1 being waited out (its hop not settled yet)
    assert hops >= 1 and 0 <= status['missed_deadlines'] - hops <= 1
    assert plant.stale_events == 0
