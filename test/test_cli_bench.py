# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench reference``: the JSON it prints (speeds are measured, not asserted)."""

from __future__ import annotations

import json

import pytest

from neuroarm_ros.cli.main import main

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
