# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm reference``: CSV layout, summary, and one-line errors with exit status 2."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from neuroarm_ros.cli.main import main
from neuroarm_ros.model import load_arm
from neuroarm_ros.model.metrics import reach_metrics
from neuroarm_ros.model.reference import simulate

__all__: list[str] = []

ARM = load_arm()


def test_csv_header_values_and_summary(tmp_path, capsys):
    out = tmp_path / 'reach.csv'
    assert main(['reference', '--goal', '0.5', '0.1', '--duration', '0.5', '--out',
                 str(out)]) == 0
    text = capsys.readouterr().out
    assert 'final error' in text and 'curvature index' in text and 'peak speed' in text
    rows = list(csv.reader(out.open()))
    header = rows[0]
    assert header[:7] == ['t', 'q_shoulder', 'q_elbow', 'q_wrist', 'qd_shoulder', 'qd_elbow',
                          'qd_wrist']
    assert header[7:9] == ['hand_x', 'hand_z']
    for prefix in ('v_', 'y_', 'a_', 'F_'):
        assert [h for h in header if h.startswith(prefix)] == [
            prefix + m for m in ARM.muscle_names]
    table = np.array(rows[1:], dtype=float)
    assert table.shape == (101, 1 + 3 + 3 + 2 + 3 + 32)
    traj = simulate(ARM, (0.5, 0.1), 0.5)
    np.testing.assert_allclose(table[:, header.index('hand_x')], traj.hand[:, 0], rtol=1e-8,
                               atol=1e-9)
    np.testing.assert_allclose(table[:, header.index('a_biceps')],
                               traj.a[:, ARM.muscle_names.index('biceps')], rtol=1e-8,
                               atol=1e-12)


def test_json_metrics_equal_model_metrics(capsys):
    assert main(['reference', '--goal', '0.5', '0.1', '--duration', '0.6', '--json']) == 0
    got = json.loads(capsys.readouterr().out)
    traj = simulate(ARM, (0.5, 0.1), 0.6)
    want = reach_metrics(traj.t, traj.hand, np.array([0.5, 0.1]))
    assert got['final_error'] == pytest.approx(want.final_error)
    assert got['curvature'] == pytest.approx(want.curvature)
    assert got['goal'] == [0.5, 0.1]


def test_scenarios_and_start(capsys):
    assert main(['reference', '--scenario', 'downward', '--duration', '0.2', '--json']) == 0
    got = json.loads(capsys.readouterr().out)
    # downward starts where the forward reach ends.
    forward = simulate(ARM, (0.55, 0.0), 3.0)
    np.testing.assert_allclose(got['start'], forward.hand[-1])
    assert main(['reference', '--goal', '0.4', '0.2', '--start', '1.0', '1.0', '0.0',
                 '--duration', '0.1']) == 0


@pytest.mark.parametrize('argv, message', [
    (['--goal', 'nan', '0'], "argument --goal: 'nan' is not finite"),
    (['--goal', '2.0', '0.0'], 'outside the reachable workspace'),
    (['--goal', '0.5', '0', '--duration', '-1'], "argument --duration: '-1' must be > 0"),
    (['--goal', '0.5'], 'argument --goal: expected 2 arguments'),
    ([], 'give --goal X Z or --scenario NAME'),
    (['--scenario', 'sideways'], "unknown scenario 'sideways'"),
    (['--goal', '0.5', '0', '--start', '3', '0', '0'], '--start must lie within'),
    (['--goal', '0.5', '0', '--duration', '1e6'], '--duration must be at most'),
])
def test_bad_arguments_exit_2_with_one_line(argv, message):
    proc = subprocess.run([sys.executable, '-m', 'neuroarm_ros.cli.main', 'reference', *argv],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert 'Traceback' not in proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert message in last


def test_help_on_every_verb():
    proc = subprocess.run([sys.executable, '-m', 'neuroarm_ros.cli.main', 'reference', '--help'],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and '--scenario' in proc.stdout


def test_solvers_agree(capsys):
    got = {}
    for solver in ('compiled', 'numpy'):
        assert main(['reference', '--goal', '0.45', '0.25', '--duration', '1.5', '--json',
                     '--solver', solver]) == 0
        got[solver] = json.loads(capsys.readouterr().out)
    for key, value in got['numpy'].items():
        if isinstance(value, str):
            assert got['compiled'][key] == value, key
        else:
            assert got['compiled'][key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
