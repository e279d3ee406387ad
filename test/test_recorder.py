# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The bag_recorder node as a process: loss-free counts, SIGINT/SIGTERM, SIGKILL."""

from __future__ import annotations

import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

import domain_coordinator
import pytest
from rosbags.rosbag2 import Reader

from neuroarm_ros.bag.repair import repair_bag
from neuroarm_ros.bag.writer import jazzy_typestore

__all__: list[str] = []

ROOT = Path(__file__).resolve().parents[1]
#: Ticks/s of the burst: 5x real time, above the lockstep rate the graph reaches here.
LOCKSTEP_RATE = 1000
#: The publisher waits for every reliable message to be acknowledged this often (ticks).
ACK_EVERY = 50
#: s any wait on a process or the bag may take: a bound for a stalled machine, never a pace.
STALL_S = 120.0
STORE = jazzy_typestore()
SIGNALS = ['joint_states', 'muscle_states', 'posture_state', 'torque_command',
           'motor_command', 'motoneuron_state']

# Publishes N ticks on the six JointState signals, hand and clock (the graph's QoS: depth
# 100 reliable, interface.QOS_KINDS 'signal'; clock best effort), plus one latched goal;
# position[0] = tick index; stamps = tick * 5 ms. RATE 0: as fast as possible. ACK > 0:
# every ACK ticks it waits until the recorder has acknowledged every reliable message (the
# recorder's DDS reader holds them), so its history of 100 never overwrites one unsent:
# the burst then goes as fast as the recorder takes it, on a machine of any speed.
PUBLISHER = """
import sys, time
import rclpy
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy
from sensor_msgs.msg import JointState
from geometry_msgs.msg import PointStamped
from rosgraph_msgs.msg import Clock
n, rate, ack = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
rclpy.init()
node = rclpy.create_node('fake_graph', namespace='/arm')
sig = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
be = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
names = %r
pubs = [node.create_publisher(JointState, t, sig) for t in names]
hand = node.create_publisher(PointStamped, 'hand', sig)
clock = node.create_publisher(Clock, 'clock', be)
goal = node.create_publisher(PointStamped, 'goal', latched)
deadline = time.monotonic() + 30
while any(p.get_subscription_count() == 0 for p in pubs + [hand, clock, goal]):
    time.sleep(0.02)
    if time.monotonic() > deadline:
        sys.exit('no recorder')
time.sleep(0.3)
g = PointStamped()
g.header.frame_id = 'shoulder'
g.point.x, g.point.z = 0.5, 0.1
goal.publish(g)
js = JointState(name=['a', 'b', 'c'], position=[0.0, 0.0, 0.0])
hp = PointStamped()
ck = Clock()
print('start', time.time_ns(), flush=True)
t0 = time.monotonic()
for i in range(n):
    sec, nsec = divmod(i * 5_000_000, 10**9)
    js.header.stamp.sec, js.header.stamp.nanosec = sec, nsec
    js.position[0] = float(i)
    for p in pubs:
        p.publish(js)
    hp.header.stamp = js.header.stamp
    hp.point.x = float(i)
    hand.publish(hp)
    ck.clock = js.header.stamp
    clock.publish(ck)
    if ack and (i + 1) %% ack == 0:
        for p in pubs + [hand]:
            if not p.wait_for_all_acked(Duration(seconds=%r)):
                sys.exit('not acknowledged')
    if rate:
        d = t0 + (i + 1) / rate - time.monotonic()
        if d > 0:
            time.sleep(d)
print('done', n / (time.monotonic() - t0), flush=True)
time.sleep(0.5)
""" % (SIGNALS, STALL_S)


