# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""What a new user meets first: --version, one-line errors, and goals that are really taken."""

from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest

from neuroarm_ros.cli.main import main
from neuroarm_ros.cli.run_plan import check_params_file, UsageError

ROOT = Path(__file__).resolve().parents[1]


def _cli(*args: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env['PYTHONPATH'] = str(ROOT) + os.pathsep + env.get('PYTHONPATH', '')
    return subprocess.run([sys.executable, '-m', 'neuroarm_ros.cli.main', *args], cwd=ROOT,
                          env=env, capture_output=True, text=True, timeout=timeout)


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(['--version'])
    assert info.value.code == 0
    assert capsys.readouterr().out.startswith('neuroarm 0.')


@pytest.mark.parametrize('argv', [
    ['bogus'],
    ['reference', '--goal', 'nan', '0.1'],
    ['reference', '--duration', 'x'],
    ['analyze'],
    ['inspect', 'echo'],
    ['inspect', 'goal', '0.1'],
    ['bag', 'nothing'],
    ['bench', 'graph', '--seconds', '-1'],
    ['view', '--port', '70000'],
    ['run', '--mode', 'fast'],
])
def test_every_verb_reports_a_bad_argument_in_one_line(capsys, argv):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'error:' in err[0] and 'usage:' not in err[0], err


def test_run_refuses_a_malformed_params_file_before_starting(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('plant:\n  ros__parameters:\n    duration: [1,\n')
    assert main(['run', '--params', str(bad), '--no-record']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'not valid YAML' in err[0], err
    bad.write_text('plant:\n  duration: 1.0\n')
    with pytest.raises(UsageError, match="section 'plant' needs a ros__parameters"):
        check_params_file(str(bad))
    check_params_file(str(ROOT / 'config' / 'nodes.yaml'))    # the shipped one passes


def test_run_refuses_an_existing_bag_path_at_once(capsys):
    assert main(['run', '--bag', str(ROOT / 'bags' / 'example')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'exists already; a bag is never overwritten' in err[0], err


def test_reference_out_says_what_it_wrote_and_goal_with_scenario_is_refused(tmp_path, capsys):
    out = tmp_path / 'reach.csv'
    assert main(['reference', '--goal', '0.5', '0.2', '--duration', '0.1',
                 '--out', str(out)]) == 0
    err = capsys.readouterr().err
    assert f'wrote {out}: 21 rows of 44 columns' in err
    assert len(out.read_text().splitlines()) == 22
    assert main(['reference', '--goal', '0.5', '0.2', '--scenario', 'forward']) == 2
    assert '--goal cannot be combined with --scenario' in capsys.readouterr().err


def test_inspect_goal_refused_names_the_cause_and_exits_1(ros_domain_id):
    result = _cli('inspect', 'goal', '0.1', '0.0')
    assert result.returncode == 1
    err = result.stderr.strip().splitlines()
    assert len(err) == 1 and 'goal refused, not sent' in err[0], result.stderr
    assert 'no posture with every joint in its range' in err[0]
    beyond = _cli('inspect', 'goal', '0.9', '0.3')
    assert beyond.returncode == 1 and 'beyond the reach of the arm' in beyond.stderr


def test_inspect_without_a_graph_points_at_the_domain(ros_domain_id):
    goal = _cli('inspect', 'goal', '0.45', '0.2', '--timeout', '1.5')
    assert goal.returncode == 1
    assert f'ROS_DOMAIN_ID={ros_domain_id}' in goal.stderr and 'no subscriber' in goal.stderr
    topics = _cli('inspect', 'topics', '--spin-time', '0.5')
    assert topics.returncode == 0
    assert f'(no topics; looked on ROS_DOMAIN_ID={ros_domain_id}' in topics.stderr


@pytest.mark.slow
def test_inspect_goal_waits_for_the_posture_network(ros):
    from neuroarm_ros.model import load_arm
    from neuroarm_ros.nodes.posture_network import PostureNetwork
    posture = ros.add(PostureNetwork(load_arm(), context=ros.context))
    ros.start()
    result = _cli('inspect', 'goal', '0.45', '0.2', '--timeout', '20')
    assert result.returncode == 0, result.stderr
    assert 'goal taken by 1 subscriber' in result.stdout
    assert ros.wait_for(lambda: posture.accepted_goals == 1, 5.0)
    assert ros.wait_for(lambda: posture._next_goal is not None or posture.goal is not None)
    goal = posture._next_goal if posture._next_goal is not None else posture.goal
    np.testing.assert_allclose(goal, [0.45, 0.2])
