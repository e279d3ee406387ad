# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The bag_recorder's parameter table and its main: nodes.yaml defaults, refusals, the stop."""

from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rosbags.rosbag2 import Reader

from neuroarm_ros import phases
from neuroarm_ros.bag.writer import DEFAULT_FLUSH_INTERVAL
from neuroarm_ros.interface import RECORDER
from neuroarm_ros.nodes.bag_recorder import BagRecorder, GRAPH_TOPICS
from neuroarm_ros.nodes.common import COMMON_PARAMS, StartupError
from neuroarm_ros.nodes.params import node_defaults

__all__: list[str] = []

ROOT = Path(__file__).resolve().parents[1]
#: s any wait on the recorder process may take: a bound for a stalled machine, never a pace.
STALL_S = 120.0


def _recorder(context, bag: Path, **values) -> BagRecorder:
    overrides = [Parameter('bag', value=str(bag))]
    overrides += [Parameter(name, value=value) for name, value in values.items()]
    return BagRecorder(context=context, namespace='/arm', parameter_overrides=overrides)


def test_declares_the_nodes_yaml_defaults_read_only(ros_context, tmp_path):
    node = _recorder(ros_context, tmp_path / 'b')
    try:
        defaults = node_defaults(RECORDER)
        for spec in BagRecorder.PARAMS:
            value = node.get_parameter(spec.name).value
            if spec.type == 'string_array':
                value = [] if value is None else list(value)
            expected = str(tmp_path / 'b') if spec.name == 'bag' else defaults[spec.name]
            assert value == expected, spec.name
            assert node.p[spec.name] == expected, spec.name
            desc = node.describe_parameter(spec.name)
            assert desc.description and desc.read_only, spec.name
        assert defaults['flush_interval'] == DEFAULT_FLUSH_INTERVAL     # the writer's default
        assert node.writer.flush_interval == DEFAULT_FLUSH_INTERVAL
        # topics [] = the graph's topic table
        assert set(node._subs) == {f'/arm/{name}' for name in GRAPH_TOPICS}
    finally:
        node.close()
        node.destroy_node()


def test_accepts_the_parameters_every_node_is_given(ros_context, tmp_path):
    """What ``neuroarm run`` gives every node (``mode``), and a ``/**`` section: accepted."""
    common = {'mode': 'lockstep', 'body_config': '', 'network_config': '',
              'realtime_priority': 0}
    assert set(common) == {spec.name for spec in COMMON_PARAMS}
    node = _recorder(ros_context, tmp_path / 'b', **common)
    try:
        assert not set(common) & set(node.p)     # accepted, not declared
        assert not any(node.has_parameter(name) for name in common)
    finally:
        node.close()
        node.destroy_node()


@pytest.mark.parametrize('name, value, match', [
    ('storage', 'rosbag1', "storage 'rosbag1' unknown; expected mcap or sqlite3"),
    ('storage', 3, 'storage'),
    ('depth', 0, 'depth out of range'),
    ('flush_interval', 5.0, 'flush_interval out of range'),
    ('split_size', -1, 'split_size out of range'),
    ('split_duration', -1.0, 'split_duration out of range'),
    ('discovery_period', 0.0, 'discovery_period out of range'),
    ('regex', '(', "regex '\\(' is invalid"),
    ('executor', 'multi', 'executor must be one of events, single'),
    ('topics', 'hand', 'topics must be a list'),
    ('topics', [1, 2], 'topics must be strings'),
    ('all_topics', 'yes', 'all_topics'),
    ('no_such_param', 1, "unknown parameter 'no_such_param'; bag_recorder has: all_topics, "
     'bag, compression, depth'),
])
def test_a_refused_value_is_one_line_and_opens_no_bag(ros_context, tmp_path, name, value,
                                                      match):
    with pytest.raises(StartupError, match=match) as info:
        _recorder(ros_context, tmp_path / 'b', **{name: value})
    assert '\n' not in str(info.value)
    assert str(info.value).startswith(f'{RECORDER}: ')
    assert not (tmp_path / 'b').exists()


def test_a_bag_that_cannot_be_written_is_one_line(ros_context, tmp_path):
    (tmp_path / 'b').mkdir()
    with pytest.raises(StartupError, match='exists already') as info:
        _recorder(ros_context, tmp_path / 'b')
    assert '\n' not in str(info.value)
    with pytest.raises(StartupError, match='zstd compression needs the mcap storage'):
        _recorder(ros_context, tmp_path / 'c', storage='sqlite3', compression='zstd')


def test_on_stop_drains_closes_the_bag_and_ends_the_spin(ros_context, tmp_path, monkeypatch):
    """run_node's hook: the phases drained and closed, the bag readable, the executor shut."""
    marks = tmp_path / 'phases'
    monkeypatch.setenv(phases.ENV, str(marks))
    node = _recorder(ros_context, tmp_path / 'b')
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    try:
        node.on_stop(executor)
        assert not node.writer.is_open and (tmp_path / 'b' / 'metadata.yaml').exists()
        with Reader(tmp_path / 'b') as reader:
            assert reader.message_count == 0
        assert [m.phase for m in phases.read(str(marks))] == ['drained', 'closed']
        assert not executor.get_nodes()          # shut down: it holds no node any more
    finally:
        node.destroy_node()


def _marks_of(path: Path, pid: int) -> list[str]:
    return [m.phase for m in phases.read(str(path)) if m.pid == pid and m.who == RECORDER]


@pytest.mark.parametrize('stop', [signal.SIGINT, signal.SIGTERM])
def test_main_runs_through_run_node_and_stops_in_its_phases(tmp_path, ros_domain_id, stop):
    """The process: every phase in order, the bag closed, exit 0, no traceback."""
    marks = tmp_path / 'phases'
    env = dict(os.environ, PYTHONPATH=str(ROOT), **{phases.ENV: str(marks)})
    proc = subprocess.Popen(
        [sys.executable, '-m', 'neuroarm_ros.nodes.bag_recorder', '--ros-args',
         '-p', f'bag:={tmp_path / "b"}', '-p', 'mode:=lockstep'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + STALL_S
        while 'constructed' not in _marks_of(marks, proc.pid):
            assert time.monotonic() < deadline and proc.poll() is None, 'never constructed'
            time.sleep(0.05)
        proc.send_signal(stop)
        log, _ = proc.communicate(timeout=STALL_S)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0 and 'Traceback' not in log, log
    assert _marks_of(marks, proc.pid) == [
        'main', 'rclpy_init', 'constructed', 'stopping', 'drained', 'closed', 'exit']
    assert (tmp_path / 'b' / 'metadata.yaml').exists()
