# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Lockstep under chaos mode equals the pipeline, tick for tick, whatever the scheduling.

Chaos (:mod:`neuroarm_ros.nodes.chaos`) sleeps a seeded random 0-3 ms before every message
a node handles or publishes, stalls one event in 200 for up to 150 ms (three times the
plant's ``lockstep_timeout`` here), and takes the plant's start gate and resends at random
moments. The scenario (:mod:`neuroarm_ros.cli.bench_determinism`) pauses mid-reach, resets
the plant while paused, and runs a two-goal sequence; then the motoneuron network is killed
and restarted mid-run (in process its node, as processes its process) and the plant reset
once more. No verdict depends on speed: every wait is for an event, with a generous timeout.
"""

from __future__ import annotations

import numpy as np
import pytest
import rclpy
from rclpy.context import Context

from neuroarm_ros.cli import bench_determinism as bd
from neuroarm_ros.model import load_arm
from neuroarm_ros.nodes import chaos

pytestmark = pytest.mark.slow


@pytest.fixture(scope='module')
def arm():
    return load_arm()


@pytest.fixture(scope='module', params=[11, 12])
def in_process(request, arm):
    """One in-process scenario run under chaos seed ``param``, then the kill and restart."""
    mp = pytest.MonkeyPatch()
    from domain_coordinator import domain_id
    with domain_id() as domain:
        mp.setenv(chaos.ENV, f'{request.param}:3:150')
        context = Context()
        rclpy.init(context=context, domain_id=domain)
        try:
            # the SingleThreadedExecutor: the EventsExecutor may still call into a destroyed
            # node (the kill)
            yield bd.in_process_run(context, arm, after=bd.kill_and_restart, events=False)
        finally:
            context.try_shutdown()
            mp.undo()


def test_in_process_lockstep_under_chaos_equals_the_pipeline_through_pauses_and_a_reset(
        in_process):
    outcome, _ = in_process
    assert outcome.ok, outcome


def test_in_process_network_killed_and_restarted_then_reset_equals_the_pipeline(
        in_process, arm):
    """Before the kill, and after the reset that follows the restart: the pipeline's ticks.

    The reset before the kill comes after the switch: the second goal, in force, applies
    anew from tick 0, and the goal publisher's restarted first goal, stamped ``goal_lead``
    on, waits for its tick, whenever it reaches the posture network (it came before the new
    run's first tick once in a few seeds, and took the old goal's place there).
    """
    _, (killed_at, stamped, switch) = in_process
    ok, error, detail = bd.check_restart(arm, killed_at, stamped, switch)
    assert ok, (error, detail)


def test_processes_lockstep_under_chaos_equal_the_pipeline_through_pauses_and_a_reset(
        ros_domain_id):
    outcome = bd.process_run('21:3:150', domain_id=ros_domain_id)
    assert outcome.ok, outcome


def test_processes_network_process_killed_and_restarted_then_reset_equals_the_pipeline(
        ros_domain_id, arm):
    """The motoneuron network's process gets SIGKILL mid-run and a new one is started."""
    outcome, restarted = bd.process_restart_run('31:3:150', domain_id=ros_domain_id)
    assert outcome.ok, outcome
    assert isinstance(restarted, tuple), restarted
    ok, error, detail = bd.check_restart(arm, *restarted)
    assert ok, (error, detail)


def test_the_bench_runs_on_a_domain_reserved_for_it_unless_given_one():
    from domain_coordinator import domain_id
    with bd.bench_domain(None) as (domain, how):
        assert how == 'reserved' and 1 <= domain <= 100
        with domain_id() as other:       # the bench's is held while it runs
            assert other != domain
    with bd.bench_domain(173) as given:
        assert given == (173, 'given')


def test_segments_split_at_resets_and_a_resend_that_differs_fails():
    q0, q1 = np.zeros(3), np.ones(3)
    runs = bd.segments([(0, q0), (0, q0), (1, q1), (0, q0), (1, q1)])
    assert [sorted(r) for r in runs] == [[0, 1], [0, 1]]
    runs = bd.segments([(0, q0), (1, q1), (1, q0)])
    assert np.isnan(runs[0][1]).all()


def _references(arm, goal: int):
    """The scenario, its ticks, the switch tick, and two pipeline runs.

    Of GOALS[goal] alone, and of the goal sequence (GOALS[1] switched in at tick 130).
    """
    from neuroarm_ros.model.pipeline import simulate_pipeline
    scenario = bd.Scenario()
    switch = 130
    alone = simulate_pipeline(arm, np.array(bd.GOALS[goal]), scenario.duration)
    both = simulate_pipeline(arm, np.array(bd.GOALS[0]), scenario.duration,
                             switches=[(switch, np.array(bd.GOALS[1]))])
    return scenario, int(round(scenario.duration / arm.dt)), switch, alone, both


def test_check_fails_a_run_shifted_by_one_tick(arm):
    """The failure this mode was built to find: a run one tick late from tick 4 on."""
    scenario, steps, switch, first, both = _references(arm, 0)
    before = [(k, first.q[k]) for k in range(40)]
    after = [(k, both.q[k]) for k in range(steps + 1)]
    ok, error, _ = bd.check(arm, before + after, switch, scenario)
    assert ok and error == 0.0
    shifted = [(k, both.q[max(k - 1, 0)]) for k in range(steps + 1)]
    ok, error, _ = bd.check(arm, before + shifted, switch, scenario)
    assert not ok and error > 1e-6


def test_check_restart_fails_a_run_that_starts_late_before_the_kill(arm):
    """The failure the kill-and-restart check was built to find: q4 = q5 before the kill."""
    scenario, steps, switch, second, both = _references(arm, 1)
    cut = [(k, second.q[k]) for k in range(40)]
    again = [(k, both.q[k]) for k in range(steps + 1)]
    ok, error, _ = bd.check_restart(arm, 35, cut + again, switch, scenario)
    assert ok and error == 0.0
    late = [(k, second.q[k if k < 5 else k - 1]) for k in range(40)]
    ok, error, detail = bd.check_restart(arm, 35, late + again, switch, scenario)
    assert not ok and error > 1e-9 and 'tick 5 before the kill' in detail
    ok, _, detail = bd.check_restart(arm, 35, cut + again[:-3], switch, scenario)
    assert not ok and 'after the last reset' in detail


def test_chaos_spec_parses_and_refuses_in_one_line():
    assert chaos.parse('7:5') == chaos.ChaosSpec(7, 5.0, 0.0)
    assert chaos.parse('7:2.5:300') == chaos.ChaosSpec(7, 2.5, 300.0)
    assert str(chaos.parse('7:2.5:300')) == '7:2.5:300'
    for bad in ('', '7', 'x:5', '7:-1', '7:5:6:8', '7:1e9'):
        with pytest.raises(ValueError, match='NEUROARM_CHAOS'):
            chaos.parse(bad)
    assert chaos.from_env('plant', {}) is None


def test_chaos_is_seeded_per_node_and_bounded():
    slept: list[float] = []
    a = chaos.Chaos(chaos.ChaosSpec(3, 4.0, 100.0), 'plant', sleep=slept.append)
    b = chaos.Chaos(chaos.ChaosSpec(3, 4.0, 100.0), 'plant')
    c = chaos.Chaos(chaos.ChaosSpec(3, 4.0, 100.0), 'posture_network')
    draws = [a.delay() for _ in range(2000)]
    assert draws == [b.delay() for _ in range(2000)]
    assert draws != [c.delay() for _ in range(2000)]
    assert all(0.0 <= d <= 0.1 for d in draws)
    assert any(d > 0.004 for d in draws), 'no stall in 2000 events'
    assert sum(d > 0.004 for d in draws) < 40
    a.pause()
    assert len(slept) == 1 and 0.0 <= slept[0] <= 0.1


def test_instrument_wraps_callbacks_and_publish_only_when_on():
    class Sub:
        def __init__(self):
            self.callback = lambda *a: seen.append(a)

    class Pub:
        def publish(self, msg):
            seen.append(('pub', msg))

    class Node:
        subscriptions = [Sub()]
        publishers = [Pub()]

    seen: list = []
    node = Node()
    original = node.subscriptions[0].callback
    assert chaos.instrument(node, None) is None
    assert node.subscriptions[0].callback is original and 'publish' not in vars(
        node.publishers[0])
    slept: list[float] = []
    chaos.instrument(node, chaos.Chaos(chaos.ChaosSpec(1, 2.0, 0.0), 'n', sleep=slept.append))
    node.subscriptions[0].callback('m')
    node.publishers[0].publish('x')
    assert seen == [('m',), ('pub', 'x')] and len(slept) == 2


def test_a_malformed_chaos_variable_refuses_the_node_in_one_line(ros_domain_id):
    import os
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, '-m', 'neuroarm_ros.nodes.plant'],
                          env=dict(os.environ, **{chaos.ENV: '3:lots'}), capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and 'NEUROARM_CHAOS' in lines[0], proc.stderr
