# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench``: the JSON it prints and its mechanics (speeds are measured, not asserted)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from neuroarm_ros.cli.main import main
from neuroarm_ros.nodes.pacing import HOPS

__all__: list[str] = []


@pytest.mark.parametrize('solver', ['compiled', 'numpy'])
def test_bench_reference_json(capsys, solver):
    assert main(['bench', 'reference', '--json', '--duration', '0.1', '--batch', '9',
                 '--repeat', '1', '--solver', solver, '--threads', '1']) == 0
    got = json.loads(capsys.readouterr().out)
    assert got['solver'] == solver
    assert got['batch'] == 9 and got['batch_finite'] == 9
    assert got['duration_s'] == 0.1
    assert got['single_rtf'] == pytest.approx(0.1 / got['single_wall_s'])
    assert got['batch_rtf'] == pytest.approx(9 * 0.1 / got['batch_wall_s'])
    assert got['batch_threads'] == 1
    assert got['delays_s'] == [0.015, 0.005, 0.01]                  # the shipped config
    assert got['single_over_batch_reach'] == pytest.approx(
        got['single_1thread_cpu_s'] / got['batch_1thread_reach_cpu_s'])
    assert got['single_recorded_over_batch_reach'] == pytest.approx(
        got['single_recorded_1thread_cpu_s'] / got['batch_1thread_reach_cpu_s'])


