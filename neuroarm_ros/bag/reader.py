# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Open and read bags with rosbags, turning every failure into one clear line.

:func:`open_bag` checks the path first (missing, empty directory, a directory
that is no bag, a bag whose recorder was killed) and maps rosbags' exceptions to
:mod:`neuroarm_ros.bag.errors`; :func:`read_messages` deserializes; :func:`bag_info`
summarises a bag as ``ros2 bag info`` does. No rclpy.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path
import sqlite3
import struct
from typing import Iterator, NamedTuple, Sequence

from rosbags.rosbag2 import Reader, ReaderError
from rosbags.typesys import get_typestore, Stores
from rosbags.typesys.msg import get_types_from_msg

from neuroarm_ros.bag.errors import BagFormatError, BagNotClosedError, BagNotFoundError
from neuroarm_ros.bag.repair import storage_files
from neuroarm_ros.bag.writer import jazzy_typestore

__all__ = ['RawMessages', 'TopicMessages', 'bag_info', 'format_info', 'open_bag', 'read_messages',
           'read_raw']


class TopicMessages(NamedTuple):
    """The messages of one topic, in bag order.

    Attributes:
        topic: Topic name.
        msgtype: ROS 2 type name.
        bag_ns: Bag (receive) timestamps, ns.
        messages: Deserialized messages (rosbags dataclasses).
    """

    topic: str
    msgtype: str
    bag_ns: list[int]
    messages: list


class RawMessages(NamedTuple):
    """The serialized messages of one topic, in bag order (not deserialized).

    Attributes:
        topic: Topic name.
        msgtype: ROS 2 type name.
        bag_ns: Bag (receive) timestamps, ns.
        data: The CDR bytes of each message.
    """

    topic: str
    msgtype: str
    bag_ns: list[int]
    data: list[bytes]


def _check_path(path: Path) -> None:
    if not path.exists():
        raise BagNotFoundError(f'bag {path} does not exist')
    if path.is_file():
        if path.suffix not in ('.mcap', '.db3'):
            raise BagNotFoundError(
                f'{path} is not a bag (expected a bag directory, an .mcap or a .db3 file)')
        if path.stat().st_size == 0:
            raise BagFormatError(f'{path} is empty')
        return
    entries = list(path.iterdir())
    if not entries:
        raise BagNotFoundError(f'{path} is an empty directory, not a bag')
    if not (path / 'metadata.yaml').exists():
        if storage_files(path):
            raise BagNotClosedError(
                f'bag {path} was not closed (recorder killed?): no metadata.yaml; '
                f'recover it with: neuroarm bag repair {path}')
        raise BagNotFoundError(f'{path} is not a bag (no metadata.yaml, .mcap or .db3 file)')


def _repair_target(path: Path) -> str:
    """What to give ``neuroarm bag repair`` (it takes a bag directory) for ``path``.

    The directory itself, the bag directory a lone storage file is in, or a directory to
    move a file into that shares its directory with other files.
    """
    if path.is_dir():
        return str(path)
    parent = path.parent
    if not (parent / 'metadata.yaml').exists() and storage_files(parent) == [path]:
        return str(parent)
    return f'DIR (after moving {path.name} into a new directory DIR of its own)'


@contextmanager
def open_bag(path: str | Path) -> Iterator[Reader]:
    """Open a bag (directory, or a single .mcap/.db3 file) for reading.

    Args:
        path: The bag.

    Yields:
        An open :class:`rosbags.rosbag2.Reader`.

    Raises:
        BagNotFoundError: Missing path, empty directory, a directory that is no bag.
        BagNotClosedError: Storage files without metadata.yaml (run ``neuroarm bag repair``).
        BagFormatError: Damaged or truncated files.
    """
    path = Path(path)
    _check_path(path)
    try:
        reader = Reader(path)
        reader.open()
    except (ReaderError, FileNotFoundError, OSError, sqlite3.Error, KeyError, ValueError,
            struct.error, AssertionError, UnicodeDecodeError) as exc:
        hint = ''
        text = str(exc).rstrip('.')
        if 'magic' in text or 'footer' in text.lower() or 'summary' in text:
            hint = f'; if the recorder was killed, try: neuroarm bag repair {_repair_target(path)}'
        raise BagFormatError(f'bag {path} is truncated or damaged: {text}{hint}') from None
    try:
        yield reader
    finally:
        reader.close()


def _typestore_for(connections) -> object:
    """The Jazzy typestore, extended by any type the bag defines that it does not know."""
    store = jazzy_typestore()
    missing = [c for c in connections if c.msgtype not in store.fielddefs]
    if not missing:
        return store
    store = get_typestore(Stores.ROS2_JAZZY)
    for conn in missing:
        try:
            store.register(get_types_from_msg(conn.msgdef.data, conn.msgtype))
        except Exception:  # noqa: BLE001 -- left undecodable; read_messages reports it
            pass
    return store


