# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""A rosbag2 writer with bounded loss on a crash and splits by duration or size.

Built on rosbags' storage writers (MCAP and sqlite3 of rosbags 0.11.9), which
write the MCAP summary/footer, the sqlite3 commit and ``metadata.yaml`` only on
close. :class:`BagWriter` adds what a recorder needs:

* **Bounded loss.** Every ``flush_interval`` seconds (default 0.25 s, wall
  time, from a small background thread) the pending MCAP chunk is sealed and
  handed to the operating system (sqlite3: the transaction is committed). A
  process killed by SIGKILL therefore leaves every message written more than
  ``flush_interval`` before the kill on disk, as complete MCAP chunks
  followed by no footer. :func:`neuroarm_ros.bag.repair.repair_bag` (``neuroarm
  bag repair PATH``) turns such a bag into a valid one.
* **Splits** into ``<name>_0.mcap``, ``<name>_1.mcap``, ... (as rosbag2 names
  them) by message-time duration or file size, with one ``metadata.yaml``
  listing every file.
* Refuses to overwrite an existing path; thread-safe ``write``.
"""

from __future__ import annotations

from collections import defaultdict
from importlib.metadata import version as _dist_version
from io import BytesIO
from pathlib import Path
import sqlite3
import threading
import time
from typing import Sequence

from backports import zstd as _zstd
from rosbags.interfaces import Connection, ConnectionExtRosbag2, MessageDefinition
from rosbags.interfaces import MessageDefinitionFormat, Qos
from rosbags.rosbag2.storage_mcap import McapWriter, PendingChunk, write_record, write_string
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Writer
from rosbags.typesys import get_typestore, Stores

from neuroarm_ros.bag.errors import BagError, BagExistsError
from neuroarm_ros.bag.metadata import dump_metadata, FileStats, serialize_qos, write_metadata
from neuroarm_ros.bag.metadata import yaml_text

__all__ = [
    'BagWriter',
    'DEFAULT_FLUSH_INTERVAL',
    'STORAGES',
    'jazzy_typestore',
]

#: Default period (s) at which pending data is sealed and handed to the OS.
DEFAULT_FLUSH_INTERVAL = 0.25

#: storage name -> file suffix.
STORAGES = {'mcap': '.mcap', 'sqlite3': '.db3'}

_TYPESTORE = None


def jazzy_typestore():
    """Return the (cached) rosbags typestore of ROS 2 Jazzy's standard messages."""
    global _TYPESTORE
    if _TYPESTORE is None:
        _TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
    return _TYPESTORE


class _McapFile(McapWriter):
    """rosbags' MCAP storage writer, on a file name of our choosing, that can seal chunks."""

    def __init__(self, path: Path, compress: bool = False) -> None:  # noqa: D107
        # Mirrors McapWriter.__init__ (rosbags 0.11.9) with our file name.
        self.path = path
        self.bio = path.open('xb')
        self.bio.write(b'\x89MCAP\x30\r\n')
        rec = BytesIO()
        write_string(rec, 'ros2')
        write_string(rec, f'rosbags-{_dist_version("rosbags")}')
        write_record(self.bio, 0x01, rec)
        self.schemas = []
        self.channels = []
        self.chunks = []
        self.chunk = PendingChunk(2**63 - 1, 0, BytesIO(), defaultdict(list))
        self.compression = 'zstd' if compress else ''
        self.compressor = _zstd.compress if compress else (lambda x: x)
        self.message_start_time = 2**63 - 1
        self.message_end_time = 0
        self.channel_stats = {}
        self.bio.flush()

    def seal(self) -> None:
        """Write the pending chunk (if it holds messages) and hand the bytes to the OS."""
        if self.chunk.msgs:
            self.close_chunk()
        self.bio.flush()

    def size(self) -> int:
        """Bytes written so far, pending chunk included."""
        return self.bio.tell() + self.chunk.bio.tell()


class _Sqlite3File(Sqlite3Writer):
    """rosbags' sqlite3 storage writer, on a file name of our choosing, committing on seal."""

    def __init__(self, path: Path) -> None:  # noqa: D107 -- mirrors Sqlite3Writer.__init__
        if path.exists():
            raise BagExistsError(f'{path} exists already, not overwriting')
        self.path = path
        # check_same_thread=False: the flusher thread commits; BagWriter serialises access.
        self.conn = sqlite3.connect(f'file:{self.path}', uri=True, check_same_thread=False)
        self.conn.executescript(self.SQLITE_SCHEMA)
        self.cursor = self.conn.cursor()
        self.conn.commit()

    def seal(self) -> None:
        """Commit the open transaction."""
        self.conn.commit()

    def size(self) -> int:
        """Approximate bytes written so far."""
        try:
            return self.path.stat().st_size
        except OSError:
            return 0


class _Segment:
    """One storage file of the bag and its statistics."""

    def __init__(self, path: Path, storage: str, compress: bool) -> None:
        self.path = path
        self.file = _McapFile(path, compress) if storage == 'mcap' else _Sqlite3File(path)
        self.start_ns = 2**63 - 1
        self.end_ns = 0
        self.count = 0
        self.counts: dict[int, int] = defaultdict(int)

    def stats(self) -> FileStats:
        if not self.count:
            return FileStats(self.path, 0, 0, 0)
        return FileStats(self.path, self.start_ns, self.end_ns, self.count)


