# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm run``: the arm graph, one process a node (or all in one with --in-process).

Starts ``plant``, ``posture_network``, ``motoneuron_network`` and ``goal_publisher`` (and the
``bag_recorder`` unless ``--no-record``) as ``python -m neuroarm_ros.nodes.<name>``, each in a
session (process group) of its own, in the environment of ``--network`` (localhost by
default: loopback and shared memory only; see :mod:`neuroarm_ros.network`), set in this
process too before rclpy starts. ``--nodes`` starts a part of the graph (the rest runs
elsewhere, e.g. on another host with ``--network subnet``). The run ends when
``--duration`` of simulation time has passed (the plant reports ``finished``), or, without
``--duration``, when a finite goal sequence is done; otherwise it runs until Ctrl-C or
SIGTERM. Stopping sends SIGINT to every child's process group, then
SIGKILL to what is left after 1.5 s; a watchdog process kills the groups if this process
dies without cleaning up. A child that exits on its own is reported and the run exits 1
(2 if it refused its parameters at start-up).

On a terminal one status line is kept up to date (simulation time, goal, hand error, loop
rate, missed deadlines); otherwise a line is printed per reach. At the end of every run, and
on Ctrl-C, the verdict (:mod:`neuroarm_ros.cli.verdict`) is printed: the bag, missed
deadlines per hop, stale events, the final error, joint-range breaches; a failed verdict
exits 3 (the exit statuses: :data:`~neuroarm_ros.cli.verdict.EXIT_CODES`, docs/TIMING.md).
"""

from __future__ import annotations

import argparse
import collections
import importlib
import importlib.util
import os
from pathlib import Path
import signal
import subprocess
import sys
import threading
import time
from typing import NamedTuple, TextIO

from neuroarm_ros import interface
from neuroarm_ros import network as net
from neuroarm_ros.cli.args import finite_float, one_line_errors, positive_float
from neuroarm_ros.cli.verdict import EXIT_STATUS_HELP, EXIT_VERDICT, summary_from_plant, verdict

__all__ = ['HELP', 'NODES', 'RECORDER', 'RunPlan', 'add_arguments', 'node_arguments',
           'overrides', 'plan_from_args', 'run']

HELP = 'run the arm graph: plant, networks, goal publisher and recorder'

#: The graph's nodes, in start order (the plant last, so the networks are listening).
NODES = interface.NODE_NAMES
RECORDER = interface.RECORDER

#: Seconds between SIGINT and SIGKILL when stopping the children.
STOP_GRACE = 1.5

_WATCHDOG = r"""
import os, signal, sys, time
groups = []
for line in sys.stdin:
    line = line.strip()
    if line.isdigit():
        groups.append(int(line))
for sig in (signal.SIGINT, signal.SIGKILL):
    for pgid in groups:
        try:
            os.killpg(pgid, sig)
        except OSError:
            pass
    if sig == signal.SIGINT:
        time.sleep(1.0)
