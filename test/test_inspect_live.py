# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm inspect`` as a subprocess against a live graph made in the test process.

The graph is one node on a fresh rclpy ``Context`` with a domain id reserved by
``domain_coordinator``; every CLI process gets that ``ROS_DOMAIN_ID`` and
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``. Independent CLI runs start
together to keep the module within a few tens of seconds.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
import queue
import signal
import subprocess
import sys
import threading
import time

import domain_coordinator
from geometry_msgs.msg import PointStamped
import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, ShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
import yaml

__all__: list[str] = []

REPO = Path(__file__).resolve().parents[1]
CLI = 'import sys; from neuroarm_ros.cli.main import main; sys.exit(main())'
NS = '/inspect_test'
RATE_HZ = 50.0
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: Per CLI run; discovery alone can take ~3 s (Fast DDS announcement period).
RUN_TIMEOUT_S = 30.0

pytestmark = pytest.mark.slow


class Graph:
    """The test graph: 50 Hz joint states, a latched point, a best-effort value."""

    def __init__(self, domain: int) -> None:
        """Start the graph on a fresh context in ``domain``, spun in a thread."""
        self.domain = domain
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = Node('inspect_test_graph', namespace=NS, context=self.context)
        self._js = self.node.create_publisher(JointState, 'joint_states', 10)
        self.node.create_subscription(JointState, 'joint_states', lambda _m: None, 10)
        latched = self.node.create_publisher(PointStamped, 'latched_point', LATCHED)
        point = PointStamped()
        point.header.frame_id = 'shoulder'
        point.point.x, point.point.z = 0.125, -0.75
        latched.publish(point)
        self._be = self.node.create_publisher(Float64, 'best_effort_value',
                                              qos_profile_sensor_data)
        self.published: list[int] = []      # wall ns of each joint_states publication
        self.node.create_timer(1.0 / RATE_HZ, self._tick)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _tick(self) -> None:
        msg = JointState(name=['shoulder', 'elbow'], position=[0.25, -0.5])
        msg.header.stamp = self.node.get_clock().now().to_msg()
        self._js.publish(msg)
        self.published.append(time.time_ns())
        self._be.publish(Float64(data=2.5))

    def _spin(self) -> None:
        try:
            self.executor.spin()
        except (ExternalShutdownException, ShutdownException):
            pass

    def close(self) -> None:
        """Stop spinning, then destroy the node and shut the context."""
        self.executor.shutdown()
        self._thread.join(timeout=5.0)
        self.node.destroy_node()
        self.context.try_shutdown()


@pytest.fixture(scope='module')
def graph():
    """Yield the test graph on a reserved domain id, with LOCALHOST discovery."""
    saved = os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE')
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    try:
        with domain_coordinator.domain_id() as domain:
            g = Graph(domain)
            try:
                yield g
            finally:
                g.close()
    finally:
        if saved is None:
            os.environ.pop('ROS_AUTOMATIC_DISCOVERY_RANGE', None)
        else:
            os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = saved


def _env(domain: int) -> dict:
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(domain)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['PYTHONPATH'] = os.pathsep.join(
        [str(REPO)] + ([env['PYTHONPATH']] if env.get('PYTHONPATH') else []))
    env['PYTHONUNBUFFERED'] = '1'
    return env


