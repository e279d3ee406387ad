# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm run``: the arm graph, one process a node (or all in one with --in-process).

Starts ``plant``, ``posture_network``, ``motoneuron_network`` and ``goal_publisher`` (and the
``bag_recorder`` unless ``--no-record``) as ``python -m neuroarm_ros.nodes.<name>`` would,
forked by its zygote, a process forked at the start that imports what they share while the
run checks its arguments (:class:`~neuroarm_ros.cli.supervisor.Zygote`;
``NEUROARM_FORK=0``: new interpreters), each
in a session (process group) of its own, in the environment of ``--network`` (localhost by
default: loopback and shared memory only; see :mod:`neuroarm_ros.network`), set in this
process too before rclpy starts. ``--nodes`` starts a part of the graph (the rest runs
elsewhere, e.g. on another host with ``--network subnet``). The run ends when
``--duration`` of simulation time has passed (the plant reports ``finished``), or, without
``--duration``, when a finite goal sequence is done; otherwise it runs until Ctrl-C or
SIGTERM. Stopping sends SIGINT to every child's process group, then SIGKILL to what is
left after 3 s (the recorder: 8 s); a watchdog process kills the groups if this process
dies without cleaning up. A child that exits on its own is reported and the run exits 1
(2 if it refused its parameters at start-up).

On a terminal one status line is kept up to date (simulation time, goal, hand error, loop
rate, missed deadlines); a line is printed per reach, for every goal whoever set it. At the
end of every run, and on Ctrl-C, the summary and the verdict (:mod:`neuroarm_ros.cli.verdict`)
are printed: the summary from the same samples ``neuroarm analyze`` reads (the bag, once the
recorder has closed it; without a bag the run's own subscription to ``hand`` and ``goal``),
the timing (missed deadlines per hop, stale events, real-time factor) from the plant's last
diagnostics; a failed verdict exits 3 (the exit statuses:
:data:`~neuroarm_ros.cli.verdict.EXIT_CODES`, docs/TIMING.md).

The parts: :mod:`~neuroarm_ros.cli.run_plan` (what to start, checked),
:mod:`~neuroarm_ros.cli.supervisor` (the processes), :mod:`~neuroarm_ros.cli.monitor` (the
diagnostics followed), :mod:`~neuroarm_ros.cli.reporter` (the terminal); this module composes
them.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import signal
import sys
from typing import TYPE_CHECKING

from neuroarm_ros import interface
from neuroarm_ros import network as net
from neuroarm_ros import phases
from neuroarm_ros.cli.args import finite_float, one_line_errors, positive_float
from neuroarm_ros.cli.reporter import Reporter
from neuroarm_ros.cli.run_plan import (node_command, NODES, overrides, plan_from_args,
                                       RECORDER, RunPlan, UsageError)
from neuroarm_ros.cli.supervisor import (can_fork, check_boundary, Child, child_env, preload,
                                         recorder_available, start_children, start_ros,
                                         stop_children, StopSignals, Watchdog, Zygote)
from neuroarm_ros.cli.verdict import EXIT_STATUS_HELP

if TYPE_CHECKING:
    from neuroarm_ros.bag.summary import RunSummary
    from neuroarm_ros.cli.monitor import Monitor

__all__ = ['add_arguments', 'choose_domain', 'DOMAIN_RANGE', 'HELP', 'run']

HELP = 'run the arm graph: plant, networks, goal publisher and recorder'

#: The process ends when :func:`run` returns (:func:`neuroarm_ros.cli.main.main`): its node
#: processes are stopped, the bag closed by the recorder, the verdict printed.
EXIT_AT_ONCE = True


#: The ROS domains ``neuroarm run`` (and so ``make run``) picks one of when ROS_DOMAIN_ID is
#: not set: away from 0, the default every other ROS 2 program on the machine uses.
DOMAIN_RANGE = range(100, 232)


def choose_domain(environ) -> tuple[str, bool]:
    """The run's ROS domain: ``ROS_DOMAIN_ID`` if set, else one of DOMAIN_RANGE at random.

    A chosen one is set in ``environ`` (this process's rclpy and the children take it).

    Returns:
        ``(domain, chosen)``.
    """
    import random
    domain = environ.get('ROS_DOMAIN_ID', '').strip()
    if domain:
        return domain, False
    domain = str(random.choice(DOMAIN_RANGE))
    environ['ROS_DOMAIN_ID'] = domain
    return domain, True


def _namespace(text: str) -> str:
    """A ROS namespace: '/'-separated names of letters, digits and underscores."""
    ns = '/' + text.strip('/')
    parts = ns.split('/')[1:]
    if ns != '/' and not all(p and (p[0].isalpha() or p[0] == '_')
                             and all(c.isalnum() or c == '_' for c in p) for p in parts):
        raise argparse.ArgumentTypeError(
            f'{text!r} is not a ROS namespace (names of letters, digits, _ separated by /)')
    return ns


def _node_list(text: str) -> tuple[str, ...]:
    """``plant,posture_network`` -> the nodes in start order."""
    names = [n.strip() for n in text.split(',')]
    unknown = [n for n in names if n not in NODES]
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f'{text!r}: nodes are {", ".join(NODES)} (comma-separated)')
    return tuple(n for n in NODES if n in names)