def read_messages(path: str | Path, topics: Sequence[str] | None = None,
                  ) -> dict[str, TopicMessages]:
    """Read and deserialize the messages of a bag.

    Args:
        path: The bag.
        topics: Only these topic names (default all).

    Returns:
        topic -> its messages, in bag order.

    Raises:
        BagError: See :func:`open_bag`; also on undecodable data.
    """
    out: dict[str, TopicMessages] = {}
    with open_bag(path) as reader:
        conns = [c for c in reader.connections if topics is None or c.topic in topics]
        store = _typestore_for(conns)
        for conn in conns:
            out.setdefault(conn.topic, TopicMessages(conn.topic, conn.msgtype, [], []))
        if not conns:
            return out
        try:
            for conn, stamp, data in reader.messages(connections=conns):
                entry = out[conn.topic]
                entry.bag_ns.append(stamp)
                entry.messages.append(store.deserialize_cdr(data, conn.msgtype))
        except (ReaderError, OSError, sqlite3.Error, struct.error, KeyError, ValueError,
                IndexError, AssertionError) as exc:
            raise BagFormatError(f'bag {path} cannot be read to the end: {exc}') from None
        except Exception as exc:  # noqa: BLE001 -- e.g. deserialization of a cut message
            raise BagFormatError(f'bag {path} holds undecodable data: {exc}') from None
    return out


def read_raw(path: str | Path, topics: Sequence[str], reader: Reader | None = None,
             ) -> dict[str, RawMessages]:
    """Read the serialized messages of some topics of a bag, without deserializing them.

    Only the chunks holding these topics are read (mcap); the caller decodes the bytes
    (:mod:`neuroarm_ros.bag.decode` turns a topic of fixed layout into arrays at once).

    Args:
        path: The bag.
        topics: The topic names to read.
        reader: The bag opened already (:func:`open_bag`): opening one parses its metadata
            and every topic's QoS, a tenth of a second for a bag of the graph.

    Returns:
        topic -> its messages, in bag order (topics the bag lacks are absent).

    Raises:
        BagError: See :func:`open_bag`; also on data that cannot be read to the end.
    """
    if reader is None:
        with open_bag(path) as opened:
            return read_raw(path, topics, opened)
    out: dict[str, RawMessages] = {}
    conns = [c for c in reader.connections if c.topic in topics]
    for conn in conns:
        out.setdefault(conn.topic, RawMessages(conn.topic, conn.msgtype, [], []))
    if not conns:
        return out
    try:
        for conn, stamp, data in reader.messages(connections=conns):
            entry = out[conn.topic]
            entry.bag_ns.append(stamp)
            entry.data.append(bytes(data))
    except (ReaderError, OSError, sqlite3.Error, struct.error, KeyError, ValueError,
            IndexError, AssertionError) as exc:
        raise BagFormatError(f'bag {path} cannot be read to the end: {exc}') from None
    return out


def bag_info(path: str | Path) -> dict:
    """Summarise a bag as ``ros2 bag info`` does.

    Args:
        path: The bag.

    Returns:
        A mapping: path, files (name, bytes), storage, duration_s, start_ns, end_ns,
        message_count, topics (name, type, count, serialization, qos).
    """
    path = Path(path)
    with open_bag(path) as reader:
        files = storage_files(path) if path.is_dir() else [path]
        storage = {'.mcap': 'mcap', '.db3': 'sqlite3'}.get(files[0].suffix, '?') if files \
            else '?'
        n = reader.message_count
        return {
            'path': str(path),
            'files': [{'name': f.name, 'bytes': f.stat().st_size} for f in files],
            'storage': storage,
            'duration_s': reader.duration / 1e9 if n else 0.0,
            'start_ns': reader.start_time if n else None,
            'end_ns': reader.end_time if n else None,
            'message_count': n,
            'topics': [
                {'name': c.topic, 'type': c.msgtype, 'count': c.msgcount,
                 'serialization': getattr(c.ext, 'serialization_format', 'cdr'),
                 'qos': [q.reliability.name.lower() + '/' + q.durability.name.lower()
                         for q in getattr(c.ext, 'offered_qos_profiles', [])]}
                for c in sorted(reader.connections, key=lambda c: c.topic)
            ],
        }


def _human_bytes(n: int) -> str:
    for unit in ('B', 'KiB', 'MiB', 'GiB'):
        if n < 1024 or unit == 'GiB':
            return f'{n:.1f} {unit}' if unit != 'B' else f'{n} B'
        n /= 1024
    return f'{n} B'


def format_info(info: dict) -> str:
    """Render :func:`bag_info` as the text ``ros2 bag info`` prints."""
    import time as _time

    def stamp(ns):
        if ns is None:
            return '-'
        sec = ns / 1e9
        return _time.strftime('%b %d %Y %H:%M:%S', _time.localtime(sec)) + \
            f'.{int(ns % 10**9 // 10**6):03d} ({sec:.9f})'

    size = sum(f['bytes'] for f in info['files'])
    lines = [
        f'Files:             {info["files"][0]["name"] if info["files"] else "-"}',
        *[f'                   {f["name"]}' for f in info['files'][1:]],
        f'Bag size:          {_human_bytes(size)}',
        f'Storage id:        {info["storage"]}',
        f'Duration:          {info["duration_s"]:.9f}s',
        f'Start:             {stamp(info["start_ns"])}',
        f'End:               {stamp(info["end_ns"])}',
        f'Messages:          {info["message_count"]}',
    ]
    width = max((len(t['name']) for t in info['topics']), default=0)
    for i, t in enumerate(info['topics']):
        head = 'Topic information: ' if i == 0 else '                   '
        qos = ', '.join(t['qos']) or '-'
        lines.append(f'{head}Topic: {t["name"]:<{width}} | Type: {t["type"]} | '
                     f'Count: {t["count"]} | Serialization Format: {t["serialization"]} | '
                     f'QoS: {qos}')
    if not info['topics']:
        lines.append('Topic information: ')
    return '\n'.join(lines)
