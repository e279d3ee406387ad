# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm run``'s summary agrees with ``neuroarm analyze`` of the bag it recorded.

Each run is made once (module-scoped) and shared by the tests that read it. The summary's
lines of ticks, final error and joint-range breaches come from the bag the run recorded, so
they are the lines ``neuroarm analyze`` prints for it, to the character.
"""

from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest

from neuroarm_ros import network

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.slow

GOAL = ('0.45', '0.2')


@pytest.fixture(scope='module')
def env():
    """The environment of the runs: a domain of the module's own, localhost network."""
    from domain_coordinator import domain_id
    with domain_id() as value:
        out = network.environment().applied_to(os.environ)
        out['ROS_DOMAIN_ID'] = str(value)
        out['PYTHONPATH'] = str(ROOT) + os.pathsep + out.get('PYTHONPATH', '')
        yield out


def _run(env, *args, timeout=240):
    proc = subprocess.run([sys.executable, '-m', 'neuroarm_ros.cli.main', 'run', *args],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout, proc.stderr


def _analyze(env, bag):
    proc = subprocess.run([sys.executable, '-m', 'neuroarm_ros.cli.main', 'analyze', bag],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    return [ln.strip() for ln in lines[lines.index('summary (as neuroarm run reports it):') + 1:]
            if ln.startswith('  ')]


def _summary(out: str) -> list[str]:
    """The run's summary lines (after its timing line, before the bag's path)."""
    lines = [ln[len('neuroarm run: '):] for ln in out.splitlines()
             if ln.startswith('neuroarm run: ')]
    start = next(i for i, ln in enumerate(lines) if 'timing: ' in ln) + 1
    return [ln for ln in lines[start:] if not ln.startswith('bag ')]


def _ticks_line(lines):
    return [ln for ln in lines if ' ticks (' in ln and 'final hand error' in ln]


RUNS = {
    'goal': ('--mode', 'lockstep', '--goal', *GOAL),
    'goal_duration': ('--mode', 'lockstep', '--goal', *GOAL, '--duration', '3'),
    'goals': ('--mode', 'lockstep', '--goals', 'GOALS'),
    'realtime': ('--goal', *GOAL, '--duration', '2.5'),
    'in_process': ('--mode', 'lockstep', '--in-process', '--goal', *GOAL),
}


@pytest.fixture(scope='module')
def runs(env, tmp_path_factory):
    """Each run of RUNS once: (status, stdout, stderr, bag)."""
    tmp = tmp_path_factory.mktemp('runs')
    goals = tmp / 'goals.yaml'
    goals.write_text('goals:\n  - [0.45, 0.2]\n  - [0.55, 0.0]\n')
    out = {}
    for name, args in RUNS.items():
        bag = str(tmp / name)
        args = [str(goals) if a == 'GOALS' else a for a in args]
        out[name] = (*_run(env, *args, '--bag', bag), bag)
    return out


@pytest.mark.parametrize('name', list(RUNS))
def test_the_summary_is_the_analysis_of_the_bag(runs, env, name):
    """Ticks, final error, breaches: the run's line is analyze's line for its bag."""
    status, out, err, bag = runs[name]
    assert status == 0, out + err
    summary = _summary(out)
    analysis = _analyze(env, bag)
    assert _ticks_line(summary) == _ticks_line(analysis) != []
    ticks = int(_ticks_line(summary)[0].split()[0])
    assert ticks > 300, out + err               # it saw the run's samples, not none
    assert 'FAILED' not in out
    # every reach of the bag is one the run reported as reached
    reached = [ln for ln in analysis if ln.startswith('reach ') and ': reached after' in ln]
    assert len(reached) == (2 if name == 'goals' else 1)
    for line in reached:                        # the run reported the same reach as reached
        assert line.split(': reached after')[0] + ': reached after' in out, out + err


def test_with_a_duration_the_run_lasts_it(runs):
    """``--duration 3``: 600 ticks, in the summary and in the bag."""
    _, out, _, _ = runs['goal_duration']
    assert _ticks_line(_summary(out))[0].startswith('600 ticks (3.00 s of simulation time)')


def test_realtime_reports_its_timing_and_does_not_fail_on_it(runs):
    """The timing line is always there: the real-time factor and the missed deadlines."""
    _, out, _, _ = runs['realtime']
    timing = [ln for ln in out.splitlines() if 'realtime timing: real-time factor' in ln]
    assert len(timing) == 1 and 'missed deadlines' in timing[0], out


def test_ctrl_c_mid_reach_is_an_interrupted_reach_not_a_failure(env, tmp_path):
    """SIGINT while the second goal is being reached: 130, 'interrupted', no FAILED."""
    goals = tmp_path / 'goals.yaml'
    goals.write_text('goals:\n  - [0.45, 0.2]\n  - [0.55, -0.1]\n')
    bag = str(tmp_path / 'bag')
    proc = subprocess.Popen([sys.executable, '-m', 'neuroarm_ros.cli.main', 'run', '--goals',
                             str(goals), '--bag', bag], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = []
    deadline = time.monotonic() + 180
    try:
        for line in proc.stdout:
            lines.append(line)
            if line.startswith('reach 1 ') or time.monotonic() > deadline:
                break
        # realtime: within 1 s the second goal is set (0.2 s on) and not yet reached (a reach
        # takes over 1 s, and simulation time cannot run ahead of the clock)
        time.sleep(1.0)
        proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    out = ''.join(lines) + rest
    assert proc.returncode == 130, out
    assert 'reach 1 (0.450, 0.200) m: reached after' in out
    assert 'reach 2 (0.550, -0.100) m: interrupted (run stopped) after' in out
    assert 'FAILED' not in out
    analysis = _analyze(env, bag)
    assert _ticks_line(_summary(out)) == _ticks_line(analysis)
    assert any(ln.startswith('reach 2 (0.550, -0.100) m: still open when the recording ended')
               for ln in analysis)
