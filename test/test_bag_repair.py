# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Crash safety: a writer killed with SIGKILL loses at most the last flush interval."""

from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys
import time

import pytest
from rosbags.rosbag2 import Reader

from neuroarm_ros.bag.errors import BagNotClosedError, BagNotFoundError
from neuroarm_ros.bag.reader import open_bag
from neuroarm_ros.bag.repair import mcap_is_complete, repair_bag
from neuroarm_ros.bag.writer import BagWriter, jazzy_typestore

__all__: list[str] = []

STORE = jazzy_typestore()
ROOT = Path(__file__).resolve().parents[1]

# A writer that stamps message i with its wall time and value i, as fast as 1 kHz.
WRITER = """
import sys, time
from neuroarm_ros.bag.writer import BagWriter, jazzy_typestore
ts = jazzy_typestore()
T = ts.types
bag = BagWriter(sys.argv[1], storage=sys.argv[2]).open()
h = bag.add_topic('/hand', 'geometry_msgs/msg/PointStamped')
print('ready', flush=True)
i = 0
while True:
    now = time.time_ns()
    msg = T['geometry_msgs/msg/PointStamped'](
        header=T['std_msgs/msg/Header'](stamp=T['builtin_interfaces/msg/Time'](
            sec=now // 10**9, nanosec=now % 10**9), frame_id='shoulder'),
        point=T['geometry_msgs/msg/Point'](x=float(i), y=0.0, z=0.0))
    bag.write(h, now, ts.serialize_cdr(msg, 'geometry_msgs/msg/PointStamped'))
    i += 1
    time.sleep(0.001)
"""


def _kill_writer(tmp_path, storage, run_s=1.5):
    bag = tmp_path / 'crash'
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, '-c', WRITER, str(bag), storage],
                            stdout=subprocess.PIPE, env=env)
    try:
        assert proc.stdout.readline().strip() == b'ready'
        time.sleep(run_s)
        t_kill = time.time_ns()
        proc.kill()
    finally:
        proc.wait(timeout=10)
    return bag, t_kill


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_sigkill_loses_at_most_one_second(tmp_path, storage):
    """Sigkill loses at most one second."""
    bag, t_kill = _kill_writer(tmp_path, storage)
    assert not (bag / 'metadata.yaml').exists()
    with pytest.raises(BagNotClosedError, match='neuroarm bag repair'):
        with open_bag(bag):
            pass
    report = repair_bag(bag)
    assert report.metadata_written
    with Reader(bag) as reader:
        msgs = [(t, STORE.deserialize_cdr(d, c.msgtype).point.x)
                for c, t, d in reader.messages()]
    values = [x for _, x in msgs]
    assert values == [float(i) for i in range(len(values))], 'a hole in the recovered data'
    last = max(t for t, _ in msgs)
    assert (t_kill - last) / 1e9 < 1.0
    assert len(values) > 300


def test_partial_chunk_is_dropped(tmp_path):
    """Partial chunk is dropped."""
    bag = tmp_path / 'b'
    ends = []
    with BagWriter(bag, flush_interval=None) as w:
        h = w.add_topic('/c', 'rosgraph_msgs/msg/Clock')
        for i in range(100):
            msg = STORE.types['rosgraph_msgs/msg/Clock'](
                clock=STORE.types['builtin_interfaces/msg/Time'](sec=i, nanosec=0))
            w.write(h, i, STORE.serialize_cdr(msg, 'rosgraph_msgs/msg/Clock'))
            if i % 10 == 9:
                w.flush()                       # ten complete chunks
                ends.append((bag / 'b_0.mcap').stat().st_size)
    mcap = bag / 'b_0.mcap'
    (bag / 'metadata.yaml').unlink()
    # Cut in the middle of the tenth chunk, as a kill during its write would.
    mcap.write_bytes(mcap.read_bytes()[:(ends[8] + ends[9]) // 2])
    assert not mcap_is_complete(mcap)
    report = repair_bag(bag)
    assert report.files[0].repaired and report.files[0].dropped_bytes > 0
    with Reader(bag) as reader:
        secs = [STORE.deserialize_cdr(d, c.msgtype).clock.sec for c, _, d in reader.messages()]
    assert secs == list(range(90))


def test_repair_leaves_a_complete_bag_alone(tmp_path):
    """Repair leaves a complete bag alone."""
    bag = tmp_path / 'b'
    with BagWriter(bag) as w:
        w.add_topic('/c', 'rosgraph_msgs/msg/Clock')
    before = (bag / 'metadata.yaml').read_text()
    report = repair_bag(bag)
    assert not report.changed
    assert (bag / 'metadata.yaml').read_text() == before


@pytest.mark.parametrize('make, match', [
    (lambda p: p / 'missing', 'does not exist'),
    (lambda p: (p / 'e').mkdir() or p / 'e', 'not a bag'),
])
def test_repair_bad_paths(tmp_path, make, match):
    """Repair bad paths."""
    with pytest.raises(BagNotFoundError, match=match):
        repair_bag(make(tmp_path))
