# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""BagWriter: round trip, splits, metadata, a second reader, refusal to overwrite."""

from __future__ import annotations

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import numpy as np
import pytest
from rosbags.rosbag2 import Reader

from neuroarm_ros.bag.errors import BagError, BagExistsError
from neuroarm_ros.bag.metadata import make_qos
from neuroarm_ros.bag.writer import BagWriter, jazzy_typestore

__all__: list[str] = []

STORE = jazzy_typestore()
JS = 'sensor_msgs/msg/JointState'
PS = 'geometry_msgs/msg/PointStamped'


def _joint_state(i: int):
    T = STORE.types
    header = T['std_msgs/msg/Header'](
        stamp=T['builtin_interfaces/msg/Time'](sec=i // 200, nanosec=(i % 200) * 5_000_000),
        frame_id='')
    return T[JS](header=header, name=['shoulder', 'elbow', 'wrist'],
                 position=np.array([i, -i, 0.5 * i], dtype=float),
                 velocity=np.zeros(3), effort=np.ones(3))


def _point(i: int):
    T = STORE.types
    header = T['std_msgs/msg/Header'](
        stamp=T['builtin_interfaces/msg/Time'](sec=0, nanosec=i), frame_id='shoulder')
    return T[PS](header=header, point=T['geometry_msgs/msg/Point'](x=float(i), y=0.0, z=-1.0))


def _fill(path, n=300, **kw):
    with BagWriter(path, **kw) as bag:
        hj = bag.add_topic('/arm/joint_states', JS, offered_qos=[make_qos(depth=10)])
        hp = bag.add_topic('/arm/goal', PS, offered_qos=[make_qos(depth=1, durability=1)])
        for i in range(n):
            bag.write(hj, 1_000_000_000 + i * 5_000_000, STORE.serialize_cdr(_joint_state(i), JS))
            if i % 100 == 0:
                bag.write(hp, 1_000_000_000 + i * 5_000_000, STORE.serialize_cdr(_point(i), PS))
    return path


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_round_trip_values_equal(tmp_path, storage):
    """Round trip values equal."""
    bag = _fill(tmp_path / 'b', storage=storage)
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts == {'/arm/joint_states': 300, '/arm/goal': 3}
        got = [STORE.deserialize_cdr(d, c.msgtype) for c, _, d in reader.messages()
               if c.topic == '/arm/joint_states']
    for i, msg in enumerate(got):
        np.testing.assert_array_equal(msg.position, [i, -i, 0.5 * i])
        assert list(msg.name) == ['shoulder', 'elbow', 'wrist']
        assert msg.header.stamp.nanosec == (i % 200) * 5_000_000


def test_metadata_has_types_hashes_and_qos(tmp_path):
    """Metadata has types hashes and qos."""
    bag = _fill(tmp_path / 'b')
    text = (bag / 'metadata.yaml').read_text()
    assert 'version: 9' in text
    assert STORE.hash_rihs01(JS) in text
    with Reader(bag) as reader:
        goal = next(c for c in reader.connections if c.topic == '/arm/goal')
        assert goal.ext.offered_qos_profiles[0].durability.name == 'TRANSIENT_LOCAL'
        assert goal.ext.offered_qos_profiles[0].depth == 1
        assert 'geometry_msgs/Point point' in goal.msgdef.data


@pytest.mark.parametrize('compression', [None, 'zstd'])
def test_mcap_library_decodes_every_message(tmp_path, compression):
    """Mcap library decodes every message."""
    bag = _fill(tmp_path / 'b', compression=compression)
    with (bag / 'b_0.mcap').open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        decoded = list(reader.iter_decoded_messages())
        summary = reader.get_summary()
    assert len(decoded) == 303
    js = [m for _, ch, _, m in decoded if ch.topic == '/arm/joint_states']
    assert [tuple(m.position) for m in js[:2]] == [(0, 0, 0), (1, -1, 0.5)]
    assert summary.statistics.message_count == 303
    schemas = {s.name: s.encoding for s in summary.schemas.values()}
    assert schemas == {JS: 'ros2msg', PS: 'ros2msg'}


def test_split_by_duration_lists_every_file(tmp_path):
    """Split by duration lists every file."""
    bag = _fill(tmp_path / 'b', split_duration=0.5)     # 300 msgs over 1.495 s
    files = sorted(p.name for p in bag.glob('*.mcap'))
    assert files == ['b_0.mcap', 'b_1.mcap', 'b_2.mcap']
    with Reader(bag) as reader:
        assert reader.message_count == 303
        stamps = [t for _, t, _ in reader.messages()]
    assert stamps == sorted(stamps)


def test_split_by_size(tmp_path):
    """Split by size."""
    bag = _fill(tmp_path / 'b', n=2000, split_size=50_000, flush_interval=None)
    files = list(bag.glob('*.mcap'))
    assert len(files) >= 3
    with Reader(bag) as reader:
        assert reader.message_count == 2020


def test_refuses_existing_path(tmp_path):
    """Refuses existing path."""
    (tmp_path / 'b').mkdir()
    with pytest.raises(BagExistsError, match='exists already'):
        BagWriter(tmp_path / 'b').open()


@pytest.mark.parametrize('kw, match', [
    ({'storage': 'rosbag1'}, 'storage'),
    ({'split_duration': -1.0}, 'split duration'),
    ({'split_size': 0}, 'split size'),
    ({'version': 5}, 'version'),
    ({'storage': 'sqlite3', 'compression': 'zstd'}, 'mcap'),
])
def test_bad_arguments(tmp_path, kw, match):
    """Bad arguments."""
    with pytest.raises(BagError, match=match):
        BagWriter(tmp_path / 'b', **kw)


def test_unknown_type_needs_definition(tmp_path):
    """Unknown type needs definition."""
    with BagWriter(tmp_path / 'b') as bag:
        with pytest.raises(BagError, match='unknown'):
            bag.add_topic('/x', 'my_msgs/msg/Nope')
