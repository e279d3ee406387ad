# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench graph``: timing of the node graph, realtime and lockstep.

Realtime: the four nodes as processes on the default goal sequence (looping). After a
warm-up the plant is reset (its timing statistics restart with it), then for ``--seconds`` of
wall time the plant's own measurements are taken from its diagnostics: achieved tick rate,
timer period jitter p50/p99/max, loop latency p50/p99 (wall time from publishing
joint_states k to the arrival of the motor command stamped t_k), missed deadlines per hop
(docs/TIMING.md "Realtime"), the run's real-time factor, stale events; and the CPU time of
every process (/proc). Lockstep: the real-time factor of a
``--lockstep-duration`` reach as processes and with all nodes in this process.

Targets: 200 Hz +- 0.5 %, jitter p99 <= 1 ms, latency p99 <= 5 ms, no missed deadline,
lockstep real-time factor >= 2 multi-process.

``--across-hosts`` (root): the realtime measurement with the plant in one network namespace
and the networks and goal publisher in another ("two hosts", :mod:`neuroarm_ros.netns`),
``--network subnet`` between them, and ``--link-delay`` ms of ``tc netem`` delay each way
on the veth link. Two of the loop's three hops (plant -> posture network, motoneuron
network -> plant) cross the link; with each hop shorter than a tick (5 ms) no command is
late, and realtime computes what lockstep does.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import sys
import tempfile
import threading
import time

from neuroarm_ros.cli.args import nonnegative_float, positive_float
from neuroarm_ros.cli.verdict import summary_from_plant

__all__ = ['add_arguments', 'HELP', 'run', 'TARGETS']

HELP = 'timing of the node graph: rate, jitter, loop latency, lockstep real-time factor'

TARGETS = {'rate_hz': (199.0, 201.0), 'jitter_p99_ms': 1.0, 'latency_p99_ms': 5.0,
           'missed_deadlines': 0, 'lockstep_rtf': 2.0}

_CLK_TCK = os.sysconf('SC_CLK_TCK')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``neuroarm bench graph``."""
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--seconds', type=positive_float, default=30.0, metavar='S',
                        help='wall seconds of the realtime measurement (default 30)')
    parser.add_argument('--lockstep-duration', type=positive_float, default=10.0, metavar='S',
                        help='simulation seconds of each lockstep run (default 10)')
    parser.add_argument('--executor', choices=('single', 'events'),
                        default=os.environ.get('NEUROARM_EXECUTOR', 'events'),
                        help='executor of the node processes (default: events, rclpy '
                             'EventsExecutor; single: SingleThreadedExecutor)')
    parser.add_argument('--record', action='store_true',
                        help='run the bag recorder too (into a temporary bag), to measure '
                             'what recording costs the loop')
    parser.add_argument('--skip-realtime', action='store_true', help=argparse.SUPPRESS)
    parser.add_argument('--across-hosts', action='store_true',
                        help='realtime only, the plant and the networks in two network '
                             'namespaces joined by veth (needs root; --network subnet '
                             'between them, 203.0.113.0/24)')
    parser.add_argument('--link-delay', type=nonnegative_float, default=2.0, metavar='MS',
                        help='with --across-hosts: tc netem delay of the link, each way '
                             '(default 2 ms)')
    parser.add_argument('--plant-side-of', metavar='ADDR', help=argparse.SUPPRESS)


def _cpu_seconds(pid: int) -> float:
    try:
        fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    except OSError:
        return float('nan')
    return (int(fields[11]) + int(fields[12])) / _CLK_TCK


class _Graph:
    """The node processes plus a local node following the plant's diagnostics."""

    def __init__(self, mode: str, executor: str, duration: float | None, log,
                 bag: str | None = None, nodes: tuple[str, ...] | None = None, network=None):
        from rclpy.node import Node

        from neuroarm_ros import network as net
        from neuroarm_ros.cli import run as runmod
        from neuroarm_ros.nodes.common import make_executor
        self._runmod = runmod
        network = network or net.DEFAULT_NETWORK
        plan = runmod.RunPlan(mode, '/', None, None, None, duration, False, bag is not None,
                              bag, 'error', network)
        env = runmod._child_env(network)
        env['NEUROARM_EXECUTOR'] = executor
        self.children = []
        self.reporter = runmod.Reporter(open(os.devnull, 'w'))
        names = ((runmod.RECORDER,) if bag is not None else ()) + tuple(
            nodes if nodes is not None else runmod.NODES)
        for name in names:
            argv = [sys.executable, '-m', f'neuroarm_ros.nodes.{name}',
                    *runmod.node_arguments(plan, name), '--log-level', 'error']
            if name == 'goal_publisher':
                argv += ['-p', 'loop:=true']
            self.children.append(runmod.Child(name, argv, env, self.reporter))
        self.context = runmod._start_ros('error')
        self.node = Node('neuroarm_bench', context=self.context)
        self.executor = make_executor(self.context)
        self.executor.add_node(self.node)
        self.plant: dict[str, str] = {}
        self.plant_wall = 0.0
        self.finished_wall = 0.0
        self.first: tuple[float, float] | None = None     # (wall, sim) of first tick seen
        self.log = log
        from diagnostic_msgs.msg import DiagnosticArray

        from neuroarm_ros.nodes.qos import DIAGNOSTICS_QOS
        self.node.create_subscription(DiagnosticArray, 'diagnostics', self._on_diag,
                                      DIAGNOSTICS_QOS)

    def _on_diag(self, msg) -> None:
        now = time.monotonic()
        for status in msg.status:
            if status.name.rsplit('/', 1)[-1] != 'plant':
                continue
            values = {kv.key: kv.value for kv in status.values}
            self.plant = values
            self.plant_wall = now
            if self.first is None and int(values.get('tick', '0')) > 0:
                self.first = (now, float(values['sim_time_s']))
            if values.get('finished') == 'True' and not self.finished_wall:
                self.finished_wall = now

    def spin(self, seconds: float, until=None) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)
            for child in self.children:
                if child.proc.poll() is not None:
                    raise RuntimeError(f'{child.name} exited with status '
                                       f'{child.proc.returncode}: {"; ".join(child.tail)}')
            if until is not None and until():
                return

    def reset(self) -> None:
        from std_srvs.srv import Trigger
        client = self.node.create_client(Trigger, 'reset')
        if not client.wait_for_service(timeout_sec=10.0):
            raise RuntimeError('plant reset service not available')
        future = client.call_async(Trigger.Request())
        self.executor.spin_until_future_complete(future, timeout_sec=5.0)
        if not future.done():
            raise RuntimeError('plant reset did not answer')

    def cpu(self) -> dict[str, float]:
        return {c.name: _cpu_seconds(c.proc.pid) for c in self.children}

    def close(self) -> None:
        self._runmod._stop_children(self.children)
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.context.try_shutdown()


