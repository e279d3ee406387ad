# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The verdict of ``neuroarm run`` from the plant's diagnostic values (parsed)."""

from __future__ import annotations

import pytest

from neuroarm_ros.cli.plant_status import parse_plant_status
from neuroarm_ros.cli.verdict import EXIT_STATUS_HELP, EXIT_VERDICT, verdict


def _values(ticks=2000, posture=0, motoneuron=0, breaches=0, **extra):
    values = {'tick': str(ticks), 'mode': 'realtime', 'missed_deadlines': str(
        posture + motoneuron), 'missed_posture_network': str(posture),
        'missed_motoneuron_network': str(motoneuron), 'stale_events': '1',
        'hand_error_m': '0.0073', 'joint_range_breaches': str(breaches),
        'joint_range_worst_rad': '0.5', 'joint_range_worst_joint': 'shoulder',
        'run_real_time_factor': '0.97'}
    values.update(extra)
    return values


def _status(**kwargs):
    return parse_plant_status(_values(**kwargs))


@pytest.mark.parametrize('posture, motoneuron, ok', [
    (0, 0, True), (1, 1, True),            # 2 of 2000 = 0.1 %: at the limit
    (2, 1, False),                          # 3 of 2000 > 0.1 %
])
def test_missed_deadlines_above_a_thousandth_of_the_ticks_fail(posture, motoneuron, ok):
    result = verdict(_status(posture=posture, motoneuron=motoneuron), 'bags/run')
    assert result.ok is ok
    text = '\n'.join(result.lines)
    assert 'bag: bags/run' in text and 'stale events 1' in text and '7.3 mm' in text
    assert f'posture_network {posture}, motoneuron_network {motoneuron}' in text
    assert ('FAILED' in text) is not ok


def test_a_joint_range_breach_fails_and_names_the_joint():
    result = verdict(_status(breaches=12))
    assert not result.ok
    assert any('FAILED: the arm left its joint ranges in 12 ticks' in ln for ln in result.lines)
    assert any('shoulder 28.6 deg' in line for line in result.lines)


def test_exit_status_table_names_the_verdict_status():
    assert f'  {EXIT_VERDICT}   the verdict failed' in EXIT_STATUS_HELP
    assert EXIT_VERDICT not in (0, 1, 2)


def test_docs_timing_lists_every_exit_status():
    from pathlib import Path

    from neuroarm_ros.cli.verdict import EXIT_CODES
    text = (Path(__file__).resolve().parents[1] / 'docs' / 'TIMING.md').read_text()
    rows = [line for line in text.splitlines() if line.startswith('| ')]
    for code, _ in EXIT_CODES:
        assert any(line.startswith(f'| {code} |') or line.startswith(f'| {code}, ')
                   for line in rows), code


def test_run_prints_the_verdict_and_a_failed_one_exits_3():
    import io

    from neuroarm_ros.cli.reporter import Reporter

    out = io.StringIO()
    reporter = Reporter(out)
    assert reporter.report_verdict(_status(posture=5), 'bags/x', 0) == EXIT_VERDICT
    assert reporter.report_verdict(_status(posture=5), 'bags/x', 130) == 130
    assert reporter.report_verdict(_status(), None, 0) == 0
    text = out.getvalue()
    assert text.count('neuroarm run: bag: bags/x') == 2 and 'bag: none' in text
    assert text.count('neuroarm run: FAILED: 5 missed deadlines in 2000 ticks') == 2


def test_run_without_plant_diagnostics_has_no_verdict():
    import io

    from neuroarm_ros.cli.reporter import Reporter

    out = io.StringIO()
    assert Reporter(out).report_verdict(None, 'bags/x', 130) == 130
    assert out.getvalue() == 'neuroarm run: no diagnostics from the plant: no verdict\n'