def _existing_file(text: str) -> str:
    if not Path(text).is_file():
        raise argparse.ArgumentTypeError(f'{text!r}: no such file')
    return str(Path(text).resolve())


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``neuroarm run``."""
    one_line_errors(parser)
    parser.epilog = EXIT_STATUS_HELP
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument('--params', type=_existing_file, metavar='FILE',
                        help='ros__parameters YAML overriding config/nodes.yaml')
    parser.add_argument('--mode', choices=('realtime', 'lockstep'), default='realtime',
                        help='timing mode (default: realtime, 200 Hz)')
    goals = parser.add_mutually_exclusive_group()
    goals.add_argument('--goal', nargs=2, type=finite_float, metavar=('X', 'Z'),
                       help='one goal, metres in frame shoulder (x forward, z up)')
    goals.add_argument('--goals', type=_existing_file, metavar='FILE',
                       help='goal sequence YAML (default: config/goals.yaml)')
    parser.add_argument('--duration', type=positive_float, metavar='S',
                        help='simulation seconds to run (default: until the goals are done)')
    parser.add_argument('--namespace', type=_namespace, default='/', metavar='NS',
                        help='ROS namespace of the graph (default: /)')
    parser.add_argument('--in-process', action='store_true',
                        help='all nodes in this process, one executor')
    parser.add_argument('--no-record', action='store_true', help='do not start the recorder')
    parser.add_argument('--bag', metavar='PATH', help='bag directory (default: bags/<time>)')
    parser.add_argument('--log-level', choices=('debug', 'info', 'warn', 'error'),
                        default='warn', help='log level of the nodes (default: warn)')
    parser.add_argument('--nodes', type=_node_list, default=NODES, metavar='NODE,...',
                        help='start only these of ' + ', '.join(NODES) + ' (default: all; '
                        'the others run elsewhere, e.g. another host with --network subnet)')
    net.add_arguments(parser)
    parser.add_argument('--view', action='store_true',
                        help='also start `neuroarm view` (the page on http://127.0.0.1:8080/, '
                        'Foxglove on ws://127.0.0.1:8765); without --duration the run then '
                        'goes on after the goals, until Ctrl-C')
    from neuroarm_ros.cli.view import add_origin_argument
    add_origin_argument(parser)     # passed on to the view (with --view only)


#: s of wall time a run waits, after starting its parts, for the plant's first step; then it
#: says which part it waits for and exits 1 (a subscriber that will not come).
START_TIMEOUT = 90.0


def _failed_part(children: list[Child], reporter: Reporter, nodes: bool = True) -> int:
    """0 while every part runs; else say which exited (one line) and return its status.

    1, or 2 for a node of the graph that refused its parameters (``nodes``).
    """
    for child in children:
        if child.proc.poll() is not None:
            child.join_output()
            code = child.proc.returncode
            last = child.tail[-1] if child.tail else ''
            reporter.line(f'neuroarm run: {child.name} exited with status {code}'
                          + (f': {last}' if last else '') + '; stopping the run')
            return 2 if code == 2 and nodes else 1
    return 0


#: s a run waits for its view to serve the page before it starts the graph anyway.
VIEW_START_WAIT = 60.0


def _view_ready(view: Child) -> bool:
    """Wait until the view serves its page (its ``open`` line); False if it exited first.

    The graph starts only then, so a view that cannot start (its port taken) ends the run
    before any node is started, with its one line.
    """
    import time
    deadline = time.monotonic() + VIEW_START_WAIT
    while time.monotonic() < deadline:
        if any(line.startswith('neuroarm view: open ') for line in list(view.tail)):
            return True
        if view.proc.poll() is not None:
            view.join_output()
            return False
        time.sleep(0.05)
    return True         # slow, not failed: the run watches it as it goes


def _not_started(monitor: Monitor, started: float, reporter: Reporter) -> int:
    """1 (and one line) if the plant has not stepped START_TIMEOUT s after the start, else 0."""
    import time
    stepped = monitor.plant is not None and (monitor.plant.tick > 0 or monitor.plant.finished)
    if stepped or monitor.hand_samples and monitor.hand_samples[-1][1] > 0:
        return 0
    if time.monotonic() - started < START_TIMEOUT:
        return 0
    reporter.line(f'neuroarm run: the plant has not stepped {START_TIMEOUT:g} s after the '
                  'start: a subscriber of joint_states it waits for (the networks, the '
                  'recorder, the view) did not come; stopping the run')
    return 1


def _run_arm(params: str | None):
    """The run's model: the config files its --params file names, else the shipped ones."""
    from neuroarm_ros.cli.run_plan import check_params_file
    from neuroarm_ros.model import load_arm
    configs = check_params_file(params) if params else {}
    return load_arm(body=configs.get('body_config'), network=configs.get('network_config'))