def _realtime(seconds: float, executor: str, log, bag: str | None = None,
              nodes: tuple[str, ...] | None = None, network=None) -> dict:
    graph = _Graph('realtime', executor, None, log, bag, nodes, network)
    try:
        graph.spin(30.0, until=lambda: int(graph.plant.get('tick', '0')) > 200)
        if not graph.plant:
            raise RuntimeError('no diagnostics from the plant within 30 s')
        graph.spin(1.0)
        graph.reset()
        start_wall = time.monotonic()
        cpu0 = graph.cpu()
        log(f'realtime: measuring {seconds:g} s ...')
        graph.spin(seconds)
        cpu1 = graph.cpu()
        wall = time.monotonic() - start_wall
        # the next periodic status covers the whole window since the reset
        seen = graph.plant_wall
        graph.spin(2.0, until=lambda: graph.plant_wall > seen)
        p = graph.plant
        summary = summary_from_plant(p)
        ticks = int(p['tick'])
        elapsed = wall + (graph.plant_wall - start_wall - wall)
        return {
            'rate_hz': ticks / elapsed,
            'jitter_p50_ms': float(p['jitter_p50_ms']),
            'jitter_p99_ms': float(p['jitter_p99_ms']),
            'jitter_max_ms': float(p['jitter_max_ms']),
            'latency_p50_ms': float(p['latency_p50_ms']),
            'latency_p99_ms': float(p['latency_p99_ms']),
            'late_commands': int(p['late_commands']),
            'missed_deadlines': summary.missed_deadlines,
            'missed_deadlines_per_hop': summary.missed,
            'real_time_factor': summary.real_time_factor,
            'stale_events': summary.stale_events,
            'cpu_percent': {name: 100.0 * (cpu1[name] - cpu0[name]) / wall for name in cpu0},
        }
    finally:
        graph.close()


def _lockstep_processes(duration: float, executor: str, log, bag: str | None = None) -> float:
    graph = _Graph('lockstep', executor, duration, log, bag)
    try:
        graph.spin(duration * 20 + 30.0, until=lambda: graph.finished_wall > 0)
        if not graph.finished_wall:
            raise RuntimeError('lockstep run did not finish')
        return float(graph.plant['sim_time_s']) / float(graph.plant['wall_since_first_step_s'])
    finally:
        graph.close()


