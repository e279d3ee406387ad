# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""rosbag2 ``metadata.yaml`` for bags of one or several files (splits).

rosbags' own :class:`rosbags.rosbag2.Writer` writes one storage file a bag;
the recorder splits and the repair step rebuilds, so both write the metadata
here, in the layout of rosbag2 version 9 (Jazzy) or 8 (readable by Humble).
"""

from __future__ import annotations

from io import StringIO
from pathlib import Path
from typing import NamedTuple, Sequence

from rosbags.interfaces import Connection, Qos, QosDurability, QosHistory, QosLiveliness
from rosbags.interfaces import QosReliability, QosTime
from rosbags.rosbag2.metadata import dump_qos_v8, dump_qos_v9
from ruamel.yaml import YAML

__all__ = [
    'FileStats',
    'dump_metadata',
    'make_qos',
    'serialize_qos',
    'write_metadata',
]

#: rmw's "infinite" duration, as rosbag2 stores it (2**63 - 1 ns).
INFINITE_NS = 2**63 - 1


class FileStats(NamedTuple):
    """What metadata.yaml says about one storage file of a bag.

    Attributes:
        path: The file (only its name is stored: rosbag2 files sit in the bag directory).
        start_ns: Timestamp of its first message (ns), or 0 if it holds none.
        end_ns: Timestamp of its last message (ns), or 0 if it holds none.
        count: Number of messages.
    """

    path: Path
    start_ns: int
    end_ns: int
    count: int


def make_qos(history: int = 1, depth: int = 10, reliability: int = 1, durability: int = 2,
             deadline_ns: int = INFINITE_NS, lifespan_ns: int = INFINITE_NS,
             liveliness: int = 1, lease_ns: int = INFINITE_NS,
             avoid_ros_namespace_conventions: bool = False) -> Qos:
    """Build a rosbags QoS record from the integer policy values rmw (and rclpy) use.

    The enum values of rclpy's ``QoS*Policy`` and rosbags' ``Qos*`` agree
    (e.g. reliability 1 reliable, 2 best effort; durability 1 transient local,
    2 volatile), so a node passes ``policy.value``.

    Args:
        history: 1 keep last, 2 keep all.
        depth: History depth.
        reliability: 1 reliable, 2 best effort.
        durability: 1 transient local, 2 volatile.
        deadline_ns: Deadline (ns); 0 or 2**63 - 1 mean none.
        lifespan_ns: Lifespan (ns).
        liveliness: 1 automatic, 3 manual by topic.
        lease_ns: Liveliness lease duration (ns).
        avoid_ros_namespace_conventions: As in rmw.

    Returns:
        The QoS record stored in the bag's metadata.
    """
    def _time(ns: int) -> QosTime:
        ns = INFINITE_NS if ns <= 0 or ns >= INFINITE_NS else int(ns)
        return QosTime(*divmod(ns, 1_000_000_000))

    def _enum(cls, value: int, unknown):
        try:
            return cls(int(value))
        except ValueError:
            return unknown

    return Qos(
        _enum(QosHistory, history, QosHistory.UNKNOWN), int(depth),
        _enum(QosReliability, reliability, QosReliability.UNKNOWN),
        _enum(QosDurability, durability, QosDurability.UNKNOWN),
        _time(deadline_ns), _time(lifespan_ns),
        _enum(QosLiveliness, liveliness, QosLiveliness.UNKNOWN), _time(lease_ns),
        bool(avoid_ros_namespace_conventions))


def serialize_qos(qos: Sequence[Qos], version: int) -> str:
    """Serialize offered QoS profiles as the string stored in the storage file.

    Args:
        qos: Offered profiles.
        version: Metadata version (8 or 9).

    Returns:
        YAML text (empty if there are no profiles).
    """
    dumped = dump_qos_v9(list(qos)) if version >= 9 else dump_qos_v8(list(qos))
    if isinstance(dumped, str):
        return dumped
    if not dumped:
        return ''
    stream = StringIO()
    yaml = YAML(typ='safe')
    yaml.default_flow_style = False
    yaml.dump(dumped, stream)
    return stream.getvalue().strip()


def dump_metadata(storage: str, files: Sequence[FileStats],
                  topics: Sequence[tuple[Connection, int]], *, version: int = 9,
                  custom_data: dict[str, str] | None = None) -> dict:
    """Build the ``rosbag2_bagfile_information`` mapping.

    Args:
        storage: ``'mcap'`` or ``'sqlite3'``.
        files: The storage files in order.
        topics: (connection, message count) for every topic.
        version: 9 (Jazzy) or 8 (Humble can read it).
        custom_data: Free key/value strings.

    Returns:
        The mapping (without the ``rosbag2_bagfile_information`` key around it).
    """
    dump_qos = dump_qos_v9 if version >= 9 else dump_qos_v8
    used = [f for f in files if f.count]
    start = min((f.start_ns for f in used), default=0)
    end = max((f.end_ns for f in used), default=0)
    count = sum(f.count for f in files)
    return {
        'version': version,
        'storage_identifier': storage,
        'relative_file_paths': [f.path.name for f in files],
        'duration': {'nanoseconds': max(0, end - start)},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': count,
        'topics_with_message_count': [
            {
                'topic_metadata': {
                    'name': conn.topic,
                    'type': conn.msgtype,
                    'serialization_format': 'cdr',
                    'offered_qos_profiles': dump_qos(list(conn.ext.offered_qos_profiles)),
                    'type_description_hash': conn.digest,
                },
                'message_count': n,
            }
            for conn, n in topics
        ],
        'compression_format': '',
        'compression_mode': '',
        'files': [
            {
                'path': f.path.name,
                'starting_time': {'nanoseconds_since_epoch': f.start_ns},
                'duration': {'nanoseconds': max(0, f.end_ns - f.start_ns)},
                'message_count': f.count,
            }
            for f in files
        ],
        'custom_data': dict(custom_data) if custom_data else None,
        'ros_distro': 'jazzy',
    }


def yaml_text(data: dict) -> str:
    """Dump a mapping as block-style YAML text."""
    yaml = YAML(typ='safe')
    yaml.default_flow_style = False
    stream = StringIO()
    yaml.dump(data, stream)
    return stream.getvalue()


def write_metadata(bagdir: Path, info: dict) -> Path:
    """Write ``metadata.yaml`` atomically (temporary file, then rename).

    Args:
        bagdir: The bag directory.
        info: The mapping from :func:`dump_metadata`.

    Returns:
        The path written.
    """
    path = Path(bagdir) / 'metadata.yaml'
    tmp = path.with_suffix('.yaml.tmp')
    tmp.write_text(yaml_text({'rosbag2_bagfile_information': info}), 'utf8')
    tmp.replace(path)
    return path
