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

Parameters: :attr:`BagRecorder.PARAMS`, defaults in the ``bag_recorder`` section of
config/nodes.yaml, declared and refused as every node's (:mod:`neuroarm_ros.nodes.params`);
the names given to every node (``mode``, ...) it accepts and has no use for. ``main`` is
:func:`neuroarm_ros.nodes.common.run_node`'s, as every node's.

SIGINT and SIGTERM: the node keeps taking messages until its queue has been quiet for about
0.2 s (20 turns of its executor in a row without a message), or for two such turns once no
publisher of its topics is left (the graph's nodes go only once the recorder has
acknowledged their last messages: what they sent is in its queue), at most
:data:`DRAIN_TIMEOUT` (3 s); then it closes the bag (summary, footer, metadata.yaml). Turns,
not wall time: a recorder held off the CPU still finds and takes what its queue holds.

Resets: a reset of the plant puts simulation time back to 0. The recorder marks each in
the bag: metadata.yaml's ``custom_data`` entry ``epoch_starts_ns`` lists the bag times
(comma-separated ns) of the first ``hand`` message of each epoch after the first, which
``neuroarm analyze`` splits the run at (:data:`EPOCH_STARTS_KEY`).
"""

from __future__ import annotations

from pathlib import Path
import re
import struct
import sys
import time

from rclpy.executors import ExternalShutdownException
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from neuroarm_ros import phases
from neuroarm_ros.bag.analysis import EPOCH_STARTS_KEY
from neuroarm_ros.bag.errors import BagError
from neuroarm_ros.bag.metadata import make_qos
from neuroarm_ros.bag.writer import BagWriter, STORAGES
from neuroarm_ros.interface import qos_kind, QosKind, RECORDER, TOPICS
from neuroarm_ros.nodes.common import COMMON_PARAMS, ProcessNode, run_node, StartupError
from neuroarm_ros.nodes.compose import EXECUTORS
from neuroarm_ros.nodes.params import ParamSpec
from neuroarm_ros.nodes.qos import profile as qos_profile

__all__ = ['BagRecorder', 'DRAIN_IDLE_TURNS', 'DRAIN_IDLE_TURNS_ALONE', 'DRAIN_TIMEOUT',
           'DRAIN_TURN', 'GRAPH_TOPICS', 'default_bag_path', 'main']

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


def _storage_refused(value: str) -> str | None:
    if value not in STORAGES:
        return f'storage {value!r} unknown; expected {" or ".join(STORAGES)}'
    return None


def _regex_refused(value: str) -> str | None:
    try:
        re.compile(value)
    except re.error as exc:
        return f'regex {value!r} is invalid: {exc}'
    return None


class BagRecorder(ProcessNode):
    """Record topics into a rosbag2 bag; see the module docstring.

    Its parameters are :attr:`PARAMS` (all read-only), defaults in config/nodes.yaml.
    """

    NAME = RECORDER
    PARAMS = (
        ParamSpec('bag', 'string', '[path] bag directory ("" = bags/<local time> below the '
                  'working directory); an existing path is never overwritten', read_only=True),
        ParamSpec('storage', 'string', 'storage: mcap or sqlite3', read_only=True,
                  check=_storage_refused),
        ParamSpec('topics', 'string_array',
                  "[topic names] topics to record, relative names in the node's namespace "
                  '([] = the graph topic table)', read_only=True),
        ParamSpec('compression', 'string',
                  "'zstd' compresses MCAP chunks (about 3x smaller); '' = none",
                  read_only=True),
        ParamSpec('regex', 'string',
                  '[regular expression] also record discovered topics whose full name matches '
                  '("" = none)', read_only=True, check=_regex_refused),
        ParamSpec('all_topics', 'bool', 'record every discovered topic (hidden ones excepted)',
                  read_only=True),
        ParamSpec('split_duration', 'double',
                  '[s] message time after which a new file starts (0 = never)',
                  low=0.0, high=1e9, read_only=True),
        ParamSpec('split_size', 'integer', '[bytes] size after which a new file starts '
                  '(0 = never)', low=0, high=2**62, read_only=True),
        ParamSpec('flush_interval', 'double',
                  '[s] wall time between seals of data to disk; bounds the loss on a crash',
                  low=0.01, high=1.0, read_only=True),
        ParamSpec('depth', 'integer', '[messages] subscription queue depth a topic',
                  low=1, high=100000, read_only=True),
        ParamSpec('executor', 'string',
                  'events (rclpy EventsExecutor, measured about 2x the throughput) or single',
                  choices=EXECUTORS, read_only=True),
        ParamSpec('discovery_period', 'double',
                  '[s] wall time between graph discoveries, for regex, all_topics and topics '
                  'not in the graph topic table', low=0.05, high=60.0, read_only=True),
    )
    #: A bag the recorder cannot write, or a refused parameter, exits 1.
    REFUSED_STATUS = 1

    def __init__(self, **kwargs) -> None:
        """Declare parameters, open the bag and subscribe to the configured topics.

        Raises:
            StartupError: a refused parameter, or a bag that cannot be written (one line).
        """
        super().__init__(self.PARAMS, accepted={spec.name for spec in COMMON_PARAMS},
                         **kwargs)
        p = self.p
        try:
            self.writer = BagWriter(
                p['bag'] or str(default_bag_path()), storage=p['storage'],
                split_duration=p['split_duration'] or None,
                split_size=p['split_size'] or None, flush_interval=p['flush_interval'],
                compression=p['compression'] or None,
                custom_data={'recorder': 'neuroarm_ros bag_recorder',
                             'namespace': self.get_namespace()})
            self.writer.open()
        except BagError as exc:
            message = f'{self.get_name()}: {exc}'
            self.destroy_node()
            raise StartupError(message) from None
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
        topics = [t for t in p['topics'] if t]
        names = sorted(topics or list(GRAPH_TOPICS),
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

    def on_stop(self, executor) -> None:
        """Once stopped: take what is in flight (:func:`_drain`), close the bag, end the spin.

        The hook of :func:`~neuroarm_ros.nodes.common.run_node` between the stop and
        ``destroy_node``; phases ``drained`` and ``closed``. The bag is closed however the
        drain ends.
        """
        try:
            _drain(self, executor, DRAIN_TIMEOUT)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        finally:
            phases.mark(self.NAME, 'drained')
            self.close()
            phases.mark(self.NAME, 'closed')
            executor.shutdown()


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
#: s a stopping recorder drains at most: more than the nodes' FLUSH_TIMEOUT
#: (:mod:`neuroarm_ros.nodes.common`), so their last messages come in.
DRAIN_TIMEOUT = 3.0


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
    """Run the recorder until SIGINT/SIGTERM; return the exit status (1: refused to start)."""
    return run_node(BagRecorder, args)


if __name__ == '__main__':
    sys.exit(main())