def _env(domain):
    return dict(os.environ, PYTHONPATH=str(ROOT), ROS_DOMAIN_ID=str(domain),
                ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')


def _start_recorder(bag, domain, *params):
    args = [sys.executable, '-m', 'neuroarm_ros.nodes.bag_recorder', '--ros-args',
            '-r', '__ns:=/arm', '-p', f'bag:={bag}']
    for p in params:
        args += ['-p', p]
    return subprocess.Popen(args, env=_env(domain), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)


def _publish(n, rate, domain, ack=0):
    return subprocess.Popen([sys.executable, '-c', PUBLISHER, str(n), str(rate), str(ack)],
                            env=_env(domain), stdout=subprocess.PIPE, text=True)


def _counts(bag):
    with Reader(bag) as reader:
        return {c.topic: c.msgcount for c in reader.connections}


def _values(bag, topic):
    with Reader(bag) as reader:
        conns = [c for c in reader.connections if c.topic == topic]
        msgs = [STORE.deserialize_cdr(d, c.msgtype) for c, _, d in reader.messages(conns)]
    if topic.endswith('hand'):
        return [m.point.x for m in msgs]
    return [m.position[0] for m in msgs]


def _on_disk(bag, topic, scratch):
    """Messages of ``topic`` in the sealed part of an open bag (a repaired copy of it)."""
    if scratch.exists():
        shutil.rmtree(scratch)
    shutil.copytree(bag, scratch)
    repair_bag(scratch)
    return _counts(scratch).get(topic, 0)


@pytest.mark.parametrize('stop', [signal.SIGINT, signal.SIGTERM])
def test_loss_free_burst_and_clean_stop(tmp_path, stop):
    """A lockstep-like burst (as fast as the recorder takes it) is recorded completely.

    Nothing in it depends on the machine's speed: the publisher waits for acknowledgements
    (no message overwritten in its history), the recorder's queue (depth) holds the whole
    burst (none overwritten there, however far its Python lags), and the stop comes once
    the last tick is on disk (the drain at the stop is bounded in wall time).
    """
    n = 1000
    bag = tmp_path / 'bag'
    with domain_coordinator.domain_id() as domain:
        rec = _start_recorder(bag, domain, f'depth:={n}')
        try:
            pub = _publish(n, LOCKSTEP_RATE, domain, ack=ACK_EVERY)
            out, _ = pub.communicate(timeout=STALL_S)
            assert pub.returncode == 0, out
            deadline = time.monotonic() + STALL_S
            while _on_disk(bag, '/arm/hand', tmp_path / 'copy') < n:
                assert time.monotonic() < deadline and rec.poll() is None, 'not on disk'
                time.sleep(0.5)
            rec.send_signal(stop)
            log, _ = rec.communicate(timeout=STALL_S)
        finally:
            if rec.poll() is None:
                rec.kill()
    assert rec.returncode == 0, log
    assert (bag / 'metadata.yaml').exists()
    counts = _counts(bag)
    for rel in SIGNALS + ['hand']:
        assert counts[f'/arm/{rel}'] == n, (rel, counts, out)
    assert counts['/arm/goal'] == 1
    # best effort, as the graph offers it: recorded (a QoS the recorder could not match
    # would record none), never more than was sent; a loaded machine may drop some
    assert 0 < counts['/arm/clock'] <= n, counts
    assert _values(bag, '/arm/motor_command') == [float(i) for i in range(n)]
    assert _values(bag, '/arm/hand') == [float(i) for i in range(n)]


def test_sigkill_leaves_all_but_the_last_second(tmp_path):
    """SIGKILL leaves every message the recorder had sealed: all but the last flush interval.

    The kill comes once a repaired copy of the open bag holds 200 ticks (a second at
    200 Hz); the bag then holds at least those, without a hole. Counted in messages, not in
    wall time, so a loaded machine's speed does not decide it.
    """
    bag = tmp_path / 'bag'
    with domain_coordinator.domain_id() as domain:
        rec = _start_recorder(bag, domain)
        pub = None
        try:
            pub = _publish(2000, 200, domain)        # 10 s at 200 Hz; killed before its end
            line = pub.stdout.readline()
            assert line.startswith('start'), line
            deadline = time.monotonic() + STALL_S
            sealed = 0
            while sealed < 200:
                assert time.monotonic() < deadline and pub.poll() is None, sealed
                time.sleep(0.2)
                sealed = _on_disk(bag, '/arm/joint_states', tmp_path / 'copy')
            rec.kill()
            rec.wait(timeout=STALL_S)
            pub.kill()
            pub.wait(timeout=STALL_S)
        finally:
            for p in (rec, pub):
                if p is not None and p.poll() is None:
                    p.kill()
    assert not (bag / 'metadata.yaml').exists()
    repair_bag(bag)
    values = _values(bag, '/arm/joint_states')
    assert values == [float(i) for i in range(len(values))]
    assert len(values) >= sealed, f'{len(values)} recovered, {sealed} were on disk'


def test_bad_parameter_is_one_line(tmp_path):
    """Bad parameter is one line."""
    with domain_coordinator.domain_id() as domain:
        rec = _start_recorder(tmp_path / 'b', domain, 'storage:=rosbag1')
        log, _ = rec.communicate(timeout=60)
    assert rec.returncode == 1
    assert "storage 'rosbag1' unknown" in log and 'Traceback' not in log


def test_refuses_to_overwrite(tmp_path):
    """Refuses to overwrite."""
    (tmp_path / 'b').mkdir()
    with domain_coordinator.domain_id() as domain:
        rec = _start_recorder(tmp_path / 'b', domain)
        log, _ = rec.communicate(timeout=60)
    assert rec.returncode == 1 and 'exists already' in log and 'Traceback' not in log


@pytest.mark.slow
def test_loss_free_200_hz_for_20_s(tmp_path):
    """At the graph's real-time rate for 20 s (80 flush intervals) every message is recorded."""
    n = 4000
    bag = tmp_path / 'bag'
    with domain_coordinator.domain_id() as domain:
        rec = _start_recorder(bag, domain)
        try:
            pub = _publish(n, 200, domain)
            out, _ = pub.communicate(timeout=180)
            assert pub.returncode == 0, out
            time.sleep(0.5)
            rec.send_signal(signal.SIGINT)
            log, _ = rec.communicate(timeout=30)
        finally:
            if rec.poll() is None:
                rec.kill()
    assert rec.returncode == 0, log
    counts = _counts(bag)
    for rel in SIGNALS + ['hand', 'clock']:
        assert counts[f'/arm/{rel}'] == n, (rel, counts)


def test_a_stop_just_after_the_publishers_left_loses_nothing(tmp_path):
    """As at the end of a run: the graph's nodes go once their messages are acknowledged.

    The stop comes the moment the publisher has exited, with its last messages perhaps
    still in the recorder's queue, not on disk: the recorder, draining, takes them (its
    drain ends early only once no publisher is left and its queue is quiet).
    """
    n = 1000
    bag = tmp_path / 'bag'
    with domain_coordinator.domain_id() as domain:
        rec = _start_recorder(bag, domain, f'depth:={n}')
        try:
            pub = _publish(n, LOCKSTEP_RATE, domain, ack=ACK_EVERY)
            out, _ = pub.communicate(timeout=STALL_S)
            assert pub.returncode == 0, out
            rec.send_signal(signal.SIGINT)
            log, _ = rec.communicate(timeout=STALL_S)
        finally:
            if rec.poll() is None:
                rec.kill()
    assert rec.returncode == 0, log
    counts = _counts(bag)
    for rel in SIGNALS + ['hand']:
        assert counts[f'/arm/{rel}'] == n, (rel, counts, out)
    assert _values(bag, '/arm/hand') == [float(i) for i in range(n)]
