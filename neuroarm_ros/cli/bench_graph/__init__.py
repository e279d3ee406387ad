# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench graph``: timing of the node graph, realtime and lockstep.

Realtime: the four nodes as processes on the default goal sequence (looping). After a
warm-up the plant is reset (its timing statistics restart with it), then for ``--seconds`` of
wall time the plant's own measurements are taken from its diagnostics: achieved tick rate,
timer period jitter p50/p99/max, the latency p50/p99 of each network (wall time from
publishing joint_states j to the arrival of the network's output of tick j + a, the first
that uses it: ``latency`` the motoneuron network's, ``latency_posture`` the posture
network's), missed deadlines per hop
(docs/TIMING.md "Realtime"), the run's real-time factor, stale events; and the CPU time of
every process (/proc), in % of one core, and their sum for the arm. Lockstep: the
real-time factor of a ``--lockstep-duration`` reach as processes and with all nodes in this
process (``--no-lockstep``: realtime only).

``--arms N``: N graphs side by side in realtime, in namespaces /arm1 ... /armN (as
``neuroarm run --namespace`` puts them), on this process's ROS domain, each with its recorder
under ``--record`` and each measured from its own plant; the figures per arm and their
totals. ``--load``: a CPU-bound process (:class:`CpuLoad`) pinned to one core
(``--load-cpu``) for the realtime measurement; ``--load unpinned``: free to run on any core,
as an ordinary busy process is (a harder load: it competes with every node).

Targets: 200 Hz +- 0.5 %, jitter p99 <= 1 ms, latency p99 of each network <= 2.5 ms, no
missed deadline, <= 50 % of one core an arm (its processes together), lockstep real-time
factor >= 3 multi-process; each arm is held to them.

``--across-hosts`` (root): the realtime measurement with the plant in one network namespace
and the networks and goal publisher in another ("two hosts", :mod:`neuroarm_ros.netns`),
``--network subnet`` between them, and ``--link-delay`` ms of ``tc netem`` delay each way
on the veth link. Two of the loop's three hops (plant -> posture network, motoneuron
network -> plant) cross the link; with each hop shorter than a tick (5 ms) no command is
late, and realtime computes what lockstep does.
The parts: :mod:`.runner` starts and measures the graphs, :mod:`.load` is ``--load``'s
process, :mod:`.hosts` is ``--across-hosts``, :mod:`.report` holds the targets and prints;
this module is the command (its options and :func:`run`).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import threading

from neuroarm_ros.cli.args import (nonnegative_float, nonnegative_int, positive_float,
                                   positive_int)
from neuroarm_ros.cli.bench_graph import hosts, runner
from neuroarm_ros.cli.bench_graph.load import CpuLoad
from neuroarm_ros.cli.bench_graph.report import one_arm, report, TARGETS
from neuroarm_ros.cli.bench_graph.runner import arm_namespaces

__all__ = ['add_arguments', 'arm_namespaces', 'CpuLoad', 'HELP', 'main', 'run', 'TARGETS']

HELP = 'timing of the node graph: rate, jitter, loop latency, lockstep real-time factor'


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
    parser.add_argument('--params', metavar='FILE', default=None,
                        help='ros__parameters YAML for the nodes, as neuroarm run --params '
                        '(e.g. realtime_priority)')
    parser.add_argument('--record', action='store_true',
                        help='run the bag recorder too (into a temporary bag), to measure '
                             'what recording costs the loop')
    parser.add_argument('--skip-realtime', action='store_true', help=argparse.SUPPRESS)
    parser.add_argument('--no-lockstep', action='store_true',
                        help='realtime only, no lockstep runs')
    parser.add_argument('--arms', type=positive_int, default=1, metavar='N',
                        help='N graphs side by side in realtime, in namespaces /arm1 ... /armN '
                             '(default 1, in /), on one ROS domain, each measured from its '
                             "own plant; the lockstep runs are one graph's")
    parser.add_argument('--load', nargs='?', const='pinned', default=None,
                        choices=('pinned', 'unpinned'),
                        help='run a CPU-bound process (a Python busy loop, the niceness of '
                             'this process) during the realtime measurement: pinned to one '
                             'core (--load or --load pinned), or free to run on any core '
                             '(--load unpinned, as an ordinary busy process is)')
    parser.add_argument('--load-cpu', type=nonnegative_int, default=None, metavar='CPU',
                        help='the core of --load (default: the first this process may use)')
    parser.add_argument('--across-hosts', action='store_true',
                        help='realtime only, the plant and the networks in two network '
                             'namespaces joined by veth (needs root; --network subnet '
                             'between them, 203.0.113.0/24)')
    parser.add_argument('--link-delay', type=nonnegative_float, default=2.0, metavar='MS',
                        help='with --across-hosts: tc netem delay of the link, each way '
                             '(default 2 ms)')
    parser.add_argument('--plant-side-of', metavar='ADDR', help=argparse.SUPPRESS)


