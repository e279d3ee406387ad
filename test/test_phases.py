# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""neuroarm_ros.phases: the timestamped phases several processes append to one file."""

from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys
import time

from neuroarm_ros import phases

__all__: list[str] = []

ROOT = Path(__file__).resolve().parents[1]


def test_marks_of_several_processes_read_back_in_time_order(tmp_path, monkeypatch):
    path = tmp_path / 'phases'
    monkeypatch.setenv(phases.ENV, str(path))
    before = time.monotonic()
    phases.mark('run', 'main')
    node = subprocess.Popen(          # a node of the run, marking while this process does
        [sys.executable, '-c', 'from neuroarm_ros import phases\n'
         'for i in range(50): phases.mark("plant", f"step {i}")'],
        env=dict(os.environ, PYTHONPATH=str(ROOT)))
    for i in range(50):
        phases.mark('run', f'wait {i}')
    assert node.wait(timeout=120) == 0
    pid = node.pid
    marks = phases.read(str(path))
    assert len(marks) == 101                        # no line lost or torn
    assert marks[0].who == 'run' and marks[0].phase == 'main' and marks[0].pid == os.getpid()
    assert [m.t for m in marks] == sorted(m.t for m in marks)
    assert before <= marks[0].t <= time.monotonic()     # the one monotonic clock
    plant = [m for m in marks if m.who == 'plant']
    assert [m.phase for m in plant] == [f'step_{i}' for i in range(50)]   # one word
    assert {m.pid for m in plant} == {pid}


def test_without_the_variable_nothing_is_written(tmp_path, monkeypatch):
    monkeypatch.delenv(phases.ENV, raising=False)
    monkeypatch.chdir(tmp_path)
    phases.mark('run', 'main')
    assert list(tmp_path.iterdir()) == []


def test_bad_lines_and_a_missing_file_are_skipped(tmp_path):
    path = tmp_path / 'phases'
    assert phases.read(str(path)) == []
    path.write_text('1.5 10 run main\nnot a mark\n0.5 x run main\n0.25 11 plant first_step\n')
    assert [(m.t, m.who) for m in phases.read(str(path))] == [(0.25, 'plant'), (1.5, 'run')]


def test_an_unwritable_file_costs_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv(phases.ENV, str(tmp_path / 'no' / 'such' / 'dir'))
    phases.mark('run', 'main')          # no exception
