# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The committed example bag: the analysis equals the model's metrics on its arrays.

The arrays are read with a second implementation (the ``mcap`` library and
``mcap_ros2``'s decoder), not with the rosbags code the analysis uses.
"""

from __future__ import annotations

from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import numpy as np
import pytest

from neuroarm_ros.bag.analysis import analyze_run, load_run
from neuroarm_ros.model.metrics import reach_metrics

__all__: list[str] = []

EXAMPLE = Path(__file__).resolve().parents[1] / 'bags' / 'example'
pytestmark = pytest.mark.skipif(not EXAMPLE.is_dir(), reason='no bags/example committed')


def _decode_all():
    topics: dict[str, list] = {}
    for file in sorted(EXAMPLE.glob('*.mcap')):
        with file.open('rb') as f:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            for _, channel, message, msg in reader.iter_decoded_messages():
                topics.setdefault(channel.topic, []).append((message.log_time, msg))
    return topics


def test_second_reader_decodes_every_message():
    """The mcap library decodes as many messages as metadata.yaml counts."""
    from rosbags.rosbag2 import Reader
    topics = _decode_all()
    with Reader(EXAMPLE) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert {t: len(v) for t, v in topics.items()} == counts


def test_example_metrics_equal_model_metrics():
    """Each reach's numbers equal reach_metrics on the hand samples between goals."""
    topics = _decode_all()
    ns = next(t[:-len('/hand')] for t in topics if t.endswith('/hand'))

    def stamp(m):
        return m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
    # A tick published twice (same stamp) counts once: the last copy received.
    by_stamp = {stamp(m): (m.point.x, m.point.z)
                for _, m in sorted(topics[f'{ns}/hand'], key=lambda x: x[0])}
    hand = sorted((k, *v) for k, v in by_stamp.items())
    goals = [(stamp(m), m.point.x, m.point.z) for _, m in sorted(
        topics[f'{ns}/goal'], key=lambda x: x[0])]
    t = np.array([h[0] for h in hand])
    xy = np.array([h[1:] for h in hand])
    result = analyze_run(load_run(EXAMPLE))
    assert len(result['reaches']) == len(goals) >= 1
    for i, (t0, gx, gz) in enumerate(goals):
        t1 = goals[i + 1][0] if i + 1 < len(goals) else np.inf
        sel = (t >= t0 - 1e-9) & ((t < t1 - 1e-9) if i + 1 < len(goals) else True)
        m = reach_metrics(t[sel] - t0, xy[sel], np.array([gx, gz]))
        rec = result['reaches'][i]
        for key in ('final_error', 'movement_time', 'peak_speed', 'peak_time_rel',
                    'curvature', 'min_jerk_deviation', 'speed_peaks'):
            assert rec[key] == pytest.approx(getattr(m, key), rel=1e-9, abs=1e-12), key