def _load_cpu(args) -> int:
    """The core of ``--load``: ``--load-cpu``, else the first this process may run on.

    Raises:
        _Usage: a core this process may not run on.
    """
    allowed = sorted(os.sched_getaffinity(0))
    cpu = allowed[0] if args.load_cpu is None else args.load_cpu
    if cpu not in allowed:
        raise _Usage(f'--load-cpu {cpu}: this process runs on CPUs '
                     f'{", ".join(map(str, allowed))}')
    return cpu


class _Usage(ValueError):
    """A combination of options that cannot be measured."""


def _check_options(args) -> None:
    if getattr(args, 'across_hosts', False) and (args.arms != 1 or args.load):
        raise _Usage('--across-hosts measures one arm without --load')


def _terminate(signum, _frame) -> None:
    raise SystemExit(128 + signum)


def run(args: argparse.Namespace) -> int:
    """Measure; print a table or one JSON object; 0 (targets are reported, not enforced)."""
    import signal
    from neuroarm_ros import network
    plant_side = getattr(args, 'plant_side_of', None)
    setting = (network.Network('subnet', (plant_side,)) if plant_side
               else network.DEFAULT_NETWORK)
    try:
        _check_options(args)
        load_cpu = _load_cpu(args) if args.load == 'pinned' else None
    except _Usage as exc:
        print(f'neuroarm bench graph: error: {exc}', file=sys.stderr)
        return 2
    for note in network.apply(setting):
        print(f'neuroarm bench graph: note: {note}', file=sys.stderr)

    def log(text: str) -> None:
        if not args.json:
            print(text, file=sys.stderr, flush=True)

    if plant_side:      # inside the plant's namespace of --across-hosts
        try:
            result = one_arm(runner.realtime(args.seconds, args.executor, log, None,
                                             ('plant',), setting))
        except RuntimeError as exc:
            print(f'neuroarm bench graph: {exc}', file=sys.stderr)
            return 1
        print(json.dumps(result, sort_keys=True))
        return 0

    result: dict = {'executor': args.executor, 'seconds': args.seconds,
                    'lockstep_duration': args.lockstep_duration, 'record': args.record,
                    'cpus': os.cpu_count(), 'load_average': os.getloadavg()[0],
                    'load': {'on': False}}
    namespaces = arm_namespaces(args.arms)
    scratch = tempfile.TemporaryDirectory(prefix='neuroarm-bench-') if args.record else None
    if scratch:
        bags = [os.path.join(scratch.name, 'realtime' + ns.replace('/', '-').rstrip('-'))
                for ns in namespaces]
        lockstep_bag = os.path.join(scratch.name, 'lockstep')
    else:
        bags, lockstep_bag = None, None
    # SIGTERM ends the bench as Ctrl-C does: through the clean-up below, no process left
    sigterm = (signal.signal(signal.SIGTERM, _terminate)
               if threading.current_thread() is threading.main_thread() else None)
    try:
        if getattr(args, 'across_hosts', False):
            result.update(hosts.across_hosts(args, log))
            result.pop('lockstep_duration')
            return report(args, result)
        if not args.skip_realtime:
            if args.load:
                with CpuLoad(load_cpu) as load:
                    where = 'any CPU' if load_cpu is None else f'CPU {load_cpu}'
                    log(f'load: a CPU-bound process (pid {load.pid}) on {where}')
                    measured = runner.realtime(args.seconds, args.executor, log, bags,
                                               namespaces=namespaces, params=args.params)
                result['load'] = load.report()
            else:
                measured = runner.realtime(args.seconds, args.executor, log, bags,
                                           namespaces=namespaces, params=args.params)
            result.update(one_arm(measured))
        if args.no_lockstep:
            result.pop('lockstep_duration')
        else:
            log('lockstep: multi-process ...')
            result['lockstep_rtf'] = runner.lockstep_processes(
                args.lockstep_duration, args.executor, log, lockstep_bag)
            log('lockstep: in-process ...')
            result['lockstep_rtf_in_process'] = runner.lockstep_in_process(
                args.lockstep_duration, args.executor)
    except hosts.Refused as exc:
        print(f'neuroarm bench graph: refused: {exc}', file=sys.stderr)
        return 2
    except RuntimeError as exc:
        print(f'neuroarm bench graph: {exc}', file=sys.stderr)
        return 1
    finally:
        if sigterm is not None:
            signal.signal(signal.SIGTERM, sigterm)
        if scratch is not None:
            scratch.cleanup()
    return report(args, result)


def main() -> int:   # pragma: no cover - for running without the lead's bench dispatcher
    """``neuroarm bench graph`` from its own argv (``python -m``); its exit status."""
    parser = argparse.ArgumentParser(prog='neuroarm bench graph', description=HELP)
    add_arguments(parser)
    return run(parser.parse_args())