class BagWriter:
    """Write a rosbag2 bag (directory) with bounded crash loss and splits.

    Use as a context manager, or call :meth:`open` and :meth:`close`::

        with BagWriter('bags/run1') as bag:
            h = bag.add_topic('/arm/hand', 'geometry_msgs/msg/PointStamped')
            bag.write(h, t_ns, cdr_bytes)

    Args:
        path: The bag directory; must not exist.
        storage: ``'mcap'`` (default, as in Jazzy) or ``'sqlite3'``.
        split_duration: Start a new file when the message time span of the current one
            would exceed this many seconds (``None``: never).
        split_size: Start a new file when the current one exceeds this many bytes.
        flush_interval: Seal and hand pending data to the OS at this wall-time period (s);
            bounds what a SIGKILL loses. ``None`` disables the background thread
            (then only :meth:`flush` and :meth:`close` write).
        version: rosbag2 metadata version, 9 (Jazzy) or 8 (Humble can read it).
        custom_data: Strings stored under ``custom_data`` in metadata.yaml.
        compression: ``'zstd'`` to compress MCAP chunks (read by rosbags, the ``mcap``
            library, Foxglove and rosbag2's MCAP plugin), or ``None``.

    Raises:
        BagError: Bad arguments (storage, split values, version).
    """

    def __init__(self, path: str | Path, *, storage: str = 'mcap',
                 split_duration: float | None = None, split_size: int | None = None,
                 flush_interval: float | None = DEFAULT_FLUSH_INTERVAL, version: int = 9,
                 custom_data: dict[str, str] | None = None,
                 compression: str | None = None) -> None:
        if storage not in STORAGES:
            raise BagError(f'storage {storage!r} unknown; expected one of {sorted(STORAGES)}')
        if version not in (8, 9):
            raise BagError(f'metadata version {version} unsupported; expected 8 or 9')
        if compression not in (None, '', 'none', 'zstd'):
            raise BagError(f'compression {compression!r} unknown; expected zstd or none')
        if compression == 'zstd' and storage != 'mcap':
            raise BagError('zstd compression needs the mcap storage')
        self.compress = compression == 'zstd'
        if split_duration is not None and not split_duration > 0:
            raise BagError(f'split duration {split_duration!r} s must be > 0')
        if split_size is not None and not split_size > 0:
            raise BagError(f'split size {split_size!r} bytes must be > 0')
        if flush_interval is not None and not flush_interval > 0:
            raise BagError(f'flush interval {flush_interval!r} s must be > 0')
        self.path = Path(path)
        self.storage = storage
        self.split_duration_ns = None if split_duration is None else int(split_duration * 1e9)
        self.split_size = split_size
        self.flush_interval = flush_interval
        self.version = version
        self.custom_data = dict(custom_data or {})
        self.connections: list[Connection] = []
        self.counts: dict[int, int] = {}
        self._closed: list[FileStats] = []
        self._segment: _Segment | None = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._open = False
        self.last_seal = 0.0

    # -- life cycle -----------------------------------------------------------------------

    def open(self) -> 'BagWriter':
        """Create the bag directory and the first file; start the flusher.

        Returns:
            self.

        Raises:
            BagExistsError: The path exists (bags are never overwritten).
        """
        if self._open:
            raise BagError(f'bag {self.path} is open already')
        try:
            self.path.mkdir(parents=True)
        except FileExistsError:
            raise BagExistsError(f'{self.path} exists already, not overwriting') from None
        except OSError as exc:
            raise BagError(f'cannot create bag {self.path}: {exc.strerror}') from None
        self._segment = self._new_segment(0)
        self._open = True
        self.last_seal = time.monotonic()
        if self.flush_interval is not None:
            self._thread = threading.Thread(target=self._flusher, name='bag-flusher',
                                            daemon=True)
            self._thread.start()
        return self

    def __enter__(self) -> 'BagWriter':
        """Open on entering the context."""
        return self.open()

    def __exit__(self, *exc) -> bool:
        """Close on leaving the context, also on an exception (what was written is kept)."""
        if self._open:
            self.close()
        return False

    def close(self) -> Path:
        """Seal the last file, write its summary and ``metadata.yaml``.

        Returns:
            The path of metadata.yaml.
        """
        if not self._open:
            raise BagError(f'bag {self.path} is not open')
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        with self._lock:
            self._close_segment()
            self._open = False
            info = self._metadata()
        return write_metadata(self.path, info)

    @property
    def is_open(self) -> bool:
        """True between open and close."""
        return self._open

    # -- topics and messages --------------------------------------------------------------

    def add_topic(self, topic: str, msgtype: str, *, offered_qos: Sequence[Qos] = (),
                  msgdef: str | None = None, rihs01: str | None = None) -> int:
        """Register a topic; return the handle :meth:`write` takes.

        Args:
            topic: Fully qualified topic name.
            msgtype: ROS 2 type name, e.g. ``sensor_msgs/msg/JointState``.
            offered_qos: The publishers' QoS profiles (stored in the metadata).
            msgdef: Message definition (ros2msg text with dependencies); default from the
                Jazzy typestore.
            rihs01: Type hash; default from the Jazzy typestore.

        Returns:
            A handle (the connection id).

        Raises:
            BagError: Unknown type without msgdef/rihs01, or the topic is registered already.
        """
        if msgdef is None or rihs01 is None:
            store = jazzy_typestore()
            try:
                gen, _ = store.generate_msgdef(msgtype, ros_version=2)
                digest = store.hash_rihs01(msgtype)
            except Exception:
                raise BagError(f'message type {msgtype!r} of {topic} unknown to the Jazzy '
                               'typestore; pass msgdef and rihs01') from None
            msgdef = gen if msgdef is None else msgdef
            rihs01 = digest if rihs01 is None else rihs01
        fmt = (MessageDefinitionFormat.IDL if msgdef.startswith('=' * 80 + '\nIDL: ')
               else MessageDefinitionFormat.MSG)
        with self._lock:
            if not self._open:
                raise BagError(f'bag {self.path} is not open')
            if any(c.topic == topic for c in self.connections):
                raise BagError(f'topic {topic} is registered already')
            conn = Connection(
                id=len(self.connections) + 1, topic=topic, msgtype=msgtype,
                msgdef=MessageDefinition(fmt, msgdef), digest=rihs01, msgcount=0,
                ext=ConnectionExtRosbag2('cdr', list(offered_qos)), owner=self)
            self.connections.append(conn)
            self.counts[conn.id] = 0
            self._register(self._segment, conn)
        return conn.id

    def write(self, handle: int, timestamp: int, data: bytes | memoryview) -> None:
        """Write one serialized (CDR) message; thread-safe.

        Args:
            handle: From :meth:`add_topic`.
            timestamp: Bag time of the message (ns), e.g. its receive time.
            data: The serialized message.
        """
        with self._lock:
            seg = self._segment
            if seg is None:
                raise BagError(f'bag {self.path} is not open')
            if seg.count and self._split_due(seg, timestamp):
                self._rotate()
                seg = self._segment
            conn = self.connections[handle - 1]
            seg.file.write(conn, timestamp, data)
            seg.count += 1
            seg.counts[handle] += 1
            if timestamp < seg.start_ns:
                seg.start_ns = timestamp
            if timestamp > seg.end_ns:
                seg.end_ns = timestamp
            self.counts[handle] += 1

    def flush(self) -> None:
        """Seal pending data now (MCAP chunk to the OS, sqlite3 commit)."""
        with self._lock:
            if self._segment is not None:
                self._segment.file.seal()
                self.last_seal = time.monotonic()

    def topic_counts(self) -> dict[str, int]:
        """Messages written so far, by topic."""
        with self._lock:
            return {c.topic: self.counts[c.id] for c in self.connections}

    @property
    def files(self) -> list[Path]:
        """The storage files so far."""
        with self._lock:
            paths = [f.path for f in self._closed]
            if self._segment is not None:
                paths.append(self._segment.path)
            return paths

    # -- internals ------------------------------------------------------------------------

    def _flusher(self) -> None:
        while not self._stop.wait(self.flush_interval):
            try:
                self.flush()
            except Exception:  # noqa: BLE001 -- a full disk must not kill the recorder thread
                pass

    def _new_segment(self, index: int) -> _Segment:
        name = f'{self.path.name}_{index}{STORAGES[self.storage]}'
        seg = _Segment(self.path / name, self.storage, self.compress)
        for conn in self.connections:
            self._register(seg, conn)
        return seg

    def _register(self, seg: _Segment, conn: Connection) -> None:
        if not any(c.msgtype == conn.msgtype for c in self.connections if c.id < conn.id):
            seg.file.add_msgtype(conn)
        seg.file.add_connection(conn, serialize_qos(conn.ext.offered_qos_profiles,
                                                    self.version))

    def _split_due(self, seg: _Segment, timestamp: int) -> bool:
        if self.split_duration_ns is not None:
            if max(timestamp, seg.end_ns) - min(timestamp, seg.start_ns) > \
                    self.split_duration_ns:
                return True
        return self.split_size is not None and seg.file.size() >= self.split_size

    def _rotate(self) -> None:
        index = len(self._closed) + 1
        self._close_segment()
        self._segment = self._new_segment(index)

    def _close_segment(self) -> None:
        seg, self._segment = self._segment, None
        if seg is None:
            return
        stats = seg.stats()
        info = dump_metadata(self.storage, [stats],
                             [(c, seg.counts.get(c.id, 0)) for c in self.connections],
                             version=self.version, custom_data=self.custom_data)
        seg.file.close(self.version, yaml_text(info).strip())
        self._closed.append(stats)

    def _metadata(self) -> dict:
        return dump_metadata(self.storage, self._closed,
                             [(c, self.counts[c.id]) for c in self.connections],
                             version=self.version, custom_data=self.custom_data)