def _monitor(node, plan: RunPlan, reporter: Reporter) -> Monitor:
    """The run's monitor: diagnostics, and every reach judged by the goal publisher's criteria.

    A goal the posture network refuses (outside the arm's workspace) starts no reach.
    """
    from neuroarm_ros.bag.summary import reach_criteria
    from neuroarm_ros.cli.monitor import Monitor
    return Monitor(node, plan, reporter, samples=True, criteria=reach_criteria(plan.params),
                   arm=_run_arm(plan.params))


def _summary(plan: RunPlan, monitor: Monitor, reporter: Reporter, bag: str | None,
             stopped: bool) -> RunSummary | None:
    """The run's summary: of its bag (what ``neuroarm analyze`` reads), else of its samples."""
    from neuroarm_ros.bag.analysis import accepted_goals, load_run
    from neuroarm_ros.bag.errors import BagError
    from neuroarm_ros.bag.summary import summarize
    monitor.finish(stopped)
    arm = monitor.arm       # the run's model, loaded once (_monitor)
    ended = plan.duration is not None and monitor.finished
    run = None
    if bag and Path(bag).is_dir():
        try:
            run = load_run(bag, plan.namespace, sticks=False)
        except BagError as exc:
            reporter.line(f"neuroarm run: {exc}; the summary is of the run's own samples")
    if run is None:
        if not monitor.hand_samples:
            return None
        run = monitor.run_data()
    return summarize(accepted_goals(run, arm.reachable), arm, monitor.follower.criteria,
                     stopped=stopped, ended_by_duration=ended)


