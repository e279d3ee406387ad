# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Recover a bag whose recorder was killed before closing (``neuroarm bag repair``).

rosbags writes the MCAP summary and footer, and ``metadata.yaml``, only on close.
:class:`neuroarm_ros.bag.writer.BagWriter` seals a complete MCAP chunk (or
commits the sqlite3 transaction) every ``flush_interval`` seconds, so a killed
recorder leaves complete chunks followed by at most one partial chunk. The
repair reads each footer-less MCAP file record by record with the ``mcap``
library's stream reader, keeps every complete chunk, drops the partial tail,
rewrites the file as a valid MCAP (summary, statistics, footer) and writes a
fresh ``metadata.yaml`` for all files of the bag, as ``ros2 bag reindex`` does.
Files that are already complete are left alone.
"""

from __future__ import annotations

import os
from pathlib import Path
import re
import sqlite3
from typing import NamedTuple

from mcap.exceptions import McapError
from mcap.records import Channel, Chunk, Footer, Message, Schema
from mcap.stream_reader import breakup_chunk, StreamReader
from rosbags.interfaces import Connection, ConnectionExtRosbag2, MessageDefinition
from rosbags.interfaces import MessageDefinitionFormat
from rosbags.rosbag2.errors import ReaderError
from rosbags.rosbag2.metadata import parse_qos
from rosbags.rosbag2.storage_mcap import McapReader
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Reader
from rosbags.typesys import get_typestore, Stores
from rosbags.typesys.msg import get_types_from_msg

from neuroarm_ros.bag.errors import BagFormatError, BagNotFoundError
from neuroarm_ros.bag.metadata import dump_metadata, FileStats, serialize_qos, write_metadata
from neuroarm_ros.bag.metadata import yaml_text
from neuroarm_ros.bag.writer import _McapFile, jazzy_typestore

__all__ = [
    'FileRepair',
    'RepairReport',
    'mcap_is_complete',
    'repair_bag',
    'storage_files',
]

_MAGIC = b'\x89MCAP0\r\n'


class FileRepair(NamedTuple):
    """What the repair did to one storage file.

    Attributes:
        path: The file.
        repaired: True if it was rewritten (it had no valid footer).
        messages: Messages it holds afterwards.
        dropped_bytes: Bytes of an incomplete tail that were discarded.
    """

    path: Path
    repaired: bool
    messages: int
    dropped_bytes: int


class RepairReport(NamedTuple):
    """Result of :func:`repair_bag`.

    Attributes:
        path: The bag directory.
        files: One entry a storage file.
        metadata_written: True if metadata.yaml was (re)written.
    """

    path: Path
    files: list[FileRepair]
    metadata_written: bool

    @property
    def changed(self) -> bool:
        """True if anything was rewritten."""
        return self.metadata_written or any(f.repaired for f in self.files)


def storage_files(bagdir: Path) -> list[Path]:
    """The storage files of a bag directory, in split order (``name_0``, ``name_1``, ...).

    Args:
        bagdir: The bag directory.

    Returns:
        Paths of ``*.mcap`` and ``*.db3`` files.
    """
    def key(p: Path):
        m = re.search(r'_(\d+)$', p.stem)
        return (int(m.group(1)) if m else -1, p.name)
    return sorted((p for p in bagdir.iterdir()
                   if p.is_file() and p.suffix in ('.mcap', '.db3')), key=key)


def mcap_is_complete(path: Path) -> bool:
    """True if an MCAP file ends with a footer and the closing magic."""
    try:
        with path.open('rb') as f:
            if f.read(8) != _MAGIC:
                return False
            size = f.seek(0, 2)
            if size < 8 + 37:
                return False
            f.seek(-37, 2)
            tail = f.read(37)
    except OSError:
        return False
    return tail[-8:] == _MAGIC and tail[0] == 0x02


def _rihs01(msgtype: str, msgdef: str) -> str:
    """Type hash of a message definition (as stored in the schema record)."""
    store = jazzy_typestore()
    try:
        if store.generate_msgdef(msgtype, ros_version=2)[0] == msgdef:
            return store.hash_rihs01(msgtype)
    except Exception:  # noqa: BLE001 -- unknown to the Jazzy store: parse below
        pass
    try:
        custom = get_typestore(Stores.EMPTY)
        custom.register(get_types_from_msg(msgdef, msgtype))
        return custom.hash_rihs01(msgtype)
    except Exception:  # noqa: BLE001 -- readers accept an empty hash
        return ''


def _salvage_mcap(path: Path) -> tuple[dict, dict, list, int]:
    """Read the complete chunks of a (footer-less) MCAP file.

    Returns:
        (schemas by id, channels by id, messages, byte offset after the last good record).
    """
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    good_end = 0
    with path.open('rb') as f:
        reader = StreamReader(f, emit_chunks=True, record_size_limit=2**31)
        try:
            for record in reader.records:
                if isinstance(record, Chunk):
                    try:
                        inner = breakup_chunk(record)
                    except Exception:  # noqa: BLE001 -- damaged chunk: stop here
                        break
                else:
                    inner = [record]
                for rec in inner:
                    if isinstance(rec, Schema):
                        schemas[rec.id] = rec
                    elif isinstance(rec, Channel):
                        channels[rec.id] = rec
                    elif isinstance(rec, Message):
                        messages.append(rec)
                good_end = f.tell()
                if isinstance(record, Footer):
                    break
        except (McapError, EOFError, ValueError, OSError, UnicodeDecodeError):
            pass
        except Exception:  # noqa: BLE001 -- e.g. struct.error on a cut record
            pass
    if not good_end:
        raise BagFormatError(f'{path} is not an MCAP file (bad magic or header)')
    return schemas, channels, messages, good_end


def _rewrite_mcap(path: Path) -> tuple[list[Connection], dict[int, int], FileStats, int]:
    """Rewrite a footer-less MCAP file in place as a valid one."""
    size = path.stat().st_size
    schemas, channels, messages, good_end = _salvage_mcap(path)
    conns: list[Connection] = []
    by_channel: dict[int, Connection] = {}
    for cid, ch in sorted(channels.items()):
        schema = schemas.get(ch.schema_id)
        if schema is None:
            continue
        msgdef = schema.data.decode()
        fmt = (MessageDefinitionFormat.IDL if schema.encoding in ('ros2idl', 'omgidl')
               else MessageDefinitionFormat.MSG)
        qos = parse_qos(ch.metadata.get('offered_qos_profiles', ''))
        conn = Connection(id=len(conns) + 1, topic=ch.topic, msgtype=schema.name,
                          msgdef=MessageDefinition(fmt, msgdef),
                          digest=_rihs01(schema.name, msgdef), msgcount=0,
                          ext=ConnectionExtRosbag2(ch.message_encoding or 'cdr', qos),
                          owner=None)
        conns.append(conn)
        by_channel[cid] = conn
    tmp = path.with_name(path.name + '.repair')
    if tmp.exists():
        tmp.unlink()
    out = _McapFile(tmp)
    seen: set[str] = set()
    for conn in conns:
        if conn.msgtype not in seen:
            out.add_msgtype(conn)
            seen.add(conn.msgtype)
        out.add_connection(conn, serialize_qos(conn.ext.offered_qos_profiles, 9))
    counts = {c.id: 0 for c in conns}
    start, end, total = 2**63 - 1, 0, 0
    messages.sort(key=lambda m: m.log_time)
    for msg in messages:
        conn = by_channel.get(msg.channel_id)
        if conn is None:
            continue
        out.write(conn, msg.log_time, msg.data)
        counts[conn.id] += 1
        total += 1
        start, end = min(start, msg.log_time), max(end, msg.log_time)
    stats = FileStats(path, start if total else 0, end if total else 0, total)
    info = dump_metadata('mcap', [stats], [(c, counts[c.id]) for c in conns])
    out.close(9, yaml_text(info).strip())
    with tmp.open('rb') as f:
        os.fsync(f.fileno())
    tmp.replace(path)
    return conns, counts, stats, size - good_end


def _read_complete(path: Path) -> tuple[list[Connection], dict[int, int], FileStats]:
    """Statistics of a complete storage file (MCAP with footer, or sqlite3)."""
    storage = McapReader(path) if path.suffix == '.mcap' else Sqlite3Reader(path)
    try:
        storage.open()
    except (ReaderError, sqlite3.Error, OSError, KeyError, ValueError) as exc:
        raise BagFormatError(f'{path}: cannot read: {exc}') from None
    try:
        conns = list(storage.connections)
        counts = {c.id: c.msgcount for c in conns}
        if path.suffix == '.db3':
            # rosbags' sqlite3 reader has no statistics: scan the timestamps.
            stamps = [t for _, t, _ in storage.messages(conns)]
            n = len(stamps)
            stats = FileStats(path, min(stamps) if n else 0, max(stamps) if n else 0, n)
        else:
            md = storage.metadata
            n = md.message_count
            stats = FileStats(path, md.start_time if n else 0, md.end_time - 1 if n else 0, n)
    finally:
        storage.close()
    return conns, counts, stats


def repair_bag(path: str | Path) -> RepairReport:
    """Make a bag readable again after its recorder was killed.

    Rewrites every MCAP file without a valid footer (keeping all complete chunks) and
    writes ``metadata.yaml`` if it is missing or any file was rewritten. A bag that
    is complete is left unchanged.

    Args:
        path: The bag directory.

    Returns:
        What was done.

    Raises:
        BagNotFoundError: The path does not exist or holds no storage files.
        BagFormatError: A file is not MCAP/sqlite3 at all.
    """
    bagdir = Path(path)
    if not bagdir.exists():
        raise BagNotFoundError(f'bag {bagdir} does not exist')
    if not bagdir.is_dir():
        raise BagNotFoundError(f'{bagdir} is not a bag directory (repair takes the directory)')
    files = storage_files(bagdir)
    if not files:
        raise BagNotFoundError(f'{bagdir} holds no .mcap or .db3 files: not a bag')
    storages = {'mcap' if p.suffix == '.mcap' else 'sqlite3' for p in files}
    if len(storages) > 1:
        raise BagFormatError(f'{bagdir} mixes .mcap and .db3 files')
    storage = storages.pop()
    results: list[FileRepair] = []
    stats: list[FileStats] = []
    topics: dict[tuple[str, str], list] = {}
    for file in files:
        dropped = 0
        repaired = False
        if storage == 'mcap' and not mcap_is_complete(file):
            conns, counts, fstats, dropped = _rewrite_mcap(file)
            repaired = True
        else:
            conns, counts, fstats = _read_complete(file)
        for conn in conns:
            key = (conn.topic, conn.msgtype)
            if key not in topics:
                topics[key] = [conn, 0]
            topics[key][1] += counts.get(conn.id, 0)
        stats.append(fstats)
        results.append(FileRepair(file, repaired, fstats.count, dropped))
    meta = bagdir / 'metadata.yaml'
    write = not meta.exists() or any(r.repaired for r in results)
    if write:
        topic_list = []
        for i, (conn, n) in enumerate(topics.values()):
            topic_list.append((conn._replace(id=i + 1), n))
        write_metadata(bagdir, dump_metadata(storage, stats, topic_list))
    return RepairReport(bagdir, results, write)