"""


class UsageError(ValueError):
    """A bad argument that argparse cannot see (a goal out of reach, a bad goals file)."""


class RunPlan(NamedTuple):
    """What to start, from the command line."""

    mode: str
    namespace: str
    params: str | None
    goal: tuple[float, float] | None
    goals_file: str | None
    duration: float | None
    in_process: bool
    record: bool
    bag: str | None
    log_level: str
    network: net.Network = net.DEFAULT_NETWORK
    nodes: tuple[str, ...] = NODES
    view: bool = False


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


def _check_params_file(path: str) -> dict:
    """Refuse a --params file that rcl could not parse (one line, before any node starts).

    Returns the model config files it names (``body_config``, ``network_config``).

    Raises:
        UsageError: not YAML, or not ``node: {ros__parameters: {name: value}}`` sections.
    """
    import yaml
    try:
        doc = yaml.safe_load(Path(path).read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f'--params {path}: cannot read it: {exc}') from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        where = f' (line {mark.line + 1})' if mark is not None else ''
        raise UsageError(f'--params {path}: not valid YAML{where}: '
                         f'{getattr(exc, "problem", None) or exc}') from None
    if not isinstance(doc, dict) or not doc:
        raise UsageError(f'--params {path}: expected node sections, e.g. '
                         '"plant: {ros__parameters: {duration: 5.0}}"')
    for node, section in doc.items():
        params = section.get('ros__parameters') if isinstance(section, dict) else None
        if not isinstance(params, dict):
            raise UsageError(f'--params {path}: section {node!r} needs a ros__parameters '
                             'mapping of parameter names to values')
    return {key: params[key] for params in (s['ros__parameters'] for s in doc.values())
            for key in ('body_config', 'network_config') if params.get(key)}


def _load_arm(configs: dict):
    """The model the nodes will load (the shipped config, or the files --params names)."""
    from neuroarm_ros.model import load_arm
    try:
        return load_arm(body=configs.get('body_config'), network=configs.get('network_config'))
    except (OSError, ValueError) as exc:
        raise UsageError(f'--params: {exc}') from None


def plan_from_args(args: argparse.Namespace) -> RunPlan:
    """Check what argparse could not (goals against the workspace) and build the plan.

    Raises:
        UsageError: an unreachable goal or a bad goals file.
    """
    from neuroarm_ros.nodes.common import StartupError
    from neuroarm_ros.nodes.goal_publisher import load_goals
    from neuroarm_ros.nodes.pacing import realtime_refusal
    configs = _check_params_file(args.params) if args.params is not None else {}
    arm = _load_arm(configs)
    refusal = realtime_refusal(args.mode, arm)
    if refusal:
        raise UsageError(refusal)
    goal = None
    if args.goal is not None:
        try:
            arm.check_goal(args.goal)
        except ValueError as exc:
            raise UsageError(f'--goal: {exc}') from None
        goal = (float(args.goal[0]), float(args.goal[1]))
    if args.goals is not None:
        try:
            load_goals(args.goals, arm)
        except StartupError as exc:
            raise UsageError(f'--goals: {exc}') from None
    try:
        network = net.network_from_args(args)
    except net.NetworkError as exc:
        raise UsageError(str(exc)) from None
    bag = args.bag
    if bag is not None and not args.no_record and Path(bag).exists():
        raise UsageError(f'--bag {bag}: exists already; a bag is never overwritten, give a new '
                         'path')
    if bag is None and not args.no_record:
        from neuroarm_ros.nodes.bag_recorder import default_bag_path
        bag = str(default_bag_path())    # chosen here, so the run can say where it is
    return RunPlan(args.mode, args.namespace, args.params, goal, args.goals, args.duration,
                   args.in_process, not args.no_record, bag, args.log_level, network,
                   tuple(getattr(args, 'nodes', NODES)), bool(getattr(args, 'view', False)))


def overrides(plan: RunPlan, name: str) -> dict[str, object]:
    """The parameters ``plan`` sets on node ``name`` (:func:`interface.run_overrides`)."""
    return interface.run_overrides(
        name, mode=plan.mode, duration=plan.duration, goal=plan.goal,
        goals_file=plan.goals_file, bag=plan.bag, record=plan.record, view=plan.view)


def _param_text(value: object) -> str:
    """A parameter value as ``-p name:=value`` spells it (floats exactly, by repr)."""
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(repr(v) for v in value) + ']'
    if isinstance(value, float):
        return repr(value)
    return str(value)


def node_arguments(plan: RunPlan, name: str) -> list[str]:
    """The ``--ros-args`` of node ``name`` for ``plan``."""
    argv = ['--ros-args', '-r', f'__ns:={plan.namespace}']
    if plan.params:
        argv += ['--params-file', plan.params]
    for key, value in overrides(plan, name).items():
        argv += ['-p', f'{key}:={_param_text(value)}']
    return argv


# --- output -------------------------------------------------------------------------------
class Reporter:
    """The live status line on a terminal, a line per reach otherwise."""

    def __init__(self, stream: TextIO):
        """Write to ``stream``; a status line only if it is a terminal."""
        self.stream = stream
        self.tty = stream.isatty()
        self._lock = threading.Lock()
        self._status = ''

    def line(self, text: str) -> None:
        """Write ``text`` above the status line, then redraw the status."""
        with self._lock:
            if self.tty and self._status:
                self.stream.write('\r\033[K')
            self.stream.write(text + '\n')
            if self.tty and self._status:
                self.stream.write(self._status)
            self.stream.flush()

    def status(self, text: str) -> None:
        """Replace the status line (terminal only)."""
        if not self.tty:
            return
        with self._lock:
            self._status = text
            self.stream.write('\r\033[K' + text)
            self.stream.flush()

    def close(self) -> None:
        """End the status line."""
        with self._lock:
            if self.tty and self._status:
                self.stream.write('\n')
                self.stream.flush()
            self._status = ''


class Monitor:
    """Follows the graph's diagnostics: status, reach outcomes, the end of the run."""

    def __init__(self, node, plan: RunPlan, reporter: Reporter):
        """Subscribe ``node`` to ``diagnostics``."""
        from diagnostic_msgs.msg import DiagnosticArray

        from neuroarm_ros.nodes.qos import DIAGNOSTICS_QOS
        self.plan = plan
        self.reporter = reporter
        self.plant: dict[str, str] = {}
        self.reaches = 0
        self.failed_reaches = 0
        self.finished = False
        self.done = False
        node.create_subscription(DiagnosticArray, 'diagnostics', self._on_diagnostics,
                                 DIAGNOSTICS_QOS)

    def _on_diagnostics(self, msg) -> None:
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            name = status.name.rsplit('/', 1)[-1]
            if name == 'plant':
                self.plant = values
                if values.get('finished') == 'True':
                    self.finished = True
                if values.get('diverged') == 'True':
                    self.reporter.line(f'neuroarm run: plant: {status.message}')
                self.reporter.status(self.status_line())
            elif name == 'goal_publisher':
                count = int(values.get('reaches', '0'))
                if count > self.reaches and 'last_reach' in values:
                    self.reaches = count
                    self.failed_reaches = int(values.get('timed_out', '0'))
                    self.reporter.line(values['last_reach'])
                if values.get('done') == 'True':
                    self.done = True

    def status_line(self) -> str:
        """``t 12.34 s | goal (0.45, 0.20) | error 3.2 mm | 200.0 Hz | late 0``."""
        p = self.plant
        text = f't {float(p.get("sim_time_s", "0")):8.2f} s'
        if 'goal_x_m' in p:
            text += (f' | goal ({float(p["goal_x_m"]):.2f}, {float(p["goal_z_m"]):.2f})'
                     f' | error {float(p["hand_error_m"]) * 1e3:6.1f} mm')
        text += (f' | {float(p.get("rate_hz", "0")):6.1f} Hz'
                 f' | missed {p.get("missed_deadlines", 0)}')
        if p.get('stale') == 'True':
            text += ' | STALE'
        if p.get('paused') == 'True':
            text += ' | paused'
        return text

    def complete(self) -> bool:
        """Whether the run is over: duration reached, or a finite sequence done (no view)."""
        if self.plan.duration is not None:
            return self.finished
        return self.done and not self.plan.view


