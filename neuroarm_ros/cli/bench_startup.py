# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench startup``: how long ``neuroarm run`` takes to start and to stop.

Each run is ``neuroarm run --goal 0.4 0.2 --duration D`` started as a user starts it (a
process of its own, in this process's ROS domain and network), watched by a node in this
process that follows the plant's diagnostics as ``neuroarm run`` does
(:class:`~neuroarm_ros.cli.monitor.Monitor`). Per run, in wall seconds:

- ``start``: from starting the command to the plant's first step (the earliest arrival of a
  plant status less its ``wall_since_first_step_s``);
- ``stop``: from the plant's last tick (the first step plus ``wall_since_first_step_s`` of
  its ``finished`` status) to the command's exit;
- ``wall``: from starting the command to its exit;
- ``cpu``: the CPU time (user + system) of the command and every process it waited for,
  which a loaded machine stretches less than it stretches the wall times.

A run of which the bench's node saw no plant status (discovery missed it: a short run on a
loaded machine) has no start and stop figures and is counted as ``unseen``. A run whose
verdict failed (exit status 3: a realtime run that missed deadlines) counts; any
other failure ends the bench (status 1).

The median of ``--runs`` (default 5) runs of each case is reported, the cases being lockstep
and realtime as processes, without recording, and a recorded lockstep reach
(``--record-duration``, default 3 s). Targets: start <= 1.5 s, stop <= 0.5 s, the recorded
3 s lockstep reach <= 3 s wall.

