# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench determinism``: lockstep under chaos, run after run, against the pipeline.

Each run is one lockstep graph under chaos mode (:mod:`neuroarm_ros.nodes.chaos`, its own
seed) driven through one scenario: a goal sequence of two goals, a pause mid-reach, a pause
during which the plant is reset, and the whole sequence again after the reset. Every
``joint_states`` tick a probe saw (resends included) must equal
:func:`~neuroarm_ros.model.pipeline.simulate_pipeline` to 1e-9: the ticks before the reset
with the first goal, those after it with the second goal switched in at the tick of its
stamp. The bench counts the runs that differed (goal: none). A run as processes is
``neuroarm run``; ``--in-process`` composes the graph in this process, one executor.

``--restart`` goes on after the passes: a reset, the motoneuron network killed 30 ticks into
the run and a new one started, another reset; the ticks before the kill and the whole pass
after the last reset must be the pipeline's too (:func:`check_restart`). In process
(:func:`kill_and_restart`) the node is destroyed and a new one added to the executor. As
processes (:func:`process_restart_run`) the graph is ``neuroarm run``'s plan started by this
process (:class:`NodeProcesses`: the same command lines and environment, each node a new
interpreter in a session of its own, as ``neuroarm run`` with ``NEUROARM_FORK=0``), so
that one node can be killed without ending the run: the motoneuron network's process gets
SIGKILL, the plant is paused at once (a new interpreter takes a second or more to start, in
which a stale plant would step on to the end of its pass), a new process is started with
the same command line, and once its motor commands are on the graph the plant resumes
(:func:`kill_and_restart_processes`).