# --- processes ----------------------------------------------------------------------------
class Child:
    """A node process in a session of its own; its output relayed line by line."""

    def __init__(self, name: str, argv: list[str], env: dict, reporter: Reporter):
        """Start ``argv``."""
        self.name = name
        self.proc = subprocess.Popen(
            argv, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, start_new_session=True, text=True, bufsize=1)
        self.tail: collections.deque[str] = collections.deque(maxlen=20)
        self._reporter = reporter
        self._thread = threading.Thread(target=self._relay, daemon=True)
        self._thread.start()

    def _relay(self) -> None:
        for line in self.proc.stdout:
            line = line.rstrip('\n')
            self.tail.append(line)
            self._reporter.line(f'[{self.name}] {line}')

    @property
    def pgid(self) -> int:
        """The process group (= pid, a session leader)."""
        return self.proc.pid

    def signal(self, sig: int) -> None:
        """Signal the child's whole process group."""
        try:
            os.killpg(self.pgid, sig)
        except OSError:
            pass

    def join_output(self) -> None:
        """Wait for the relay of the child's last lines."""
        self._thread.join(timeout=0.5)


def _child_env(network: net.Network = net.DEFAULT_NETWORK) -> dict:
    env = net.environment(network).applied_to(os.environ)
    env['PYTHONUNBUFFERED'] = '1'
    root = str(Path(__file__).resolve().parents[2])
    env['PYTHONPATH'] = root + (os.pathsep + env['PYTHONPATH'] if env.get('PYTHONPATH') else '')
    return env


def _check_boundary(plan: RunPlan, reporter: Reporter) -> None:
    """Warn if, in localhost mode, this process has a socket bound beyond loopback.

    Checked once its first node exists. The children share its environment; a socket on
    another address means the Fast DDS profile did not take (a user's configuration, a
    damaged profile file).
    """
    if plan.network.mode != 'localhost':
        return
    try:
        outside = net.non_loopback(net.bound_sockets(os.getpid()))
    except OSError:
        return
    if outside:
        shown = ', '.join(f'{s.address}:{s.port}' for s in outside[:3])
        reporter.line(f'neuroarm run: warning: sockets bound beyond loopback ({shown}): '
                      'the graph may be reachable from other hosts (see SECURITY.md)')