``--phases``: where the time goes. Each run writes its phases (:mod:`neuroarm_ros.phases`:
the run's imports and plan, the zygote's preload, each node's construction, the plant's
start gate and first step, each process's stop, flush and exit) and the bench reports, per
case, the median of each phase's time since the command started.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time

from neuroarm_ros import phases
from neuroarm_ros.cli.args import positive_float, positive_int

__all__ = ['add_arguments', 'HELP', 'run', 'TARGETS']

HELP = 'start and stop latency of neuroarm run (median of several runs)'

#: s: from the command to the first step, from the last tick to the exit, a recorded reach.
TARGETS = {'start_s': 1.5, 'stop_s': 0.5, 'recorded_wall_s': 3.0}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``neuroarm bench startup``."""
    parser.add_argument('--runs', type=positive_int, default=5, metavar='N',
                        help='runs of each case; the median is reported (default 5)')
    parser.add_argument('--duration', type=positive_float, default=1.0, metavar='S',
                        help='simulation seconds of the unrecorded runs (default 1)')
    parser.add_argument('--record-duration', type=positive_float, default=3.0, metavar='S',
                        help='simulation seconds of the recorded lockstep run (default 3)')
    parser.add_argument('--cases', default='lockstep,realtime,recorded', metavar='CASE,...',
                        help='of lockstep, realtime, recorded, in_process (default: the '
                             'first three)')
    parser.add_argument('--tree', action='append', default=None, metavar='DIR',
                        help='time the neuroarm_ros of this checkout (repeatable: the trees '
                             'are run interleaved, to compare two commits under the same load; '
                             'default: this one)')
    parser.add_argument('--phases', action='store_true',
                        help='also report when each phase of start and stop was reached '
                             '(median seconds since the command started)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


class _Probe:
    """A node in this process following the plant's diagnostics."""

    def __init__(self):
        from rclpy.node import Node

        from neuroarm_ros.cli.reporter import Reporter
        from neuroarm_ros.cli.run_plan import RunPlan
        from neuroarm_ros.cli.supervisor import start_ros
        from neuroarm_ros.nodes.compose import make_executor
        self._devnull = open(os.devnull, 'w')
        self._reporter = Reporter(self._devnull)
        self._plan = RunPlan('lockstep', '/', None, None, None, None, False, False, None,
                             'error')
        self.context = start_ros('error')
        self.node = Node('neuroarm_bench_startup', context=self.context)
        self.executor = make_executor(self.context)
        self.executor.add_node(self.node)
        self.monitor = None
        self.first_step = self.last_tick = self._seen = self._finished_since = 0.0

    def arm(self) -> None:
        """Forget the last run: a new monitor (its subscription stays the node's)."""
        from neuroarm_ros.cli.monitor import Monitor
        if self.monitor is not None:
            for sub in list(self.node.subscriptions):
                self.node.destroy_subscription(sub)
        self.monitor = Monitor(self.node, self._plan, self._reporter)
        self.first_step = self.last_tick = self._seen = self._finished_since = 0.0

    def spin_once(self) -> None:
        """Spin; from each new plant status, the first step's and the last tick's wall time.

        A status says how long ago (its ``wall_since_first_step_s``) the first step was: the
        earliest arrival less that is the first step (a status delivered late only gives a
        later one). The last tick is the first step plus the least age of a ``finished``
        status (the first of them is published with the last tick).
        """
        self.executor.spin_once(timeout_sec=0.01)
        plant, arrived = self.monitor.plant, self.monitor.plant_time
        if plant is None or arrived == self._seen:
            return
        self._seen = arrived
        since = plant.wall_since_first_step_s
        if since != since:          # NaN: not stepped yet
            return
        first = arrived - since
        self.first_step = min(self.first_step or first, first)
        if plant.finished:
            self._finished_since = min(self._finished_since or since, since)
        if self._finished_since:
            self.last_tick = self.first_step + self._finished_since

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.context.try_shutdown()
        self._devnull.close()


def _argv(case: str, duration: float, record_duration: float, bag: str) -> list[str]:
    mode = 'realtime' if case == 'realtime' else 'lockstep'
    argv = [sys.executable, '-m', 'neuroarm_ros.cli.main', 'run', '--mode', mode,
            '--goal', '0.4', '0.2']
    if case == 'recorded':
        return argv + ['--duration', repr(record_duration), '--bag', bag]
    argv += ['--duration', repr(duration), '--no-record']
    if case == 'in_process':
        argv.append('--in-process')
    return argv


def _one(probe: _Probe, argv: list[str], timeout: float, tree: str | None,
         phases_file: str | None = None) -> dict:
    probe.arm()
    env = dict(os.environ)
    if phases_file is not None:
        env[phases.ENV] = phases_file
    if tree is not None:
        # that checkout's neuroarm run puts itself on its own Fast DDS profile
        from neuroarm_ros import network as net
        for key in net.USER_FASTDDS_ENV:
            env.pop(key, None)
        env[net.RANGE_ENV] = 'LOCALHOST'
        env['PYTHONPATH'] = tree + (os.pathsep + env['PYTHONPATH'] if env.get('PYTHONPATH')
                                    else '')
    cpu0 = _children_cpu()
    start = time.monotonic()
    # in the tree: ``python -m`` puts the working directory first on the path
    proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, env=env, cwd=tree)
    try:
        while proc.poll() is None and time.monotonic() - start < timeout:
            probe.spin_once()
        end = time.monotonic()
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)       # its verdict says where it stood
            try:
                proc.wait(timeout=20.0)
            except subprocess.TimeoutExpired:
                proc.kill()
        out = proc.communicate()[0].decode(errors='replace')
    where = f' ({tree})' if tree else ''
    if end - start >= timeout:
        tail = ' | '.join(out.strip().splitlines()[-6:])
        raise RuntimeError(f'{" ".join(argv[2:])}{where}: no exit after {timeout:g} s: {tail}')
    for _ in range(20):            # a last status may still be in flight
        if probe.first_step and probe.last_tick:
            break
        probe.spin_once()
    if proc.returncode not in (0, 3):      # 3: a failed verdict (late ticks), timed all the same
        tail = out.strip().splitlines()[-1:] or ['']
        raise RuntimeError(f'{" ".join(argv[2:])}{where}: exit status {proc.returncode}: '
                           f'{tail[0]}')
    figures = {'wall_s': end - start, 'cpu_s': _children_cpu() - cpu0,
               'start_s': probe.first_step - start if probe.first_step else float('nan'),
               'stop_s': end - probe.last_tick if probe.last_tick else float('nan')}
    if phases_file is not None:
        figures['phases'] = _phases(phases_file, start, end)
    return figures


def _phases(path: str, start: float, end: float) -> dict[str, float]:
    """``who phase`` -> s since ``start`` (its first mark), and ``exit`` (the command's)."""
    out: dict[str, float] = {}
    for mark in phases.read(path):
        out.setdefault(f'{mark.who} {mark.phase}', mark.t - start)
    out['bench exited'] = end - start
    try:
        os.unlink(path)
    except OSError:
        pass
    return out