def _lockstep_in_process(duration: float, executor: str) -> float:
    import rclpy
    from rclpy.context import Context
    from rclpy.parameter import Parameter

    from neuroarm_ros.model import load_arm
    from neuroarm_ros.nodes.goal_publisher import GoalPublisher
    from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork
    from neuroarm_ros.nodes.plant import Plant
    from neuroarm_ros.nodes.posture_network import PostureNetwork
    context = Context()
    rclpy.init(context=context, args=['--ros-args', '--log-level', 'error'])
    if executor == 'events':
        from rclpy.experimental import EventsExecutor
        ex = EventsExecutor(context=context)
    else:
        from rclpy.executors import SingleThreadedExecutor
        ex = SingleThreadedExecutor(context=context)
    arm = load_arm()
    mode = [Parameter('mode', value='lockstep')]
    nodes = [PostureNetwork(arm, context=context, parameter_overrides=mode),
             MotoneuronNetwork(arm, context=context, parameter_overrides=mode),
             GoalPublisher(arm, context=context, parameter_overrides=mode),
             Plant(arm, context=context, parameter_overrides=mode + [
                 Parameter('duration', value=float(duration))])]
    plant = nodes[-1]
    for node in nodes:
        ex.add_node(node)
    start = None
    try:
        deadline = time.monotonic() + duration * 20 + 30.0
        while not plant.finished_sim and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
            if start is None and plant.k > 0:
                start = (time.monotonic(), plant.t_ns * 1e-9)
        if not plant.finished_sim or start is None:
            raise RuntimeError('in-process lockstep run did not finish')
        return (duration - start[1]) / (time.monotonic() - start[0])
    finally:
        ex.shutdown(timeout_sec=1.0)
        for node in nodes:
            node.destroy_node()
        context.try_shutdown()


#: The nodes on the second "host" of --across-hosts.
_REMOTE_NODES = 'posture_network,motoneuron_network,goal_publisher'


