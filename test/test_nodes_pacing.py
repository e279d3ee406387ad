# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The plant's pacers, driven with synthetic wall times (no ROS)."""

from __future__ import annotations

import pytest

from neuroarm_ros.nodes.pacing import Action, HOPS, LockstepPacer, RealtimePacer

MS = 1_000_000
PERIOD = 5 * MS


def _realtime(timeout_ms=50, resend_ms=100):
    pacer = RealtimePacer(PERIOD, timeout_ms * MS, resend_ms * MS)
    pacer.restart(0)
    pacer.rephase(0)            # tick 0 published at t = 0, deadline at 5 ms
    return pacer


def test_realtime_command_before_its_deadline_steps_at_the_deadline_without_a_miss():
    pacer = _realtime()
    assert pacer.on_command(3 * MS, HOPS[1]) is Action.WAIT
    assert pacer.on_timer(5 * MS, True, HOPS[1]) is Action.STEP
    assert pacer.missed_deadlines == 0 and not pacer.stale


@pytest.mark.parametrize('timer_first', [True, False])
def test_realtime_late_command_is_one_miss_and_a_late_step_whatever_runs_first(timer_first):
    pacer = _realtime()
    if timer_first:
        assert pacer.on_timer(5 * MS, False, HOPS[1]) is Action.WAIT
        assert pacer.on_timer(10 * MS, False, HOPS[1]) is Action.WAIT     # still one miss
    assert pacer.on_command(12 * MS, HOPS[1]) is Action.STEP_LATE
    assert pacer.missed == {HOPS[0]: 0, HOPS[1]: 1, HOPS[2]: 0}
    pacer.stepped(12 * MS, PERIOD, stale=False)
    pacer.rephase(12 * MS)                  # the plant re-phases its timer: deadline 17 ms
    assert pacer.on_command(16 * MS, HOPS[0]) is Action.WAIT
    assert pacer.on_timer(17 * MS, True, HOPS[0]) is Action.STEP
    assert pacer.missed_deadlines == 1


def test_realtime_no_command_within_the_timeout_is_an_outage_then_they_return():
    pacer = _realtime(timeout_ms=50)
    assert pacer.on_timer(5 * MS, False, HOPS[0]) is Action.WAIT
    assert pacer.on_timer(50 * MS, False, HOPS[0]) is Action.WAIT
    assert pacer.on_timer(55 * MS, False, HOPS[0]) is Action.STEP_STALE
    assert pacer.stale and pacer.stale_events == 1 and pacer.missed_deadlines == 1
    pacer.published(55 * MS)
    assert pacer.on_timer(60 * MS, False, HOPS[0]) is Action.STEP_STALE   # no new miss
    assert pacer.missed_deadlines == 1 and pacer.stale_events == 1
    assert pacer.commands_back(61 * MS)          # a command of an earlier tick
    assert not pacer.stale


def test_lockstep_steps_on_arrival_resends_and_goes_stale_only_after_commands():
    pacer = LockstepPacer(PERIOD, 1000 * MS, 100 * MS)
    pacer.restart(0)
    assert pacer.on_timer(99 * MS, False, HOPS[0]) is Action.WAIT
    assert pacer.on_timer(101 * MS, False, HOPS[0]) is Action.RESEND
    pacer.published(101 * MS, resend=True)
    assert pacer.on_timer(5000 * MS, False, HOPS[0]) is Action.RESEND     # no command yet
    assert pacer.on_command(5001 * MS) is Action.STEP
    pacer.stepped(5001 * MS, PERIOD, stale=False)
    pacer.published(5001 * MS)
    assert pacer.on_timer(6002 * MS, False, HOPS[0]) is Action.STEP_STALE
    assert pacer.missed_deadlines == 0 and pacer.stale_events == 1


def test_real_time_factor_is_simulation_over_wall_time_since_the_first_step():
    pacer = _realtime()
    pacer.stepped(10 * MS, PERIOD, stale=False)
    assert pacer.real_time_factor(30 * MS, 3 * PERIOD) == pytest.approx(0.5)


def test_realtime_step_more_than_a_period_late_counts_against_the_plant():
    """The command was here in time, but the plant's timer fired late: the plant's miss."""
    pacer = _realtime()
    assert pacer.on_command(1 * MS, HOPS[2]) is Action.WAIT
    assert pacer.on_timer(9 * MS, True, HOPS[2]) is Action.STEP        # 4 ms late: jitter
    assert pacer.missed_deadlines == 0
    assert pacer.on_timer(20 * MS, True, HOPS[2]) is Action.STEP       # 6 ms late
    assert pacer.missed == {HOPS[0]: 0, HOPS[1]: 0, HOPS[2]: 1}