def _start(domain: int, *argv: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, '-c', CLI, 'inspect', *argv], env=_env(domain),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _run_all(domain: int, *argvs: list[str]) -> list[subprocess.CompletedProcess]:
    """Run several CLI commands at once; return their results in order."""
    procs = [_start(domain, *argv) for argv in argvs]
    results = []
    for argv, proc in zip(argvs, procs):
        try:
            out, err = proc.communicate(timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            for p in procs:
                p.kill()
            pytest.fail(f'neuroarm inspect {" ".join(argv)} did not finish')
        result = subprocess.CompletedProcess(argv, proc.returncode, out, err)
        result.pid = proc.pid
        results.append(result)
    return results


def _ok(result: subprocess.CompletedProcess) -> subprocess.CompletedProcess:
    assert result.returncode == 0, (result.args, result.returncode, result.stderr)
    assert 'Traceback' not in result.stderr
    return result


def _documents(stdout: str) -> list:
    return [yaml.safe_load(doc) for doc in stdout.split('---\n') if doc.strip()]


def test_topics_lists_types_counts_and_qos(graph):
    """Topics shows type, counts and endpoint QoS, in JSON and as a table."""
    # Discovery has no end signal; on a loaded machine it can take longer than the default.
    as_json, as_text = _run_all(graph.domain, ['topics', '--json', '--spin-time', '8'],
                                ['topics', '-v', '--namespace', NS, '--spin-time', '8'])
    topics = {t['name']: t for t in json.loads(_ok(as_json).stdout)['topics']}
    js = topics[f'{NS}/joint_states']
    assert js['types'] == ['sensor_msgs/msg/JointState']
    assert (js['publishers'], js['subscriptions']) == (1, 1)
    assert topics[f'{NS}/latched_point']['publishers'] == 1
    latched = [e['qos'] for e in topics[f'{NS}/latched_point']['endpoints']]
    assert latched and latched[0].startswith('RELIABLE TRANSIENT_LOCAL')
    # The inspector's own endpoints are not counted (the other one running beside it is).
    own = f'/_neuroarm_inspect_{as_json.pid}'
    nodes = {e['node'] for t in topics.values() for e in t['endpoints']}
    assert f'{NS}/inspect_test_graph' in nodes and own not in nodes

    lines = _ok(as_text).stdout.splitlines()
    assert lines[0].split() == ['TOPIC', 'TYPE', 'PUB', 'SUB']
    row = next(line for line in lines if line.startswith(f'{NS}/joint_states '))
    assert row.split() == [f'{NS}/joint_states', 'sensor_msgs/msg/JointState', '1', '1']
    assert all(line.startswith((NS, '    ')) for line in lines[1:])  # namespace filter
    assert any(f'pub {NS}/inspect_test_graph  BEST_EFFORT VOLATILE' in line for line in lines)


def test_echo_prints_values_with_matched_qos(graph):
    """Echo prints the values, also of latched and best-effort topics."""
    once, field, latched, best_effort = _run_all(
        graph.domain,
        ['--namespace', NS, 'echo', 'joint_states', '--once'],
        ['echo', f'{NS}/joint_states', '--field', 'position', '--count', '2'],
        ['echo', f'{NS}/latched_point', '--once', '--timeout', '20'],
        ['echo', f'{NS}/best_effort_value', '--once', '--timeout', '20'],
    )
    (msg,) = _documents(_ok(once).stdout)
    assert msg['name'] == ['shoulder', 'elbow']
    assert msg['position'] == [0.25, -0.5]
    assert msg['header']['stamp']['sec'] > 0
    assert _documents(_ok(field).stdout) == [[0.25, -0.5], [0.25, -0.5]]
    # Published once, before the echo started: only a transient-local reader gets it.
    (point,) = _documents(_ok(latched).stdout)
    assert point['header']['frame_id'] == 'shoulder'
    assert point['point'] == {'x': 0.125, 'y': 0.0, 'z': -0.75}
    # A reliable reader would not match a best-effort writer.
    assert _documents(_ok(best_effort).stdout) == [{'data': 2.5}]


def test_hz_reports_the_published_rate(graph):
    """Hz measures the rate the publisher kept over its last 150 messages.

    The publisher is a timer of this process, which keeps its 50 Hz only on an idle machine:
    the reference is the rate of its publications while hz ran (every window of 150 in a
    row, least to largest), within 10 %.
    """
    start = time.time_ns()
    (result,) = _run_all(graph.domain, ['hz', f'{NS}/joint_states', '--count', '150',
                                        '--timeout', '40'])
    end = time.time_ns()
    lines = _ok(result).stdout.splitlines()
    rates = [float(line.split(':')[1]) for line in lines if line.startswith('average rate:')]
    assert rates, result.stdout
    sent = [t for t in graph.published if start <= t <= end]
    windows = [149e9 / (sent[i + 149] - sent[i]) for i in range(len(sent) - 149)]
    assert windows, f'{len(sent)} messages published while hz ran'
    assert 0.9 * min(windows) <= rates[-1] <= 1.1 * max(windows), \
        (rates[-1], min(windows), max(windows))
    last = lines[-1].split()
    assert last[0] == 'min:' and last[-2] == 'window:' and last[-1] == '149'
    assert 'std dev:' in lines[-1] and 'jitter:' in lines[-1]


def test_goal_reaches_a_subscriber_that_joins_later(graph):
    """A subscriber created after the publish still gets the goal."""
    topic = '/inspect_goal/goal'
    proc = _start(graph.domain, 'goal', '0.45', '0.25', '--namespace', 'inspect_goal',
                  '--timeout', '25')
    lines: queue.Queue = queue.Queue()
    reader = threading.Thread(target=lambda: [lines.put(line) for line in proc.stdout],
                              daemon=True)
    reader.start()
    received: queue.Queue = queue.Queue()
    try:
        first = lines.get(timeout=RUN_TIMEOUT_S)
        assert first.startswith(f'published goal x=0.45 z=0.25 m (frame shoulder) on {topic}')
        # The goal is out before this subscriber exists: transient local must deliver it.
        deadline = time.monotonic() + 15.0
        while not graph.node.count_publishers(topic) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert graph.node.count_publishers(topic) == 1
        sub = graph.node.create_subscription(PointStamped, topic, received.put, LATCHED)
        try:
            goal = received.get(timeout=15.0)
            assert (goal.point.x, goal.point.y, goal.point.z) == (0.45, 0.0, 0.25)
            assert goal.header.frame_id == 'shoulder'
            assert goal.header.stamp.sec > 0
            assert proc.wait(timeout=RUN_TIMEOUT_S) == 0
        finally:
            graph.node.destroy_subscription(sub)
        reader.join(timeout=5.0)
        rest = []
        while not lines.empty():
            rest.append(lines.get())
        assert any(line.startswith('goal taken by 1 subscriber') for line in rest), rest
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
        err = proc.stderr.read()
        proc.stderr.close()
        proc.stdout.close()
    assert 'Traceback' not in err


def test_errors_are_one_line_and_non_zero(graph):
    """Unknown topic, timeout, bad field and bad type: one line, non-zero."""
    unknown, silent, bad_field, bad_type = _run_all(
        graph.domain,
        ['echo', '/no_such_topic', '--timeout', '1.5'],
        ['hz', '/silent_topic', 'std_msgs/msg/Float64', '--timeout', '1.5'],
        ['echo', f'{NS}/joint_states', '--field', 'header.nope', '--timeout', '20'],
        ['echo', f'{NS}/joint_states', 'nope_msgs/msg/Thing'],
    )
    for result, status, words in [(unknown, 1, 'unknown topic /no_such_topic'),
                                  (silent, 1, 'timeout: 0 of 2 messages on /silent_topic'),
                                  (bad_field, 2, "no field 'nope' in header"),
                                  (bad_type, 2, 'nope_msgs/msg/Thing is not installed')]:
        assert result.returncode == status, (result.args, result.stderr)
        assert words in result.stderr
        assert 'Traceback' not in result.stderr
        assert len([line for line in result.stderr.splitlines()
                    if 'error' in line]) == 1, result.stderr
        assert result.stdout == ''


def _start_with_sigint(disposition, domain: int, *argv: str) -> subprocess.Popen:
    """Start the CLI with SIGINT inherited as ``disposition`` (SIG_IGN or SIG_DFL).

    A background job of a non-interactive shell starts with SIGINT ignored, and so does
    everything it starts (a test suite run so, and its subprocesses); Python then installs
    no KeyboardInterrupt handler. Set here for the child whatever this process has.
    """
    previous = signal.signal(signal.SIGINT, disposition)
    try:
        return _start(domain, *argv)
    finally:
        signal.signal(signal.SIGINT, previous)


def _read_until(stream, marker: str) -> bool:
    """Read lines until one contains ``marker`` (True) or the stream ends (False)."""
    for line in stream:
        if marker in line:
            return True
    return False


def _stopped_by_sigint(proc: subprocess.Popen) -> tuple[int, str]:
    """SIGINT now, then wait for the end: (status, stderr); a hang fails, not its speed."""
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=60.0)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        pytest.fail('echo went on 60 s after SIGINT; its stacks (faulthandler):\n'
                    + err[-6000:])
    return proc.returncode, err