def _run_processes(plan: RunPlan, reporter: Reporter, stop: StopSignals,
                   parts: tuple[Child, ...] = (), zygote: Zygote | None = None) -> int:
    import time

    from rclpy.node import Node

    from neuroarm_ros.nodes.compose import make_executor
    env = child_env(plan.network)
    names = list(plan.nodes)
    if plan.record:
        if recorder_available():
            names.insert(0, RECORDER)
        else:
            reporter.line('neuroarm run: recorder not installed; running without recording')
            plan = plan._replace(record=False)      # the plant must not wait for it
    watchdog = Watchdog()
    children: list[Child] = []
    context = executor = node = monitor = None
    status = 0
    try:
        modules = [interface.node_info(name).module for name in names]
        specs = [(name, node_command(plan, name)) for name in names]
        if zygote is None:
            # forked from this process (rclpy, numba and the node modules imported once, for
            # all of them) before it starts rclpy itself
            preload(modules)
            phases.mark('run', 'preloaded')
            children = start_children(specs, env, reporter)
            phases.mark('run', 'forked')
        for child in children:
            watchdog.watch(child)
        if zygote is not None:
            # forked as soon as the zygote has preloaded, while this process makes its node
            zygote.request(specs, env)
        context = start_ros(plan.log_level)
        node = Node('neuroarm_run', namespace=plan.namespace, context=context)
        monitor = _monitor(node, plan, reporter)
        check_boundary(plan.network, reporter)
        executor = make_executor(context)
        executor.add_node(node)
        phases.mark('run', 'monitor')
        if zygote is not None:
            # forked by the zygote, which preloaded them while this process made its plan
            # and its own node (the plant's start gate waits for that node's subscriptions);
            # if the zygote cannot, they start as new interpreters (this process runs rclpy)
            children = (zygote.start_children(specs, env, reporter)
                        or start_children(specs, env, reporter, fork=False))
            phases.mark('run', 'forked')
            for child in children:
                watchdog.watch(child)
        started = time.monotonic()
        while not stop.signum and not monitor.complete():
            executor.spin_once(timeout_sec=0.05)
            status = (_failed_part(children, reporter)
                      or _failed_part(list(parts), reporter, nodes=False)
                      or _not_started(monitor, started, reporter))
            if status:
                break
        if not status:
            status = stop.exit_status()
    finally:
        phases.mark('run', 'stopping')
        stop_children(children)
        phases.mark('run', 'stopped')
        watchdog.close()
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.destroy_node()
        if context is not None:
            context.try_shutdown()
    if monitor is None:
        return status
    bag = plan.bag if RECORDER in names else None
    summary = _summary(plan, monitor, reporter, bag, bool(stop.signum))
    phases.mark('run', 'summary')
    return reporter.report_verdict(monitor.plant, bag, status, summary,
                                   monitor.real_time_factor())


def _run_in_process(plan: RunPlan, reporter: Reporter, stop: StopSignals,
                    parts: tuple[Child, ...] = ()) -> int:
    import time

    from rclpy.node import Node

    from neuroarm_ros.nodes import compose
    from neuroarm_ros.nodes.common import flush, StartupError
    for name in plan.nodes:
        compose.node_class(name)          # imported before the recorder starts
    recorder = None
    if plan.record:
        if recorder_available():
            recorder = Child(RECORDER, node_command(plan, RECORDER), child_env(plan.network),
                             reporter)
        else:
            reporter.line('neuroarm run: recorder not installed; running without recording')
    context = start_ros(plan.log_level)
    executor = compose.make_executor(context)
    nodes = []
    status = 0
    monitor = None
    try:
        node = Node('neuroarm_run', namespace=plan.namespace, context=context)
        nodes.append(node)
        monitor = _monitor(node, plan, reporter)
        check_boundary(plan.network, reporter)
        # the same overrides as the processes get (with the recorder only if it runs); each
        # node loads the arm of its own body_config / network_config
        recorded = plan._replace(record=recorder is not None)
        try:
            nodes += compose.build_in_process(
                plan.nodes, context, namespace=plan.namespace, params_file=plan.params,
                parameters={name: overrides(recorded, name) for name in plan.nodes})
        except StartupError as exc:
            reporter.line(f'neuroarm run: {exc}')
            return 2
        for node in nodes:
            executor.add_node(node)
        started = time.monotonic()
        watched = [*([recorder] if recorder is not None else []), *parts]
        while not stop.signum and not monitor.complete():
            executor.spin_once(timeout_sec=0.05)
            status = (_failed_part(watched, reporter, nodes=False)
                      or _not_started(monitor, started, reporter))
            if status:
                break
        if not status:
            status = stop.exit_status()
    finally:
        executor.shutdown(timeout_sec=1.0)
        for node in nodes:
            flush(node)            # the recorder (a process) takes their last messages
        for node in reversed(nodes):
            node.destroy_node()
        context.try_shutdown()
        if recorder is not None:
            stop_children([recorder])
    if monitor is None:
        return status
    bag = plan.bag if recorder is not None else None
    summary = _summary(plan, monitor, reporter, bag, bool(stop.signum))
    return reporter.report_verdict(monitor.plant, bag, status, summary,
                                   monitor.real_time_factor())