Every run of a bench is on one ROS domain: the one ``--domain`` gives, else one reserved
for the bench with ``domain_coordinator`` (1 to 100, free of every other process that
reserves its domain so, as the test suite's do), not ``ROS_DOMAIN_ID``: a graph of someone
else's on the same domain (a reset, a goal) would make a run differ. Without
``domain_coordinator`` installed, ``ROS_DOMAIN_ID`` if set, else one of ``neuroarm run``'s
range at random. The output names the domain.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
import contextlib
import functools
import io
import json
import math
import os
from pathlib import Path
import subprocess
import sys
import tempfile
import time
from typing import NamedTuple

import numpy as np

from neuroarm_ros.cli.args import domain_id, nonnegative_float, positive_int

__all__ = ['add_arguments', 'bench_domain', 'check', 'check_restart', 'GOALS',
           'in_process_run', 'kill_and_restart', 'kill_and_restart_processes',
           'NodeProcesses', 'Outcome', 'process_restart_run', 'process_run', 'run', 'Scenario',
           'segments']

#: The goal sequence of every run: (x, z) m, frame shoulder.
GOALS = ((0.45, 0.20), (0.40, -0.30))
#: Tolerance of the comparison with the pipeline.
ATOL = 1e-9


class Scenario(NamedTuple):
    """Where the run pauses and resets (plant ticks) and how long it is."""

    duration: float = 0.8         #: s of simulation of each pass of the sequence
    pause_at: int = 15            #: first pause, mid-reach (resumed after ``pause_s``)
    #: second pause; the plant is reset while it holds (well before the first goal's
    #: timeout, tick 50: the plant steps on until the pause reaches it)
    reset_at: int = 30
    pause_s: float = 0.2          #: s of wall time each pause lasts
    goal_timeout: float = 0.25    #: s of simulation after which the first goal gives way

    def plant_params(self) -> str:
        """The ``--params`` YAML of a run: the plant waits for the probe too."""
        return ('plant:\n  ros__parameters:\n    start_subscribers: 3\n'
                '    lockstep_timeout: 0.05\n'
                'goal_publisher:\n  ros__parameters:\n'
                f'    timeout: {self.goal_timeout}\n    tolerance: 0.001\n')


class Outcome(NamedTuple):
    """One run's verdict."""

    ok: bool              #: every tick equal to the pipeline to 1e-9
    error: float          #: rad, the largest difference of q from the pipeline
    detail: str           #: what differed, or the ticks compared
    wall_s: float         #: s the run took


def segments(stamped: list[tuple[int, np.ndarray]]) -> list[dict[int, np.ndarray]]:
    """Split joint_states in arrival order at each reset (the tick jumps back).

    Returns one ``{tick: q}`` a run; a tick received twice (a resend) must be identical, or
    it is kept as NaN so that the comparison fails.
    """
    runs: list[dict[int, np.ndarray]] = [{}]
    last = -1
    for tick, q in stamped:
        if tick < last:
            runs.append({})
        last = tick
        seen = runs[-1].get(tick)
        if seen is not None and not np.array_equal(seen, q):
            q = np.full_like(q, np.nan)
        runs[-1][tick] = q
    return runs


def check(arm, stamped: list[tuple[int, np.ndarray]], switch: int | None,
          scenario: Scenario) -> tuple[bool, float, str]:
    """Compare the joint_states of a scenario run with the pipeline.

    Args:
        arm: the model.
        stamped: (tick, q) of every joint_states message, in arrival order.
        switch: the tick the second goal took effect at, after the reset (None: never).
        scenario: the run's scenario.
    """
    runs = segments(stamped)
    steps = int(round(scenario.duration / arm.dt))
    if len(runs) != 2:
        return False, math.inf, f'{len(runs)} runs between resets, expected 2'
    before, after = runs
    if switch is None or not scenario.reset_at < switch < steps:
        return False, math.inf, f'second goal at tick {switch}'
    if sorted(after) != list(range(steps + 1)):
        missing = sorted(set(range(steps + 1)) - set(after))
        return False, math.inf, (f'after the reset {len(after)} of {steps + 1} ticks '
                                 f'(missing {missing[:5]})')
    if not before or sorted(before) != list(range(max(before) + 1)) \
            or max(before) < scenario.reset_at:
        return False, math.inf, f'before the reset ticks {min(before)}-{max(before)}'
    timed_out = int(round(scenario.goal_timeout / arm.dt))
    if max(before) >= timed_out:
        # the goal publisher sent the second goal before the reset: a goal pending at a
        # reset is not the scenario's (which goal the new run starts with is a race)
        return False, math.inf, (f'the first pass ran to tick {max(before)}, past the first '
                                 f"goal's timeout (tick {timed_out}) before the reset")
    first = _pipeline(arm, scenario.duration, GOALS[0])
    both = _pipeline(arm, scenario.duration, GOALS[0], switch)
    worst = 0.0
    for got, ref in ((before, first), (after, both)):
        ticks = sorted(got)
        q = np.array([got[k] for k in ticks])
        err = np.abs(q - ref.q[ticks])
        worst = max(worst, float(np.nan_to_num(err, nan=np.inf).max()))
    ok = worst <= ATOL
    detail = (f'{len(before)} ticks before the reset, {len(after)} after, second goal at '
              f'tick {switch}')
    return ok, worst, detail


def kill_and_restart(harness, nodes, js, goals, scenario: Scenario = Scenario(),
                     timeout: float = 120.0) -> tuple[int, list, int | None]:
    """After the passes (in process): reset, kill the motoneuron network, start a new one, reset.

    The plant is reset and runs to tick ``scenario.reset_at``; the motoneuron network is
    destroyed there (the plant then steps on with y = 0, stale); a new one joins the running
    graph, and once the commands are back the plant is reset again and runs its pass.
    Use as ``after`` of :func:`in_process_run` with ``events=False``.

    Returns:
        (the plant's tick when the commands went stale, joint_states (tick, q) in arrival
        order since the first reset here, the tick of the second goal after the last reset).

    Raises:
        TimeoutError: a step of it did not happen within ``timeout`` s.
    """
    from rclpy.parameter import Parameter
    from std_srvs.srv import Trigger

    from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork

    def wait(what: str, condition, seconds: float = timeout) -> None:
        if not harness.wait_for(condition, seconds):
            raise TimeoutError(f'kill and restart: {what} (plant at tick {plant.k}, resets '
                               f'{plant.resets}, stale {plant.stale})')

    def reset() -> None:
        if not harness.call(Trigger, 'reset', Trigger.Request(), timeout).success:
            raise TimeoutError('kill and restart: the reset failed')
    plant, arm = nodes['plant'], nodes['plant'].arm
    resets = plant.resets
    js.clear()
    goals.clear()
    reset()
    wait(f'no tick {scenario.reset_at} after the reset',
         lambda: plant.resets == resets + 1 and plant.k >= scenario.reset_at)
    harness.remove(nodes['motoneuron'])
    # no motoneuron network: after lockstep_timeout the plant steps on with y = 0
    wait('the plant did not go stale without a motoneuron network', lambda: plant.stale)
    killed_at = plant.k
    nodes['motoneuron'] = MotoneuronNetwork(arm, context=harness.context, parameter_overrides=[
        Parameter('mode', value='lockstep')])
    harness.add(nodes['motoneuron'])
    wait('the motor commands did not come back',
         lambda: not plant.stale and plant.k > killed_at + 5)
    reset()
    wait('the pass after the last reset did not finish',
         lambda: plant.resets == resets + 2 and plant.finished_sim)
    steps = int(round(scenario.duration / arm.dt))
    dt_ns = plant.dt_ns
    harness.wait_for(lambda: len(segments(_stamped(js, dt_ns))[-1]) >= steps + 1, 10.0)
    return killed_at, _stamped(js, dt_ns), _switch_tick(goals.messages, dt_ns)


def check_restart(arm, killed_at: int, stamped: list[tuple[int, np.ndarray]],
                  switch: int | None, scenario: Scenario = Scenario()
                  ) -> tuple[bool, float, str]:
    """Compare the joint_states of :func:`kill_and_restart` with the pipeline.

    Before the kill, the run after the first reset holds its ticks 0 to
    ``scenario.reset_at - 1`` of the second goal (the one in force at that reset, applied
    anew from tick 0; the goal publisher's restarted first goal takes effect later, at its
    stamp); after the last reset every tick of the pass is the pipeline's with the first
    goal and the second switched in at ``switch``.
    """
    runs = segments(stamped)
    steps = int(round(scenario.duration / arm.dt))
    if len(runs) != 2:
        return False, math.inf, f'{len(runs)} runs between the resets, expected 2'
    cut, again = runs
    if killed_at < scenario.reset_at:
        return False, math.inf, f'killed at tick {killed_at}, before {scenario.reset_at}'
    ticks = list(range(scenario.reset_at))
    if any(k not in cut for k in ticks):
        return False, math.inf, f'before the kill ticks {sorted(cut)[:3]}...{max(cut)}'
    if switch is None or not 0 < switch < steps:
        return False, math.inf, f'second goal at tick {switch} after the last reset'
    if sorted(again) != list(range(steps + 1)):
        return False, math.inf, f'after the last reset {len(again)} of {steps + 1} ticks'
    second = _pipeline(arm, scenario.duration, GOALS[1])
    both = _pipeline(arm, scenario.duration, GOALS[0], switch)
    worst, first_bad = 0.0, None
    for got, ref, span in ((cut, second, ticks), (again, both, range(steps + 1))):
        for k in span:
            err = float(np.nan_to_num(np.abs(got[k] - ref.q[k]), nan=np.inf).max())
            if err > ATOL and first_bad is None:
                first_bad = f'tick {k} {"before the kill" if got is cut else "after"}'
            worst = max(worst, err)
    ok = worst <= ATOL
    detail = (f'killed at tick {killed_at}; {len(ticks)} ticks before the kill, '
              f'{len(again)} after the last reset, second goal at tick {switch}'
              + ('' if ok else f'; first difference at {first_bad}'))
    return ok, worst, detail


@functools.lru_cache(maxsize=8)
def _pipeline(arm, duration: float, goal: tuple[float, float], switch: int | None = None):
    """The pipeline's run from ``goal``, the second goal switched in at tick ``switch``.

    :func:`~neuroarm_ros.model.pipeline.simulate_pipeline` (``switch`` None: no switch),
    kept for the next check of the same run (:func:`check`, then :func:`check_restart`).
    """
    from neuroarm_ros.model.pipeline import simulate_pipeline
    return simulate_pipeline(arm, np.array(goal), duration, switches=(
        () if switch is None else [(switch, np.array(GOALS[1]))]))


def _switch_tick(goals: list, dt_ns: int) -> int | None:
    """The tick the second goal takes effect at (the first tick at or after its stamp)."""
    from neuroarm_ros.nodes.simtime import stamp_ns
    ticks = [-(-stamp_ns(m.header.stamp) // dt_ns) for m in goals
             if (m.point.x, m.point.z) == GOALS[1]]
    return ticks[-1] if ticks else None


def _drive(harness, js, tick_now, scenario: Scenario, done, timeout: float) -> None:
    """Pause mid-reach, then pause, reset and resume: the scenario's service calls."""
    from std_srvs.srv import SetBool, Trigger

    def pause(on: bool) -> None:
        assert harness.call(SetBool, 'pause', SetBool.Request(data=on), timeout).success
    deadline = time.monotonic() + timeout
    for at, reset in ((scenario.pause_at, False), (scenario.reset_at, True)):
        while tick_now() < at:
            if time.monotonic() > deadline or done():
                raise TimeoutError(f'the plant did not reach tick {at}')
            time.sleep(0.002)
        pause(True)
        time.sleep(scenario.pause_s)
        if reset:
            assert harness.call(Trigger, 'reset', Trigger.Request(), timeout).success
        pause(False)


def _probes(harness):
    from geometry_msgs.msg import PointStamped
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    js = harness.probe(JointState, 'joint_states', QoSProfile(
        depth=5000, reliability=ReliabilityPolicy.RELIABLE))
    goals = harness.probe(PointStamped, 'goal', QoSProfile(
        depth=10, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    return js, goals


def _stamped(js, dt_ns: int) -> list[tuple[int, np.ndarray]]:
    from neuroarm_ros.nodes.simtime import stamp_ns
    return [(stamp_ns(m.header.stamp) // dt_ns, np.array(m.position)) for m in js.messages]


def _wait_complete(harness, js, dt_ns: int, scenario: Scenario, arm) -> bool:
    """Wait (5 s at most) until the probe holds every tick of the pass after the reset."""
    steps = int(round(scenario.duration / arm.dt))

    def complete() -> bool:
        runs = segments(_stamped(js, dt_ns))
        return len(runs) >= 2 and len(runs[-1]) >= steps + 1
    return harness.wait_for(complete, 5.0)


def _latest_tick(js, dt_ns: int):
    from neuroarm_ros.nodes.simtime import stamp_ns

    def tick() -> int:
        last = js.last
        return -1 if last is None else stamp_ns(last.header.stamp) // dt_ns
    return tick


def _only_timed_out_goals(status: int, output: str) -> bool:
    """Whether ``neuroarm run`` failed its verdict only on goals that timed out.

    The scenario's first goal gives way at its timeout by design (``Scenario.goal_timeout``),
    which the run's verdict reports as a goal not reached; any other failure still counts.
    """
    from neuroarm_ros.cli.verdict import EXIT_VERDICT
    failed = [ln for ln in output.splitlines() if 'FAILED:' in ln]
    return status == EXIT_VERDICT and bool(failed) and all(
        'was not reached' in ln for ln in failed)


def _scenario_files(tmp: str, scenario: Scenario) -> tuple[Path, Path]:
    """Write the run's ``--params`` and ``--goals`` files into ``tmp``; return their paths."""
    params, goals = Path(tmp) / 'params.yaml', Path(tmp) / 'goals.yaml'
    params.write_text(scenario.plant_params())
    goals.write_text('frame: shoulder\ngoals:\n' + ''.join(
        f'  - [{x}, {z}]\n' for x, z in GOALS))
    return params, goals


def _run_arguments(params: Path, goals: Path, scenario: Scenario) -> list[str]:
    """The ``neuroarm run`` arguments of a scenario run."""
    return ['run', '--mode', 'lockstep', '--goals', str(goals), '--duration',
            str(scenario.duration), '--no-record', '--params', str(params)]


def process_run(chaos: str, scenario: Scenario = Scenario(), timeout: float = 300.0,
                domain_id: int | None = None) -> Outcome:
    """One scenario run of ``neuroarm run --mode lockstep`` with ``NEUROARM_CHAOS=chaos``.

    The probes and the service calls are this process's, on ``domain_id`` (None: this
    process's ROS_DOMAIN_ID).
    """
    from neuroarm_ros.nodes.chaos import ENV
    started = time.monotonic()
    arm, dt_ns, domain, harness = _session(domain_id)
    with tempfile.TemporaryDirectory(prefix='neuroarm_determinism_') as tmp:
        params, goals = _scenario_files(tmp, scenario)
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain), **{ENV: chaos})
        proc = None
        try:
            js, goal_probe = _probes(harness)
            harness.start()
            proc = subprocess.Popen(
                [sys.executable, '-m', 'neuroarm_ros.cli.main',
                 *_run_arguments(params, goals, scenario)], env=env, stdout=subprocess.PIPE,
                stderr=subprocess.PIPE, text=True)
            _drive(harness, js, _latest_tick(js, dt_ns), scenario,
                   lambda: proc.poll() is not None, timeout)
            out, err = proc.communicate(timeout=timeout)
            if proc.returncode != 0 and not _only_timed_out_goals(proc.returncode, out + err):
                line = (err.strip().splitlines() or out.strip().splitlines() or [''])[-1]
                return Outcome(False, math.inf, f'neuroarm run exited {proc.returncode}: '
                               f'{line}', time.monotonic() - started)
            _wait_complete(harness, js, dt_ns, scenario, arm)
            ok, error, detail = check(arm, _stamped(js, dt_ns),
                                      _switch_tick(goal_probe.messages, dt_ns), scenario)
            if not ok:      # what neuroarm run said of the run (stale events, skips)
                detail += '; ' + ' | '.join((out or '').strip().splitlines()[-3:])
            return Outcome(ok, error, detail, time.monotonic() - started)
        except subprocess.TimeoutExpired as exc:
            return Outcome(False, math.inf, f'unfinished: {exc}', time.monotonic() - started)
        except (TimeoutError, AssertionError) as exc:
            return Outcome(False, math.inf, f'{type(exc).__name__}: {exc}',
                           time.monotonic() - started)
        finally:
            if proc is not None and proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
            harness.close()


def _domain_or_env(domain: int | None) -> int:
    """``domain``, or this process's ROS_DOMAIN_ID (0 if unset)."""
    return int(os.environ.get('ROS_DOMAIN_ID', '0')) if domain is None else domain


def _session(domain_id: int | None):
    """What a run of processes starts with: the model, its tick in ns, the domain, a harness.

    The harness (:class:`~neuroarm_ros.testing.RosHarness`, the probes' and the service
    calls' node) is on a context of its own, on ``domain_id`` (None: ROS_DOMAIN_ID); the
    caller closes it.
    """
    import rclpy
    from rclpy.context import Context

    from neuroarm_ros.model import load_arm
    from neuroarm_ros.testing import RosHarness
    arm = load_arm()
    domain = _domain_or_env(domain_id)
    context = Context()
    rclpy.init(context=context, domain_id=domain)
    return arm, int(round(arm.dt * 1e9)), domain, RosHarness(context)


class NodeProcesses:
    """The nodes of a ``neuroarm run`` plan as processes of this one, each restartable.

    Each node is started with the command line ``neuroarm run`` gives it
    (:func:`~neuroarm_ros.cli.run_plan.node_command`) in ``env``, a new interpreter in a
    session of its own whose output is kept (:class:`~neuroarm_ros.cli.supervisor.Child`),
    watched by a :class:`~neuroarm_ros.cli.supervisor.Watchdog` in case this process dies
    first.
    """

    def __init__(self, plan, env: dict, reporter):
        """Start the nodes of ``plan`` (in its start order)."""
        from neuroarm_ros.cli.run_plan import node_command
        from neuroarm_ros.cli.supervisor import start_children, Watchdog
        self.env = env
        self.reporter = reporter
        self.commands = {name: node_command(plan, name) for name in plan.nodes}
        self.watchdog = Watchdog()
        self.children: dict = {}
        try:
            for child in start_children(list(self.commands.items()), env, reporter,
                                        fork=False):
                self.children[child.name] = child
                self.watchdog.watch(child)
        except BaseException:
            self.close()
            raise

    def exited(self) -> str | None:
        """What a node that exited said last (None while every node runs)."""
        for child in self.children.values():
            if child.proc.poll() is not None:
                child.join_output()
                return (f'{child.name} exited with status {child.proc.returncode}: '
                        + ' | '.join(list(child.tail)[-3:]))
        return None

    def kill(self, name: str) -> None:
        """SIGKILL node ``name``'s process group and reap it."""
        import signal
        child = self.children.pop(name)
        child.signal(signal.SIGKILL)
        child.proc.wait(timeout=10.0)
        child.join_output()

    def start(self, name: str) -> None:
        """Start node ``name`` anew, with the command line and environment of the first."""
        from neuroarm_ros.cli.supervisor import Child
        self.children[name] = Child(name, self.commands[name], self.env, self.reporter)
        self.watchdog.watch(self.children[name])

    def close(self) -> None:
        """Stop the nodes (SIGINT, then SIGKILL) and the watchdog."""
        from neuroarm_ros.cli.supervisor import stop_children
        stop_children(list(self.children.values()))
        self.watchdog.close()


def _plan(params: Path, goals: Path, scenario: Scenario):
    """The :class:`~neuroarm_ros.cli.run_plan.RunPlan` ``neuroarm run`` makes of a scenario run."""
    from neuroarm_ros.cli.run import add_arguments as run_arguments
    from neuroarm_ros.cli.run_plan import plan_from_args
    parser = argparse.ArgumentParser(prog='neuroarm run')
    run_arguments(parser)
    return plan_from_args(parser.parse_args(_run_arguments(params, goals, scenario)[1:]))


def process_restart_run(chaos: str, scenario: Scenario = Scenario(), timeout: float = 300.0,
                        domain_id: int | None = None) -> tuple[Outcome, tuple | str | None]:
    """A scenario run of the graph as processes, then :func:`kill_and_restart_processes`.

    The nodes are those of ``neuroarm run`` with the arguments of :func:`process_run`, as
    :class:`NodeProcesses`, with ``NEUROARM_CHAOS=chaos``; the probes, the service calls and
    the run's own monitor of the plant's diagnostics
    (:class:`~neuroarm_ros.cli.monitor.Monitor`, a joint_states subscriber the plant waits
    for as in ``neuroarm run``) are this process's, on ``domain_id`` (None: this process's
    ROS_DOMAIN_ID).

    Returns:
        (the Outcome of the passes, what :func:`kill_and_restart_processes` returned, None
        if the passes did not finish, or a TimeoutError's message if it did not).
    """
    from neuroarm_ros.cli.monitor import Monitor
    from neuroarm_ros.cli.reporter import Reporter
    from neuroarm_ros.cli.supervisor import child_env
    from neuroarm_ros.nodes.chaos import ENV
    started = time.monotonic()
    arm, dt_ns, domain, harness = _session(domain_id)
    graph = None
    with tempfile.TemporaryDirectory(prefix='neuroarm_determinism_') as tmp:
        params, goals = _scenario_files(tmp, scenario)
        try:
            plan = _plan(params, goals, scenario)
            env = dict(child_env(plan.network), ROS_DOMAIN_ID=str(domain), **{ENV: chaos})
            reporter = Reporter(io.StringIO())
            js, goal_probe = _probes(harness)
            monitor = Monitor(harness.helper, plan, reporter, arm=arm)
            harness.start()
            graph = NodeProcesses(plan, env, reporter)
            _drive(harness, js, _latest_tick(js, dt_ns), scenario,
                   lambda: graph.exited() is not None, timeout)
            if not harness.wait_for(lambda: graph.exited() or monitor.plant is not None and (
                    monitor.plant.finished and monitor.plant.resets == 1), timeout) \
                    or graph.exited():
                why = graph.exited() or f'plant {_plant_state(monitor)}'
                return Outcome(False, math.inf, f'unfinished: {why}',
                               time.monotonic() - started), None
            _wait_complete(harness, js, dt_ns, scenario, arm)
            ok, error, detail = check(arm, _stamped(js, dt_ns),
                                      _switch_tick(goal_probe.messages, dt_ns), scenario)
            outcome = Outcome(ok, error, detail, time.monotonic() - started)
            try:
                extra = kill_and_restart_processes(harness, graph, monitor, js, goal_probe,
                                                   scenario, timeout)
            except TimeoutError as exc:
                extra = f'unfinished: {exc}'
            return outcome, extra
        except (TimeoutError, AssertionError) as exc:
            return Outcome(False, math.inf, f'{type(exc).__name__}: {exc}',
                           time.monotonic() - started), None
        finally:
            if graph is not None:
                graph.close()
            harness.close()


def _plant_state(monitor) -> str:
    """The plant's last status, in short (for a run that did not finish)."""
    p = monitor.plant
    if p is None:
        return 'sent no diagnostics'
    return (f'at tick {p.tick} (resets {p.resets}, stale {p.stale}, paused {p.paused}, '
            f'finished {p.finished})')


def kill_and_restart_processes(harness, graph: NodeProcesses, monitor, js, goals,
                               scenario: Scenario = Scenario(), timeout: float = 120.0
                               ) -> tuple[int, list, int | None]:
    """After the passes (as processes): as :func:`kill_and_restart`, the node a process.

    The plant is reset and runs to tick ``scenario.reset_at``; the motoneuron network's
    process is killed there (SIGKILL to its process group) and the plant paused at once, so
    that it does not run stale to the end of its pass while a new interpreter starts. A new
    process with the same command line is started; once its motor_command publisher is on
    the graph the plant resumes, and once the commands are back the plant is reset again and
    runs its pass. The plant is followed through ``monitor`` (its diagnostics; made with the
    run's ``arm``).

    Returns:
        (the plant's tick when it was paused after the kill, joint_states (tick, q) in
        arrival order since the first reset here, the tick of the second goal after the
        last reset).

    Raises:
        TimeoutError: a step of it did not happen within ``timeout`` s, or a node exited.
    """
    from std_srvs.srv import SetBool, Trigger

    motoneuron = 'motoneuron_network'

    def wait(what: str, condition, seconds: float = timeout) -> None:
        def met() -> bool:
            return graph.exited() is not None or (
                monitor.plant is not None and condition(monitor.plant))
        if not harness.wait_for(met, seconds) or graph.exited():
            raise TimeoutError(f'kill and restart: {graph.exited() or what} (plant '
                               f'{_plant_state(monitor)})')

    def call(srv, name: str, request) -> None:
        if not harness.call(srv, name, request, timeout).success:
            raise TimeoutError(f'kill and restart: the {name} call failed')

    def publishers() -> set:
        return {bytes(info.endpoint_gid) for info in
                harness.helper.get_publishers_info_by_topic('motor_command')}
    arm = monitor.arm
    dt_ns = int(round(arm.dt * 1e9))
    tick = _latest_tick(js, dt_ns)
    resets = monitor.plant.resets
    js.clear()
    goals.clear()
    call(Trigger, 'reset', Trigger.Request())
    wait(f'no tick {scenario.reset_at} after the reset',
         lambda p: p.resets == resets + 1 and tick() >= scenario.reset_at)
    graph.kill(motoneuron)
    call(SetBool, 'pause', SetBool.Request(data=True))
    wait('the plant did not pause', lambda p: p.paused)
    killed_at = monitor.plant.tick
    old = publishers()
    graph.start(motoneuron)
    wait('the new motoneuron network did not publish motor_command',
         lambda p: bool(publishers() - old))
    call(SetBool, 'pause', SetBool.Request(data=False))
    wait('the motor commands did not come back',
         lambda p: not p.paused and not p.stale and p.tick > killed_at + 5
         or p.finished and p.stale)
    if monitor.plant.stale:
        raise TimeoutError('kill and restart: the plant ran stale to the end of its pass')
    call(Trigger, 'reset', Trigger.Request())
    wait('the pass after the last reset did not finish',
         lambda p: p.resets == resets + 2 and p.finished)
    steps = int(round(scenario.duration / arm.dt))
    harness.wait_for(lambda: len(segments(_stamped(js, dt_ns))[-1]) >= steps + 1, 10.0)
    return killed_at, _stamped(js, dt_ns), _switch_tick(goals.messages, dt_ns)


def in_process_run(context, arm, scenario: Scenario = Scenario(), timeout: float = 300.0,
                   after=None, events: bool = True):
    """One scenario run of the graph composed in this process (chaos from the environment).

    ``after(harness, nodes, js, goals)`` runs once the scenario's passes are done, with the
    probes of joint_states and goal (a test kills and restarts a node there). Returns
    (Outcome, what ``after`` returned). ``events``: rclpy's EventsExecutor, as ``neuroarm
    run`` (else the SingleThreadedExecutor, which lets a test destroy a node mid-run).
    """
    from rclpy.experimental import EventsExecutor
    from rclpy.parameter import Parameter

    from neuroarm_ros.nodes.goal_publisher import GoalPublisher
    from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork
    from neuroarm_ros.nodes.plant import Plant
    from neuroarm_ros.nodes.posture_network import PostureNetwork
    from neuroarm_ros.testing import RosHarness
    dt_ns = int(round(arm.dt * 1e9))
    started = time.monotonic()
    harness = RosHarness(context, EventsExecutor(context=context) if events else None)
    mode = [Parameter('mode', value='lockstep')]
    with tempfile.TemporaryDirectory(prefix='neuroarm_determinism_') as tmp:
        goals = Path(tmp) / 'goals.yaml'
        goals.write_text('frame: shoulder\ngoals:\n' + ''.join(
            f'  - [{x}, {z}]\n' for x, z in GOALS))
        try:
            js, goal_probe = _probes(harness)
            nodes = {
                'posture': PostureNetwork(arm, context=context, parameter_overrides=mode),
                'motoneuron': MotoneuronNetwork(arm, context=context, parameter_overrides=mode),
                'goal': GoalPublisher(arm, context=context, parameter_overrides=mode + [
                    Parameter('goals_file', value=str(goals)),
                    Parameter('timeout', value=scenario.goal_timeout),
                    Parameter('tolerance', value=0.001)]),
                'plant': Plant(arm, context=context, parameter_overrides=mode + [
                    Parameter('duration', value=scenario.duration),
                    Parameter('lockstep_timeout', value=0.05),
                    Parameter('start_subscribers', value=3)]),
            }
            for node in nodes.values():
                harness.add(node)
            harness.start()
            plant = nodes['plant']
            _drive(harness, js, _latest_tick(js, dt_ns), scenario, lambda: False, timeout)
            if not harness.wait_for(lambda: plant.finished_sim and plant.resets == 1, timeout):
                c = plant.commands
                return Outcome(False, math.inf, f'unfinished after {timeout:g} s: plant at tick '
                               f'{plant.k} (resets {plant.resets}, stale {plant.stale}, '
                               f'paused {plant.paused}, command {c.needed} here {c.have}, '
                               f'newest {c.newest}; {_join_state(nodes)})',
                               time.monotonic() - started), None
            _wait_complete(harness, js, dt_ns, scenario, arm)
            stamped = _stamped(js, dt_ns)
            switch = _switch_tick(goal_probe.messages, dt_ns)
            ok, error, detail = check(arm, stamped, switch, scenario)
            if not ok:
                detail += f'; {_join_state(nodes)}'
            extra = None if after is None else after(harness, nodes, js, goal_probe)
            return Outcome(ok, error, detail, time.monotonic() - started), extra
        finally:
            harness.close()


def _join_state(nodes) -> str:
    """Where each network's tick join stands: its next tick and the input ticks it holds."""
    parts = []
    for name in ('posture', 'motoneuron'):
        node = nodes[name]
        join = node.join
        held = ', '.join(f'{topic} {sorted(buf)[-3:]}' for topic, buf in join._buf.items())
        parts.append(f'{name} next {join.next} latest {join.latest} skipped {node.skipped} '
                     f'holds {held}')
    return '; '.join(parts)


def _in_process(context, arm, restart: bool) -> Outcome:
    """One in-process run; with ``restart``, the kill and restart after it, both checked."""
    if not restart:
        return in_process_run(context, arm)[0]
    started = time.monotonic()

    def after(harness, nodes, js, goals):
        try:
            return kill_and_restart(harness, nodes, js, goals)
        except TimeoutError as exc:
            return f'unfinished: {exc}'
    # the SingleThreadedExecutor: the EventsExecutor may still call into a destroyed node
    return _with_restart(arm, *in_process_run(context, arm, after=after, events=False),
                         started)


def _with_restart(arm, outcome: Outcome, restarted: tuple | str | None,
                  started: float) -> Outcome:
    """The verdict of a run and its kill and restart (what ``kill_and_restart*`` returned).

    ``restarted``: None if the passes did not finish, a message if the kill and restart did
    not.
    """
    if restarted is None:
        return outcome
    wall = time.monotonic() - started
    if isinstance(restarted, str):          # unfinished: a run that differed before counts
        if not outcome.ok:
            return Outcome(False, outcome.error, f'{outcome.detail}; then {restarted}', wall)
        return Outcome(False, math.inf, f'{restarted} (after: {outcome.detail})', wall)
    ok, error, detail = check_restart(arm, *restarted)
    return Outcome(outcome.ok and ok, max(outcome.error, error),
                   f'{outcome.detail}; then {detail}', wall)


def _processes(chaos: str, domain: int, restart: bool) -> Outcome:
    """One run as processes; with ``restart``, the kill and restart after it, both checked."""
    if not restart:
        return process_run(chaos, domain_id=domain)
    from neuroarm_ros.model import load_arm
    started = time.monotonic()
    return _with_restart(load_arm(), *process_restart_run(chaos, domain_id=domain), started)


@contextlib.contextmanager
def bench_domain(given: int | None) -> Iterator[tuple[int, str]]:
    """The bench's ROS domain: ``given``, else one reserved while the bench runs.

    Yields:
        ``(domain, how)``: how is ``given``, ``reserved`` (``domain_coordinator``), or,
        without ``domain_coordinator``, ``ROS_DOMAIN_ID`` or ``random``
        (:func:`neuroarm_ros.cli.run.choose_domain`).
    """
    if given is not None:
        yield given, 'given'
        return
    try:
        from domain_coordinator import domain_id as reserve
    except ImportError:
        from neuroarm_ros.cli.run import choose_domain
        domain, chosen = choose_domain(dict(os.environ))
        yield int(domain), 'random' if chosen else 'ROS_DOMAIN_ID'
        return
    # entered and left by hand: its generator would take an OSError of the bench's for a
    # port in use and try the next domain
    reservation = reserve()
    domain = reservation.__enter__()
    try:
        yield domain, 'reserved'
    finally:
        reservation.__exit__(None, None, None)


# --- the verb -------------------------------------------------------------------------------
def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``bench determinism``."""
    parser.add_argument('--runs', type=positive_int, default=10, metavar='N',
                        help='chaos runs, each its own seed (default 10)')
    parser.add_argument('--chaos-ms', type=nonnegative_float, default=3.0, metavar='MS',
                        help='longest sleep before handling or publishing a message, ms '
                             '(default 3)')
    parser.add_argument('--stall-ms', type=nonnegative_float, default=150.0, metavar='MS',
                        help='longest occasional stall (one event in 200), ms (default 150)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the first run (default 1)')
    parser.add_argument('--in-process', action='store_true',
                        help='compose the graph in this process (default: neuroarm run)')
    parser.add_argument('--restart', action='store_true',
                        help='after the passes a reset, the motoneuron network (in process: '
                             'its node; as processes: its process, SIGKILL) killed and a new '
                             'one started, another reset: those ticks too')
    parser.add_argument('--domain', type=domain_id, metavar='ID',
                        help='ROS domain of the runs (default: one reserved for the bench '
                             'with domain_coordinator, not $ROS_DOMAIN_ID)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def run(args: argparse.Namespace) -> int:
    """Run the chaos runs; exit 0 if none differed from the pipeline, else 1."""
    from neuroarm_ros import network
    network.apply()
    with bench_domain(args.domain) as (domain, how):
        if not args.json:
            print(f'neuroarm bench determinism: ROS domain {domain} ({how}); '
                  f'{"in process" if args.in_process else "as processes"}'
                  + (', the motoneuron network killed and restarted' if args.restart else ''),
                  flush=True)
        results = _runs(args, domain)
    unfinished = sum(o.detail.startswith(('unfinished', 'TimeoutError', 'TimeoutExpired'))
                     for _, o in results)
    differed = sum(not o.ok for _, o in results) - unfinished
    if args.json:
        print(json.dumps({'runs': len(results), 'differed': differed,
                          'unfinished': unfinished, 'domain': domain, 'domain_from': how,
                          'chaos_ms': args.chaos_ms, 'stall_ms': args.stall_ms,
                          'in_process': args.in_process, 'restart': args.restart,
                          'results': [{'chaos': s, 'ok': o.ok,
                                       'max_error_rad': o.error if math.isfinite(o.error)
                                       else None,
                                       'detail': o.detail, 'wall_s': o.wall_s}
                                      for s, o in results]}))
    else:
        print(f'{differed} of {len(results)} chaos runs differed from the pipeline'
              + (f'; {unfinished} did not finish in time' if unfinished else ''))
    return 0 if differed == unfinished == 0 else 1


def _runs(args: argparse.Namespace, domain: int) -> list[tuple[str, Outcome]]:
    """The runs of ``args`` on ``domain``, each printed as it ends (without ``--json``)."""
    import rclpy
    from rclpy.context import Context

    from neuroarm_ros.model import load_arm
    from neuroarm_ros.nodes.chaos import ChaosSpec, ENV
    results = []
    for i in range(args.runs):
        spec = str(ChaosSpec(args.seed + i, args.chaos_ms, args.stall_ms))
        if args.in_process:
            os.environ[ENV] = spec
            context = Context()
            rclpy.init(context=context, domain_id=domain)
            try:
                outcome = _in_process(context, load_arm(), args.restart)
            finally:
                context.try_shutdown()
                os.environ.pop(ENV, None)
        else:
            outcome = _processes(spec, domain, args.restart)
        results.append((spec, outcome))
        if not args.json:
            print(f'run {i + 1}/{args.runs} chaos {spec}: '
                  f'{"equal" if outcome.ok else "DIFFERED"} (max |dq| {outcome.error:.3g} rad; '
                  f'{outcome.detail}; {outcome.wall_s:.1f} s)', flush=True)
    return results