def _across_hosts(args, log) -> dict:
    """The realtime measurement of the graph split over two namespaces; see the docstring."""
    import subprocess
    from neuroarm_ros import netns
    reason = netns.unavailable_reason()
    if reason is not None:
        raise _Refused(f'--across-hosts {reason}')
    params = tempfile.NamedTemporaryFile('w', suffix='.yaml', prefix='neuroarm-bench-')
    params.write('goal_publisher:\n  ros__parameters:\n    loop: true\n')
    params.flush()
    env = dict(os.environ, NEUROARM_EXECUTOR=args.executor, PYTHONUNBUFFERED='1')
    with params, netns.linked_namespaces('203.0.113.1', '203.0.113.2',
                                         delay_ms=args.link_delay or None) as link:
        log(f'across hosts: {link.ns_a} (plant, {link.addr_a}) <-> {link.ns_b} (networks, '
            f'{link.addr_b}), netem delay {args.link_delay:g} ms each way')
        remote = netns.popen(link.ns_b, [
            sys.executable, '-m', 'neuroarm_ros.cli.main', 'run', '--network', 'subnet',
            '--peers', link.addr_a, '--nodes', _REMOTE_NODES, '--no-record', '--params',
            params.name, '--log-level', 'error'], env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        try:
            inner = netns.popen(link.ns_a, [
                sys.executable, '-m', 'neuroarm_ros.cli.bench_graph', '--json',
                '--seconds', str(args.seconds), '--executor', args.executor,
                '--plant-side-of', link.addr_b], env=env, stdout=subprocess.PIPE,
                stderr=subprocess.PIPE, text=True)
            try:
                out, err = inner.communicate(timeout=args.seconds + 120)
            except subprocess.TimeoutExpired:
                inner.kill()
                raise RuntimeError('the plant side did not finish') from None
        finally:
            remote.terminate()
            try:
                remote.wait(timeout=5)
            except subprocess.TimeoutExpired:
                remote.kill()
    if inner.returncode != 0 or not out.strip():
        last = (err.strip().splitlines() or ['no output'])[-1]
        raise RuntimeError(f'plant side exited {inner.returncode}: {last}')
    result = json.loads(out.strip().splitlines()[-1])
    result['link_delay_ms'] = args.link_delay
    result['hops_across_link'] = 2
    # the loop latency is three hops, two of them across the link: what is left per hop
    result['per_hop_latency_p99_ms'] = result['latency_p99_ms'] / 3
    result['per_hop_processing_p50_ms'] = (result['latency_p50_ms'] - 2 * args.link_delay) / 3
    return result


class _Refused(RuntimeError):
    """The measurement cannot run here (e.g. not root for network namespaces)."""


def _meets(result: dict) -> dict:
    lo, hi = TARGETS['rate_hz']
    meets = {}
    if 'rate_hz' in result:
        meets.update(
            rate_hz=lo <= result['rate_hz'] <= hi,
            jitter_p99_ms=result['jitter_p99_ms'] <= TARGETS['jitter_p99_ms'],
            latency_p99_ms=result['latency_p99_ms'] <= TARGETS['latency_p99_ms'],
            missed_deadlines=result['missed_deadlines'] <= TARGETS['missed_deadlines'])
    if 'lockstep_rtf' in result:
        meets['lockstep_rtf'] = result['lockstep_rtf'] >= TARGETS['lockstep_rtf']
    return meets


def run(args: argparse.Namespace) -> int:
    """Measure; print a table or one JSON object; 0 (targets are reported, not enforced)."""
    from neuroarm_ros import network
    plant_side = getattr(args, 'plant_side_of', None)
    setting = (network.Network('subnet', (plant_side,)) if plant_side
               else network.DEFAULT_NETWORK)
    for note in network.apply(setting):
        print(f'neuroarm bench graph: note: {note}', file=sys.stderr)

    def log(text: str) -> None:
        if not args.json:
            print(text, file=sys.stderr, flush=True)

    if plant_side:      # inside the plant's namespace of --across-hosts
        try:
            result = _realtime(args.seconds, args.executor, log, None, ('plant',), setting)
        except RuntimeError as exc:
            print(f'neuroarm bench graph: {exc}', file=sys.stderr)
            return 1
        print(json.dumps(result, sort_keys=True))
        return 0

    result: dict = {'executor': args.executor, 'seconds': args.seconds,
                    'lockstep_duration': args.lockstep_duration, 'record': args.record,
                    'cpus': os.cpu_count(), 'load_average': os.getloadavg()[0]}
    scratch = tempfile.TemporaryDirectory(prefix='neuroarm-bench-') if args.record else None
    bags = (os.path.join(scratch.name, 'realtime'), os.path.join(scratch.name, 'lockstep')) \
        if scratch else (None, None)
    try:
        if getattr(args, 'across_hosts', False):
            result.update(_across_hosts(args, log))
            result.pop('lockstep_duration')
            return _report(args, result)
        if not args.skip_realtime:
            result.update(_realtime(args.seconds, args.executor, log, bags[0]))
        log('lockstep: multi-process ...')
        result['lockstep_rtf'] = _lockstep_processes(args.lockstep_duration, args.executor,
                                                     log, bags[1])
        log('lockstep: in-process ...')
        result['lockstep_rtf_in_process'] = _lockstep_in_process(args.lockstep_duration,
                                                                 args.executor)
    except _Refused as exc:
        print(f'neuroarm bench graph: refused: {exc}', file=sys.stderr)
        return 2
    except RuntimeError as exc:
        print(f'neuroarm bench graph: {exc}', file=sys.stderr)
        return 1
    finally:
        if scratch is not None:
            scratch.cleanup()
    return _report(args, result)


def _report(args, result: dict) -> int:
    """Print the table (or JSON) of ``result``; 0."""
    result['meets_targets'] = _meets(result)
    if args.json:
        print(json.dumps(result, sort_keys=True))
        return 0
    rows = [(k, v) for k, v in result.items()
            if k not in ('cpu_percent', 'meets_targets', 'missed_deadlines_per_hop')]
    for key, value in rows:
        print(f'{key:26s} {value:.4g}' if isinstance(value, float) else f'{key:26s} {value}')
    for hop, count in result.get('missed_deadlines_per_hop', {}).items():
        print(f'missed {hop:19s} {count}')
    for name, pct in result.get('cpu_percent', {}).items():
        print(f'cpu {name:22s} {pct:.1f} %')
    missed = [k for k, ok in result['meets_targets'].items() if not ok]
    print('targets met' if not missed else f'targets missed: {", ".join(missed)}')
    return 0


def _main() -> int:   # pragma: no cover - for running without the lead's bench dispatcher
    parser = argparse.ArgumentParser(prog='neuroarm bench graph', description=HELP)
    add_arguments(parser)
    return run(parser.parse_args())


if __name__ == '__main__':   # pragma: no cover
    threading.current_thread().name = 'bench'
    sys.exit(_main())
