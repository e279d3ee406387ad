# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The ``bag_recorder`` node: every topic of the arm graph into a rosbag2 bag.

Thin by design: one subscription a topic with ``raw=True`` (the serialized CDR
bytes, never deserialized), each message handed to
:class:`neuroarm_ros.bag.writer.BagWriter`, which does the storage, the splits and
the bounded crash loss (a sealed MCAP chunk every ``flush_interval``).

Topics: the graph's topic table (relative names, resolved in the node's namespace)
is subscribed at start with known types, so nothing published after the recorder
is up is missed; ``topics`` replaces that list, ``regex`` and ``all_topics`` add
topics found by graph discovery (types and QoS taken from their publishers, as
``ros2 bag record`` does). The offered QoS of the publishers goes to the metadata.

SIGINT and SIGTERM: the node keeps taking messages until its queue has been quiet for about
0.2 s (20 turns of its executor in a row without a message), or for two such turns once no
publisher of its topics is left (the graph's nodes go only once the recorder has
acknowledged their last messages: what they sent is in its queue), at most
``drain_timeout`` (3 s); then it closes the bag (summary, footer, metadata.yaml). Turns, not
wall time: a recorder held off the CPU still finds and takes what its queue holds.

Resets: a reset of the plant puts simulation time back to 0. The recorder marks each in
the bag: metadata.yaml's ``custom_data`` entry ``epoch_starts_ns`` lists the bag times
(comma-separated ns) of the first ``hand`` message of each epoch after the first, which
``neuroarm analyze`` splits the run at (:data:`EPOCH_STARTS_KEY`).
"""

from __future__ import annotations

from pathlib import Path
import re
import signal
import struct
import sys
import time

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rcl_interfaces.msg import ParameterType
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from neuroarm_ros import phases
from neuroarm_ros.bag.analysis import EPOCH_STARTS_KEY
from neuroarm_ros.bag.errors import BagError
from neuroarm_ros.bag.metadata import make_qos
from neuroarm_ros.bag.writer import BagWriter, DEFAULT_FLUSH_INTERVAL, STORAGES
from neuroarm_ros.interface import qos_kind, QosKind, RECORDER, TOPICS
from neuroarm_ros.nodes.compose import make_executor, STOP_POLL
from neuroarm_ros.nodes.qos import profile as qos_profile

__all__ = ['BagRecorder', 'GRAPH_TOPICS', 'default_bag_path', 'main']

_STAMP = struct.Struct('<iI')


def _kind(qos: str) -> str:
    """How the recorder subscribes to a topic of QoS kind ``qos``."""
    kind = qos_kind(qos)
    return 'latched' if kind.latched else 'reliable' if kind.reliable else 'best_effort'


#: The graph's recorded topics (relative names) and types, and whether the publisher
#: latches (transient local) or is best effort; from :data:`neuroarm_ros.interface.TOPICS`.
GRAPH_TOPICS: dict[str, tuple[str, str]] = {
    t.name: (t.type, _kind(t.qos)) for t in TOPICS if t.recorded}


def default_bag_path() -> Path:
    """``bags/<local time>`` below the working directory, e.g. ``bags/2026-01-31_12-00-00``."""
    return Path('bags') / time.strftime('%Y-%m-%d_%H-%M-%S')


def _ros_to_rosbags_type(name: str) -> str:
    return name if '/msg/' in name else name.replace('/', '/msg/', 1)


class BagRecorder(Node):
    """Record topics into a rosbag2 bag; see the module docstring.

    Parameters (ROS): ``bag`` (path, default ``bags/<time>``), ``storage`` (mcap|sqlite3),
    ``compression`` ('' or zstd), ``topics`` (names; default the graph's table),
    ``regex`` (also record discovered
    topics whose full name matches), ``all_topics`` (record every discovered topic),
    ``split_duration`` (s, 0 = none), ``split_size`` (bytes, 0 = none), ``flush_interval``
    (s, bounds the loss on a crash), ``depth`` (subscription queue), ``discovery_period`` (s).
    """

    def __init__(self, **kwargs) -> None:
        """Declare parameters, open the bag and subscribe to the configured topics."""
        super().__init__(RECORDER, **kwargs)
        self._declare()
        p = self._params()
        self.writer = BagWriter(
            p['bag'], storage=p['storage'], split_duration=p['split_duration'] or None,
            split_size=p['split_size'] or None, flush_interval=p['flush_interval'],
            compression=p['compression'] or None,
            custom_data={'recorder': 'neuroarm_ros bag_recorder',
                         'namespace': self.get_namespace()})
        self.writer.open()
        self.depth = p['depth']
        self.regex = re.compile(p['regex']) if p['regex'] else None
        self.all_topics = p['all_topics']
        self._subs: dict[str, object] = {}
        self._handles: dict[str, int] = {}
        self._types: dict[str, str] = {}
        self.received = 0
        self.last_message = time.monotonic()
        self._wanted_by_name: set[str] = set()
        self._hand_topic = self.resolve_topic_name('hand')
        self._hand_stamp: int | None = None
        self.epoch_starts: list[int] = []     #: bag ns of each epoch after the first
        # joint_states last: the plant's start gate waits for this subscription, and a
        # participant announces its subscriptions in the order they are made, over one
        # reliable channel, so once the plant has it, it has every other one of ours too
        names = sorted(p['topics'] or list(GRAPH_TOPICS),
                       key=lambda n: n.rsplit('/', 1)[-1] == 'joint_states')
        for name in names:
            full = self.resolve_topic_name(name)
            known = GRAPH_TOPICS.get(full.rsplit('/', 1)[-1])
            if known:
                self._subscribe(full, *known)
            else:
                self._wanted_by_name.add(full)
        if self.regex or self.all_topics or self._wanted_by_name:
            self._discover()
            self.create_timer(p['discovery_period'], self._discover)
        self.get_logger().info(
            f'recording {len(self._subs)} topics to {self.writer.path} ({p["storage"]})')

    # -- parameters -----------------------------------------------------------------------

    def _declare(self) -> None:
        def desc(text, ptype, **kw):
            return ParameterDescriptor(description=text, type=ptype, read_only=True, **kw)
        s, d, i, b = (ParameterType.PARAMETER_STRING, ParameterType.PARAMETER_DOUBLE,
                      ParameterType.PARAMETER_INTEGER, ParameterType.PARAMETER_BOOL)
        self.declare_parameter('bag', '', desc('bag directory; empty: bags/<local time>', s))
        self.declare_parameter('storage', 'mcap', desc('storage: mcap or sqlite3', s))
        self.declare_parameter(
            'topics', [''], desc('topics to record; empty: the graph topic table',
                                 ParameterType.PARAMETER_STRING_ARRAY))
        self.declare_parameter('compression', '', desc(
            "'zstd' compresses MCAP chunks (about 3x smaller); empty: none", s))
        self.declare_parameter('regex', '', desc('also record discovered topics matching', s))
        self.declare_parameter('all_topics', False, desc('record every discovered topic', b))
        self.declare_parameter('split_duration', 0.0, desc(
            'new file after this message-time span, s (0: never)', d,
            floating_point_range=[FloatingPointRange(from_value=0.0, to_value=1e9)]))
        self.declare_parameter('split_size', 0, desc(
            'new file after this many bytes (0: never)', i,
            integer_range=[IntegerRange(from_value=0, to_value=2**62, step=1)]))
        self.declare_parameter('flush_interval', DEFAULT_FLUSH_INTERVAL, desc(
            'seal data to disk every this many s; bounds the loss on a crash', d,
            floating_point_range=[FloatingPointRange(from_value=0.01, to_value=1.0)]))
        self.declare_parameter('depth', 1000, desc(
            'subscription queue depth, messages', i,
            integer_range=[IntegerRange(from_value=1, to_value=100000, step=1)]))
        self.declare_parameter('executor', 'events', desc(
            'events (rclpy EventsExecutor, measured about 2x the throughput) or single', s))
        self.declare_parameter('discovery_period', 0.5, desc(
            'graph discovery period for regex/all_topics, s', d,
            floating_point_range=[FloatingPointRange(from_value=0.05, to_value=60.0)]))

    def _params(self) -> dict:
        p = {name: self.get_parameter(name).value for name in (
            'bag', 'storage', 'compression', 'topics', 'regex', 'all_topics',
            'split_duration', 'split_size',
            'flush_interval', 'depth', 'discovery_period')}
        p['topics'] = [t for t in (p['topics'] or []) if t]
        p['bag'] = p['bag'] or str(default_bag_path())
        if p['storage'] not in STORAGES:
            raise BagError(f'storage {p["storage"]!r} unknown; expected mcap or sqlite3')
        if p['regex']:
            try:
                re.compile(p['regex'])
            except re.error as exc:
                raise BagError(f'regex {p["regex"]!r} is invalid: {exc}') from None
        return p

    # -- subscriptions --------------------------------------------------------------------

    def _qos(self, kind: str) -> QoSProfile:
        # the interface's rule for a kind of topic (nodes.qos.profile), at the recorder's depth
        return qos_profile(QosKind(kind, self.depth, reliable=kind != 'best_effort',
                                   latched=kind == 'latched'))

    def _subscribe(self, topic: str, msgtype: str, kind: str) -> None:
        module, _, name = msgtype.partition('/msg/')
        try:
            msgclass = getattr(__import__(f'{module}.msg', fromlist=[name]), name)
        except (ImportError, AttributeError):
            self.get_logger().warning(f'{topic}: type {msgtype} not installed, not recorded')
            return
        self._types[topic] = msgtype
        self._subs[topic] = self.create_subscription(
            msgclass, topic, lambda data, t=topic: self._on_message(t, data),
            self._qos(kind), raw=True)

    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or not types:
                continue
            hidden = any(part.startswith('_') for part in topic.split('/'))
            if not (topic in self._wanted_by_name or (self.regex and self.regex.search(topic))
                    or (self.all_topics and not hidden)):
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            if all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                   for i in infos):
                kind = 'latched'
            elif all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos):
                kind = 'reliable'
            else:
                kind = 'best_effort'
            self._subscribe(topic, _ros_to_rosbags_type(types[0]), kind)
            self.get_logger().info(f'recording {topic} ({types[0]})')

    def _offered_qos(self, topic: str) -> list:
        out = []
        for info in self.get_publishers_info_by_topic(topic):
            q = info.qos_profile
            out.append(make_qos(
                q.history.value, q.depth, q.reliability.value, q.durability.value,
                q.deadline.nanoseconds, q.lifespan.nanoseconds, q.liveliness.value,
                q.liveliness_lease_duration.nanoseconds,
                q.avoid_ros_namespace_conventions))
        return out

    def _on_message(self, topic: str, data: bytes) -> None:
        now = time.time_ns()
        handle = self._handles.get(topic)
        if handle is None:
            handle = self.writer.add_topic(topic, self._types[topic],
                                           offered_qos=self._offered_qos(topic))
            self._handles[topic] = handle
        self.writer.write(handle, now, data)
        if topic == self._hand_topic and len(data) >= 12 and data[:4] == b'\x00\x01\x00\x00':
            sec, nsec = _STAMP.unpack_from(data, 4)
            stamp = sec * 1_000_000_000 + nsec
            if self._hand_stamp is not None and stamp < self._hand_stamp:
                self.epoch_starts.append(now)   # the plant was reset: its stamps restart
            self._hand_stamp = stamp
        self.received += 1
        self.last_message = time.monotonic()

    def publishers_left(self) -> bool:
        """Whether any publisher of a recorded topic is still there (a graph query)."""
        return any(sub.get_publisher_count() for sub in self._subs.values())

    def close(self) -> Path | None:
        """Close the bag (metadata.yaml written); return its path, or None if closed."""
        if not self.writer.is_open:
            return None
        if self.epoch_starts:
            self.writer.custom_data[EPOCH_STARTS_KEY] = ','.join(map(str, self.epoch_starts))
        self.writer.close()
        counts = self.writer.topic_counts()
        self.get_logger().info(
            f'bag {self.writer.path} closed: {sum(counts.values())} messages on '
            f'{len(counts)} topics')
        return self.writer.path


#: Turns of the executor in a row that brought no message (each waits up to
#: :data:`DRAIN_TURN` s) after which a stopping recorder has taken what was in flight:
#: about 0.2 s of quiet.
DRAIN_IDLE_TURNS = 20
#: The same once no publisher of its topics is left: their last messages, acknowledged, are
#: in its queue already, so two empty turns mean it is empty (a publisher killed outright
#: stays counted until its lease ends).
DRAIN_IDLE_TURNS_ALONE = 2
#: s an executor turn of the drain waits for a message.
DRAIN_TURN = 0.01


def _drain(node: BagRecorder, executor, timeout: float) -> None:
    """Take what is in flight until the queue is quiet (:data:`DRAIN_IDLE_TURNS`), or ``timeout``.

    Quiet is counted in turns of the executor that found no message, not in wall time: a
    recorder that the scheduler holds off the CPU for a while finds its queue as full as it
    was, and takes the rest before it closes the bag.
    """
    deadline = time.monotonic() + timeout
    idle = 0
    while time.monotonic() < deadline:
        before = node.received
        executor.spin_once(timeout_sec=DRAIN_TURN)
        idle = idle + 1 if node.received == before else 0
        if idle >= DRAIN_IDLE_TURNS or (idle >= DRAIN_IDLE_TURNS_ALONE
                                        and not node.publishers_left()):
            return


def main(args: list[str] | None = None) -> int:
    """Run the recorder until SIGINT/SIGTERM; return the exit status."""
    stop = {'signal': None}

    def on_signal(signum, _frame):
        stop['signal'] = signum

    phases.mark(RECORDER, 'main')
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    phases.mark(RECORDER, 'rclpy_init')
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        node = BagRecorder()
    except (BagError, rclpy.exceptions.ParameterException) as exc:
        print(f'bag_recorder: {exc}', file=sys.stderr)
        rclpy.try_shutdown()
        return 1
    try:
        executor = make_executor(kind=node.get_parameter('executor').value)
    except ValueError as exc:
        print(f'bag_recorder: {exc}', file=sys.stderr)
        node.close()
        node.destroy_node()
        rclpy.try_shutdown()
        return 1
    executor.add_node(node)
    phases.mark(RECORDER, 'constructed')
    drain_timeout = 3.0     # > the nodes' FLUSH_TIMEOUT: their last messages come in
    try:
        while stop['signal'] is None:
            executor.spin_once(timeout_sec=STOP_POLL)
        phases.mark(RECORDER, 'stopping')
        _drain(node, executor, drain_timeout)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        phases.mark(RECORDER, 'drained')
        node.close()
        phases.mark(RECORDER, 'closed')
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
        phases.mark(RECORDER, 'exit')
    return 0


if __name__ == '__main__':
    sys.exit(main())