# Where the SIGINT lands: at once (anywhere from the interpreter's start to rclpy's),
# while waiting for a publisher of a topic nobody publishes, while printing messages. The
# disposition the inspector inherits: the default, or ignored (a suite run as a background
# job: there an echo went on after SIGINT for ever).
@pytest.mark.parametrize('when, disposition', [
    ('start', signal.SIG_DFL),
    ('waiting', signal.SIG_IGN),
    ('message', signal.SIG_IGN),
    ('message', signal.SIG_DFL),
])
def test_ctrl_c_ends_echo_cleanly(graph, when, disposition):
    """SIGINT ends an echo, wherever it lands, without a traceback; a hang fails."""
    topic = f'{NS}/nobody_publishes' if when == 'waiting' else f'{NS}/joint_states'
    argv = ['echo', topic] + (['sensor_msgs/msg/JointState'] if when == 'waiting' else [])
    proc = _start_with_sigint(disposition, graph.domain, *argv)
    try:
        if when == 'waiting':       # printed after the first discovery wait (5 s)
            assert _read_until(proc.stderr, 'waiting for a publisher on'), proc.poll()
        elif when == 'message':
            assert _read_until(proc.stdout, '---'), proc.poll()
        status, err = _stopped_by_sigint(proc)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    if when == 'start':
        # killed by the signal before Python handles it (the default disposition), or 130
        assert status in (130, -signal.SIGINT), (status, err)
        assert status != 130 or 'Traceback' not in err, err
    else:
        assert status == 130, (status, err)
        assert 'Traceback' not in err, err