def _recorder_available() -> bool:
    return importlib.util.find_spec(interface.RECORDER_NODE.module) is not None


class _Stop:
    """Records SIGINT / SIGTERM instead of raising."""

    def __init__(self):
        self.signum = 0
        self._old = {}
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._old[sig] = signal.signal(sig, self._handler)

    def _handler(self, signum, _frame) -> None:
        self.signum = signum

    def restore(self) -> None:
        for sig, handler in self._old.items():
            signal.signal(sig, handler)


def _exit_status(stop: _Stop, monitor: Monitor) -> int:
    if stop.signum:
        return 128 + stop.signum
    return 0


def _report_verdict(monitor: Monitor | None, bag: str | None, reporter: Reporter,
                    status: int) -> int:
    """Print the verdict of the run from the plant's last diagnostics; the exit status."""
    if monitor is None or not monitor.plant:
        reporter.line('neuroarm run: no diagnostics from the plant: no verdict')
        return status
    result = verdict(summary_from_plant(monitor.plant), bag)
    for line in result.lines:
        reporter.line(f'neuroarm run: {line}')
    if not result.ok and status == 0:
        return EXIT_VERDICT
    return status


def _start_ros(log_level: str):
    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions
    context = Context()
    rclpy.init(args=['--ros-args', '--log-level', log_level], context=context,
               signal_handler_options=SignalHandlerOptions.NO)
    return context


def _run_processes(plan: RunPlan, reporter: Reporter, stop: _Stop) -> int:
    from rclpy.node import Node

    from neuroarm_ros.nodes.common import make_executor
    env = _child_env(plan.network)
    names = list(plan.nodes)
    if plan.record:
        if _recorder_available():
            names.insert(0, RECORDER)
        else:
            reporter.line('neuroarm run: recorder not installed; running without recording')
            plan = plan._replace(record=False)      # the plant must not wait for it
    watchdog = subprocess.Popen([sys.executable, '-c', _WATCHDOG], stdin=subprocess.PIPE,
                                text=True, start_new_session=True)
    children: list[Child] = []
    context = _start_ros(plan.log_level)
    node = Node('neuroarm_run', namespace=plan.namespace, context=context)
    monitor = Monitor(node, plan, reporter)
    _check_boundary(plan, reporter)
    executor = make_executor(context)
    executor.add_node(node)
    status = 0
    try:
        for name in names:
            argv = [sys.executable, '-m', interface.node_info(name).module,
                    *node_arguments(plan, name), '--log-level', plan.log_level]
            child = Child(name, argv, env, reporter)
            children.append(child)
            watchdog.stdin.write(f'{child.pgid}\n')
            watchdog.stdin.flush()
        while not stop.signum and not monitor.complete():
            executor.spin_once(timeout_sec=0.05)
            dead = [c for c in children if c.proc.poll() is not None]
            if dead:
                child = dead[0]
                child.join_output()
                code = child.proc.returncode
                last = child.tail[-1] if child.tail else ''
                reporter.line(f'neuroarm run: {child.name} exited with status {code}'
                              + (f': {last}' if last else ''))
                status = 2 if code == 2 else 1
                break
        if not status:
            status = _exit_status(stop, monitor)
    finally:
        _stop_children(children)
        watchdog.stdin.close()
        watchdog.wait(timeout=3.0)
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        context.try_shutdown()
    if not status and monitor.failed_reaches:
        reporter.line(f'neuroarm run: {monitor.failed_reaches} of {monitor.reaches} reaches '
                      'timed out')
    return _report_verdict(monitor, plan.bag if RECORDER in names else None, reporter, status)


def _stop_children(children: list[Child]) -> None:
    """SIGINT to every group, SIGKILL after STOP_GRACE to what is left."""
    live = [c for c in children if c.proc.poll() is None]
    for child in live:
        child.signal(signal.SIGINT)
    deadline = time.monotonic() + STOP_GRACE
    for child in live:
        try:
            child.proc.wait(timeout=max(deadline - time.monotonic(), 0.01))
        except subprocess.TimeoutExpired:
            pass
    for child in children:
        if child.proc.poll() is None:
            child.signal(signal.SIGKILL)
            child.proc.wait(timeout=1.0)
        else:
            child.signal(signal.SIGKILL)   # grandchildren, if any
        child.join_output()