def _children_cpu() -> float:
    """User + system seconds of the waited-for children (a run and what it waited for)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _median(runs: list[dict], key: str) -> float:
    """The median of the runs that have the figure (the bench's node may miss a short run)."""
    values = [r[key] for r in runs if r[key] == r[key]]
    return statistics.median(values) if values else float('nan')


def measure(cases: list[str], runs: int, duration: float, record_duration: float,
            log=lambda text: None, trees: list[str] | None = None,
            with_phases: bool = False) -> dict:
    """Run each case ``runs`` times, interleaved; the medians and every run's figures.

    With ``trees``, each case in each checkout, interleaved; the results are keyed
    ``case@tree`` then. With ``with_phases``, each case's ``phases``: the median time of
    each phase since the command started (``who phase`` -> s).
    """
    probe = _Probe()
    tmp = tempfile.mkdtemp(prefix='neuroarm_bench_startup_')
    keys = [(case, tree, case if not trees or len(trees) < 2 else f'{case}@{tree}')
            for case in cases for tree in (trees or [None])]
    results: dict[str, list[dict]] = {key: [] for _, _, key in keys}
    try:
        for i in range(runs):
            for case, tree, key in keys:
                bag = os.path.join(tmp, f'{case}_{i}')
                timeout = 60.0 + 20.0 * max(duration, record_duration)
                figures = _one(probe, _argv(case, duration, record_duration, bag), timeout,
                               tree, os.path.join(tmp, 'phases') if with_phases else None)
                log(f'{key} run {i + 1}: start {figures["start_s"]:.2f} s, stop '
                    f'{figures["stop_s"]:.2f} s, wall {figures["wall_s"]:.2f} s, CPU '
                    f'{figures["cpu_s"]:.2f} s')
                results[key].append(figures)
                shutil.rmtree(bag, ignore_errors=True)
    finally:
        probe.close()
        shutil.rmtree(tmp, ignore_errors=True)
    out: dict = {'runs': runs, 'duration_s': duration, 'record_duration_s': record_duration,
                 'cpu_count': os.cpu_count(), 'load_average': os.getloadavg()[0]}
    for case, figures in results.items():
        out[case] = {key: _median(figures, key)
                     for key in ('start_s', 'stop_s', 'wall_s', 'cpu_s')}
        out[case]['each'] = figures
        out[case]['unseen'] = sum(1 for r in figures if r['start_s'] != r['start_s'])
        if with_phases:
            keys = {k for r in figures for k in r.get('phases', {})}
            medians = {k: statistics.median(r['phases'][k] for r in figures
                                            if k in r.get('phases', {})) for k in keys}
            out[case]['phases'] = dict(sorted(medians.items(), key=lambda kv: kv[1]))
    return out


def _meets(result: dict) -> dict:
    meets = {}
    for key, r in result.items():
        if not isinstance(r, dict) or 'each' not in r:
            continue
        meets[f'{key} start'] = r['start_s'] <= TARGETS['start_s']
        meets[f'{key} stop'] = r['stop_s'] <= TARGETS['stop_s']
        if key.split('@')[0] == 'recorded':
            meets[f'{key} wall'] = r['wall_s'] <= TARGETS['recorded_wall_s']
    return meets


def run(args: argparse.Namespace) -> int:
    """Measure; print a table (or JSON); 0 (the figures are the result, not a verdict)."""
    cases = [c.strip() for c in args.cases.split(',') if c.strip()]
    unknown = [c for c in cases if c not in ('lockstep', 'realtime', 'recorded', 'in_process')]
    if unknown or not cases:
        print(f'neuroarm bench startup: error: --cases {args.cases!r}: cases are lockstep, '
              'realtime, recorded, in_process', file=sys.stderr)
        return 2
    log = (lambda text: None) if args.json else (lambda text: print(text, flush=True))
    try:
        trees = [os.path.abspath(t) for t in args.tree] if args.tree else None
        result = measure(cases, args.runs, args.duration, args.record_duration, log, trees,
                         with_phases=args.phases)
    except RuntimeError as exc:
        print(f'neuroarm bench startup: error: {exc}', file=sys.stderr)
        return 1
    result['meets'] = _meets(result)
    if args.json:
        print(json.dumps(result))
        return 0
    print(f'median of {args.runs} runs (load average {result["load_average"]:.1f} on '
          f'{result["cpu_count"]} cores):')
    cases_run = [k for k in result if isinstance(result[k], dict) and 'each' in result[k]]
    for case in cases_run:
        r = result[case]
        print(f'  {case:10s} start {r["start_s"]:5.2f} s  stop {r["stop_s"]:5.2f} s  '
              f'wall {r["wall_s"]:5.2f} s  CPU {r["cpu_s"]:5.2f} s')
    for case in (c for c in cases_run if result[c].get('phases')):
        print(f'phases of {case} (median s since the command started):')
        for key, value in result[case]['phases'].items():
            print(f'  {value:6.3f}  {key}')
    print(f'targets: start <= {TARGETS["start_s"]} s, stop <= {TARGETS["stop_s"]} s, the '
          f'recorded {args.record_duration:g} s lockstep reach <= '
          f'{TARGETS["recorded_wall_s"]} s wall; met: '
          + ', '.join(k for k, v in result['meets'].items() if v))
    return 0