def _view_options(args: argparse.Namespace) -> list[str]:
    """The options of ``neuroarm run`` that are the view's: ``neuroarm view`` arguments."""
    out = [a for o in getattr(args, 'allow_origin', []) for a in ('--allow-origin', o)]
    if getattr(args, 'debug_client_publish', False):
        out.append('--debug-client-publish')
    return out


def _zygote(args: argparse.Namespace) -> Zygote | None:
    """The zygote of a run of processes (:class:`Zygote`), made before anything is checked.

    None in process, with ``NEUROARM_FORK=0``, or where it cannot be made: the nodes are then
    forked from this process after its own preload, or started as new interpreters.
    """
    if args.in_process or not can_fork():
        return None
    try:
        return Zygote(interface.node_info(name).module for name in (RECORDER, *NODES))
    except OSError:
        return None


def run(args: argparse.Namespace) -> int:
    """Run the graph; return the exit status (0 done, 1 failure, 2 bad arguments)."""
    zygote = _zygote(args)
    try:
        return _run(args, zygote)
    finally:
        if zygote is not None:
            zygote.close()


def _run(args: argparse.Namespace, zygote: Zygote | None) -> int:
    try:
        plan = plan_from_args(args)
    except UsageError as exc:
        print(f'neuroarm run: error: {exc}', file=sys.stderr)
        return 2
    phases.mark('run', 'planned')
    for note in net.apply(plan.network):
        print(f'neuroarm run: note: {note}', file=sys.stderr)
    if plan.record and not plan.bag and recorder_available():
        from neuroarm_ros.nodes.bag_recorder import default_bag_path
        plan = plan._replace(bag=str(default_bag_path()))    # to name it in the verdict
    reporter = Reporter(sys.stdout)
    domain, chosen = choose_domain(os.environ)
    reporter.line(f'neuroarm run: ROS_DOMAIN_ID={domain}'
                  + (' (chosen at random: ROS_DOMAIN_ID was not set)' if chosen else '')
                  + f'; to reach this graph from another shell: export ROS_DOMAIN_ID={domain}')
    reporter.line(f'neuroarm run: starting the graph ({plan.mode}'
                  + (', recording' if plan.record else '') + '); the status follows when '
                  'the plant steps')
    stop = StopSignals()
    view = None
    status = 1
    try:
        if plan.view:
            view = Child('view', [sys.executable, '-m', 'neuroarm_ros.cli.main', 'view',
                                  '--namespace', plan.namespace, *_view_options(args)],
                         child_env(), reporter)
        parts = (view,) if view is not None else ()
        if view is not None and not _view_ready(view):
            status = _failed_part([view], reporter, nodes=False) or 1
            return status
        if plan.in_process:
            status = _run_in_process(plan, reporter, stop, parts)
        else:
            status = _run_processes(plan, reporter, stop, parts, zygote)
        return status
    finally:
        if view is not None:
            stop_children([view])
        reporter.close()
        stop.restore()
        if stop.signum:
            print(f'neuroarm run: stopped ({signal.Signals(stop.signum).name})', flush=True)
        if plan.record and plan.bag and Path(plan.bag).is_dir() and status != 2:
            print(f'neuroarm run: bag {plan.bag} (neuroarm analyze {plan.bag})', flush=True)