def _run_in_process(plan: RunPlan, reporter: Reporter, stop: _Stop) -> int:
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from neuroarm_ros.nodes.common import make_executor, StartupError
    classes = {}
    for name in plan.nodes:
        info = interface.node_info(name)
        classes[name] = getattr(importlib.import_module(info.module), info.cls)
    recorder = None
    if plan.record:
        if _recorder_available():
            argv = [sys.executable, '-m', interface.RECORDER_NODE.module,
                    *node_arguments(plan, RECORDER), '--log-level', plan.log_level]
            recorder = Child(RECORDER, argv, _child_env(plan.network), reporter)
        else:
            reporter.line('neuroarm run: recorder not installed; running without recording')
    context = _start_ros(plan.log_level)
    executor = make_executor(context)
    nodes = []
    status = 0
    monitor = None
    try:
        node = Node('neuroarm_run', namespace=plan.namespace, context=context)
        nodes.append(node)
        monitor = Monitor(node, plan, reporter)
        _check_boundary(plan, reporter)
        for name in plan.nodes:
            argv = ['--ros-args']
            if plan.params:
                argv += ['--params-file', plan.params]
            # the same overrides as the processes get (with the recorder only if it runs)
            values = overrides(plan._replace(record=recorder is not None), name)
            params = [Parameter(key, value=value) for key, value in values.items()]
            try:
                # Each node loads the arm of its own body_config / network_config.
                nodes.append(classes[name](None, context=context, namespace=plan.namespace,
                                           cli_args=argv, parameter_overrides=params))
            except StartupError as exc:
                reporter.line(f'neuroarm run: {name}: {exc}')
                return 2
        for node in nodes:
            executor.add_node(node)
        while not stop.signum and not monitor.complete():
            executor.spin_once(timeout_sec=0.05)
            if recorder is not None and recorder.proc.poll() is not None:
                reporter.line(f'neuroarm run: {RECORDER} exited with status '
                              f'{recorder.proc.returncode}')
                status = 1
                break
        if not status:
            status = _exit_status(stop, monitor)
    finally:
        executor.shutdown(timeout_sec=1.0)
        for node in reversed(nodes):
            node.destroy_node()
        context.try_shutdown()
        if recorder is not None:
            _stop_children([recorder])
    return _report_verdict(monitor, plan.bag if recorder is not None else None, reporter,
                           status)


def run(args: argparse.Namespace) -> int:
    """Run the graph; return the exit status (0 done, 1 failure, 2 bad arguments)."""
    try:
        plan = plan_from_args(args)
    except UsageError as exc:
        print(f'neuroarm run: error: {exc}', file=sys.stderr)
        return 2
    for note in net.apply(plan.network):
        print(f'neuroarm run: note: {note}', file=sys.stderr)
    if plan.record and not plan.bag and _recorder_available():
        from neuroarm_ros.nodes.bag_recorder import default_bag_path
        plan = plan._replace(bag=str(default_bag_path()))    # to name it in the verdict
    reporter = Reporter(sys.stdout)
    domain = os.environ.get('ROS_DOMAIN_ID') or '0'
    reporter.line(f'neuroarm run: ROS_DOMAIN_ID={domain}; to reach this graph from another '
                  f'shell: export ROS_DOMAIN_ID={domain}')
    reporter.line(f'neuroarm run: starting the graph ({plan.mode}'
                  + (', recording' if plan.record else '') + '); the status follows when '
                  'the plant steps')
    stop = _Stop()
    view = None
    status = 1
    try:
        if plan.view:
            view = Child('view', [sys.executable, '-m', 'neuroarm_ros.cli.main', 'view',
                                  '--namespace', plan.namespace], _child_env(), reporter)
        if plan.in_process:
            status = _run_in_process(plan, reporter, stop)
        else:
            status = _run_processes(plan, reporter, stop)
        return status
    finally:
        if view is not None:
            _stop_children([view])
        reporter.close()
        stop.restore()
        if stop.signum:
            print(f'neuroarm run: stopped ({signal.Signals(stop.signum).name})', flush=True)
        if plan.record and plan.bag and Path(plan.bag).is_dir() and status != 2:
            print(f'neuroarm run: bag {plan.bag} (neuroarm analyze {plan.bag})', flush=True)