def test_bench_reference_with_delays(capsys):
    assert main(['bench', 'reference', '--json', '--duration', '0.05', '--batch', '3',
                 '--repeat', '1', '--afferent-delay', '0.02', '--efferent-delay',
                 '0']) == 0
    got = json.loads(capsys.readouterr().out)
    # The internal delay not given: the shipped config's 5 ms.
    assert got['delays_s'] == pytest.approx([0.02, 0.005, 0.0])
    assert got['batch_finite'] == 3
    assert main(['bench', 'reference', '--batch', '1', '--internal-delay', '0.0123']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'internal delay must be a multiple of dt' in err[0]


def test_bench_reference_table(capsys):
    assert main(['bench', 'reference', '--duration', '0.05', '--batch', '2', '--repeat',
                 '1']) == 0
    out = capsys.readouterr().out
    assert out.startswith('solver: compiled') and 'x real time in aggregate (2 finite)' in out


@pytest.mark.parametrize('bad', [['--batch', '0'], ['--duration', '-1'], ['--solver', 'x'],
                                 ['--threads', 'two'], ['--afferent-delay', '-0.005']])
def test_bench_reference_bad_arguments_exit_2(capsys, bad):
    with pytest.raises(SystemExit) as exc:
        main(['bench', 'reference', *bad])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith('neuroarm bench reference: error:')


def test_compiled_solver_without_numba_is_one_line(capsys, monkeypatch):
    from neuroarm_ros.model import compiled
    monkeypatch.setattr(compiled, 'AVAILABLE', False)
    assert main(['bench', 'reference', '--solver', 'compiled', '--batch', '1']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'needs numba' in err[0]
    assert main(['reference', '--goal', '0.5', '0.1', '--solver', 'compiled']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('neuroarm reference: error:')


def _children() -> set[int]:
    """The processes whose parent is this one (zombies too: a child not reaped is left)."""
    me = str(os.getpid())
    pids = set()
    for stat in Path('/proc').glob('[0-9]*/stat'):
        try:
            fields = stat.read_text().rsplit(')', 1)[1].split()
        except OSError:
            continue
        if fields[1] == me:
            pids.add(int(stat.parent.name))
    return pids


def test_bench_graph_two_arms_recorded_under_load(capfd, ros_domain_id):
    # capfd: the EventsExecutor enables faulthandler, which needs a real stderr
    from neuroarm_ros.cli.run_plan import NODES, RECORDER
    before = _children()
    assert main(['bench', 'graph', '--json', '--arms', '2', '--load', '--record',
                 '--seconds', '2', '--no-lockstep']) == 0
    got = json.loads(capfd.readouterr().out)
    assert [arm['namespace'] for arm in got['arms']] == ['/arm1', '/arm2']
    for arm in got['arms']:     # each measured from its own plant's diagnostics
        assert set(arm['cpu_percent']) == {*NODES, RECORDER}
        assert arm['cpu_percent_nodes'] == pytest.approx(
            sum(arm['cpu_percent'][n] for n in NODES))
        assert arm['cpu_percent_arm'] == pytest.approx(sum(arm['cpu_percent'].values()))
        assert set(arm['missed_deadlines_per_hop']) == set(HOPS)
        assert arm['bag_bytes'] > 0
        assert set(arm['meets_targets']) == {'rate_hz', 'jitter_p99_ms', 'latency_p99_ms',
                                             'latency_posture_p99_ms', 'missed_deadlines',
                                             'cpu_percent_arm'}
    totals = got['totals']
    assert totals['arms'] == 2
    assert totals['missed_deadlines'] == sum(a['missed_deadlines'] for a in got['arms'])
    assert totals['cpu_percent'] == pytest.approx(sum(a['cpu_percent_arm'] for a in got['arms']))
    assert 'rate_hz' not in got and 'lockstep_rtf' not in got
    load = got['load']
    cpu = min(os.sched_getaffinity(0))
    assert load['on'] and load['cpu'] == cpu and load['affinity'] == [cpu]
    assert load['niceness'] == os.getpriority(os.PRIO_PROCESS, 0)
    assert not Path(f'/proc/{load["pid"]}').exists()
    assert _children() == before                    # no node, recorder or load left


@pytest.mark.parametrize('error, status', [(KeyboardInterrupt, 130), (RuntimeError('x'), 1)])
def test_bench_graph_load_stopped_on_error(capsys, monkeypatch, error, status):
    from neuroarm_ros.cli.bench_graph import runner
    seen = {}

    def fail(*args, **kwargs):
        seen['pids'] = _children()
        raise error
    monkeypatch.setattr(runner, 'realtime', fail)
    before = _children()
    assert main(['bench', 'graph', '--json', '--load', '--seconds', '1', '--no-lockstep']) \
        == status
    loads = seen['pids'] - before
    assert len(loads) == 1                          # the load ran during the measurement
    assert _children() == before
    assert not Path(f'/proc/{loads.pop()}').exists()


@pytest.mark.parametrize('bad, message', [
    (['--load', '--load-cpu', '4096'], '--load-cpu 4096: this process runs on CPUs'),
    (['--across-hosts', '--arms', '2'], '--across-hosts measures one arm without --load')])
def test_bench_graph_refused_combinations_exit_2(capsys, bad, message):
    assert main(['bench', 'graph', *bad]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


def test_bench_startup_phases_of_a_run_from_the_zygote(capfd, ros_domain_id):
    """``bench startup --phases``: every phase of start and stop, in the order they happen.

    The nodes are forked by the run's zygote once it has preloaded, each reaches its first
    spin and exits after its flush; the recorder drains and closes the bag before the run
    reads it. Only the order is asserted, never a time.
    """
    from neuroarm_ros.cli.run_plan import NODES, RECORDER
    before = _children()
    assert main(['bench', 'startup', '--json', '--runs', '1', '--cases', 'lockstep,recorded',
                 '--duration', '0.5', '--record-duration', '0.5', '--phases']) == 0
    got = json.loads(capfd.readouterr().out)
    for case in ('lockstep', 'recorded'):
        ph = got[case]['phases']
        assert list(ph.values()) == sorted(ph.values())
        order = ['run main', 'run planned', 'zygote preloaded', 'run forked',
                 'plant constructed', 'plant gate_subscribers', 'plant gate_open',
                 'plant first_step', 'plant last_tick', 'run stopping', 'run stopped',
                 'run exit', 'bench exited']
        assert [ph[key] for key in order] == sorted(ph[key] for key in order), (case, ph)
        nodes = [*NODES, *([RECORDER] if case == 'recorded' else [])]
        for name in nodes:
            assert ph['zygote preloaded'] <= ph[f'{name} main'] < ph[f'{name} constructed']
            assert ph['run stopping'] <= ph[f'{name} stopping'] < ph[f'{name} exit'] \
                <= ph['run stopped'], (case, name, ph)
        if case == 'recorded':
            assert (ph['bag_recorder drained'] < ph['bag_recorder closed']
                    < ph['run summary']), ph
        else:
            assert f'{RECORDER} main' not in ph
    assert _children() == before                    # no zygote, node or recorder left
