# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench``: speed benchmarks (targets live here, not in unit tests).

``bench reference`` times the coupled reference solver; ``bench sweep`` (in
:mod:`neuroarm_ros.cli.bench_sweep`) the sweep and fit engine; ``bench graph`` (in
:mod:`neuroarm_ros.cli.bench_graph`) times the node graph; ``bench determinism`` (in
:mod:`neuroarm_ros.cli.bench_determinism`) counts lockstep runs under chaos that differ from
the pipeline; ``bench startup`` (in :mod:`neuroarm_ros.cli.bench_startup`) times how
``neuroarm run`` starts and stops.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np

from neuroarm_ros.cli.args import nonnegative_float, positive_float, positive_int
from neuroarm_ros.model.delays import PATHS

__all__ = ['HELP', 'add_arguments', 'run']

HELP = ('benchmarks: reference (the coupled solver), sweep (neuroarm sweep and fit), graph '
        '(the ROS 2 node graph), determinism (lockstep under chaos against the pipeline) and '
        'startup (how fast neuroarm run starts and stops)')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the benchmarks as sub-verbs."""
    sub = parser.add_subparsers(dest='bench', metavar='BENCH')
    sub.required = True
    ref = sub.add_parser('reference', help='sim-seconds per wall-second of the reference solver',
                         description='Times one reach and a batch of reaches to random '
                                     'reachable goals with the coupled RK4 solver.')
    ref.add_argument('--duration', type=positive_float, default=3.0, metavar='S',
                     help='simulated time of each reach, s (default 3)')
    ref.add_argument('--batch', type=positive_int, default=1000, metavar='N',
                     help='reaches in the batch (default 1000)')
    ref.add_argument('--solver', choices=('compiled', 'numpy'), default=None,
                     help='integrator (default: compiled where numba is installed)')
    ref.add_argument('--threads', type=positive_int, default=None, metavar='N',
                     help='threads of the compiled batch (default: every core)')
    ref.add_argument('--repeat', type=positive_int, default=3, metavar='N',
                     help='repetitions of the single reach (and of the one-thread batch it '
                          'is compared with); the best is reported (default 3)')
    for path in PATHS:
        ref.add_argument(f'--{path}-delay', type=nonnegative_float, default=None, metavar='S',
                         help=f'{path} loop delay of every reach, s, a multiple of dt '
                              '(default: config/network.yaml)')
    ref.add_argument('--json', action='store_true', help='print one JSON object')
    from neuroarm_ros.cli import bench_sweep
    swp = sub.add_parser('sweep', help='throughput, scaling and memory of neuroarm sweep / fit',
                         description=bench_sweep.__doc__.splitlines()[0])
    bench_sweep.add_arguments(swp)
    graph = sub.add_parser('graph', help='rate, jitter, latency and lockstep speed of the graph')
    try:
        from neuroarm_ros.cli import bench_graph
    except ImportError as exc:  # rclpy missing: say so when used
        graph.set_defaults(_unavailable=str(exc))
    else:
        bench_graph.add_arguments(graph)
    determinism = sub.add_parser(
        'determinism', help='lockstep under chaos, run after run: how many differ from the '
        'pipeline', description='Runs lockstep graphs under chaos mode (NEUROARM_CHAOS) through '
        'a goal sequence with pauses and a reset, on a ROS domain reserved for them, and '
        'counts the runs not equal to simulate_pipeline to 1e-9 (goal: none). Exit 0 if none '
        'differed, 1 otherwise.')
    from neuroarm_ros.cli import bench_determinism
    bench_determinism.add_arguments(determinism)
    startup = sub.add_parser('startup', help='start and stop latency of neuroarm run',
                             description='Times neuroarm run from the command to the first '
                                         'step and from the last tick to the exit.')
    from neuroarm_ros.cli import bench_startup
    bench_startup.add_arguments(startup)


def bench_reference(duration: float, batch: int, repeat: int, solver: str | None = None,
                    threads: int | None = None, delays: dict | None = None) -> dict:
    """Measure the reference solver; return the figures as a dict.

    The compiled solver is compiled (or loaded from numba's cache) by a warm-up reach
    before timing; ``compile_s`` reports how long that took. ``delays``: loop delays in s
    by path name (model.delays.PATHS); a path not given takes the config's.
    """
    from neuroarm_ros.model import compiled, load_arm
    from neuroarm_ros.model.criteria import random_goals
    from neuroarm_ros.model.delays import LoopDelays
    from neuroarm_ros.model.reference import resolve_solver
    solver = resolve_solver(solver or 'auto')
    arm = load_arm()
    seconds = dict(zip(PATHS, arm.delays.seconds(arm.dt)))
    seconds.update({p: s for p, s in (delays or {}).items() if s is not None})
    loop = LoopDelays.from_seconds(arm.dt, **seconds)
    goals = random_goals(arm, batch)
    previous = compiled.threads()
    if solver == 'compiled' and threads is not None:
        compiled.set_threads(threads)
    try:
        return _measure(arm, goals, duration, repeat, solver, loop)
    finally:
        compiled.set_threads(previous)


def _time_single(arm, duration: float, repeat: int, solver: str, delays,
                 clock=time.perf_counter, stride: int = 1) -> float:
    """The best of ``repeat`` times of one reach by ``clock``, s (every stride-th step kept)."""
    from neuroarm_ros.model.reference import simulate
    best = math.inf
    for _ in range(repeat):
        t0 = clock()
        simulate(arm, (0.55, 0.0), duration, stride=stride, solver=solver, delays=delays)
        best = min(best, clock() - t0)
    return best


def _final_only(arm, duration: float) -> int:
    """The stride that keeps only the first and the last state of a reach."""
    return max(int(round(duration / arm.dt)), 1)


def _time_batch(arm, goals: np.ndarray, duration: float, solver: str, delays,
                clock=time.perf_counter):
    """(time s by ``clock``, reaches that stayed finite) of the batch."""
    from neuroarm_ros.model.reference import simulate_batch
    t0 = clock()
    traj = simulate_batch(arm, goals, duration, stride=_final_only(arm, duration),
                          solver=solver, delays=delays)
    return clock() - t0, int(np.isfinite(traj.hand[-1]).all(axis=-1).sum())


def _measure(arm, goals: np.ndarray, duration: float, repeat: int, solver: str,
             delays) -> dict:
    from neuroarm_ros.model import backend, compiled
    from neuroarm_ros.model.reference import simulate, simulate_batch
    batch = len(goals)
    t0 = time.perf_counter()
    if solver == 'compiled':    # every block width, on one thread and on the pool
        backend.warm_up(arm, steps=False, batch=True)
    simulate(arm, (0.55, 0.0), arm.dt, solver=solver, delays=delays)
    simulate_batch(arm, goals[:compiled.LANES], arm.dt, solver=solver, delays=delays)
    warm = time.perf_counter() - t0
    best = _time_single(arm, duration, repeat, solver, delays)
    batch_wall, finite = _time_batch(arm, goals, duration, solver, delays)
    threads = compiled.threads() if solver == 'compiled' else 1
    # A single reach against a reach of the batch, both on one thread, in CPU time (what
    # other processes on the machine take does not count), and the same work: the batch
    # keeps only each reach's first and last state, so the single reach does too (its full
    # record, every step with y, hand and F, is reported apart).
    # Each the best of its tries, taken in turns so that both see the same load: a turn is
    # one batch, then ``repeat`` singles (the first reach after a batch runs slower: the
    # batch's threads still spin on the process's CPU time, and its data fill the caches).
    compiled.set_threads(1)
    try:
        single_cpu = recorded_cpu = batch_cpu = math.inf
        for _ in range(repeat):
            batch_cpu = min(batch_cpu, _time_batch(arm, goals, duration, solver, delays,
                                                   time.process_time)[0])
            single_cpu = min(single_cpu, _time_single(arm, duration, repeat, solver, delays,
                                                      time.process_time,
                                                      _final_only(arm, duration)))
            recorded_cpu = min(recorded_cpu, _time_single(arm, duration, repeat, solver,
                                                          delays, time.process_time))
    finally:
        compiled.set_threads(threads)
    return {
        'solver': solver,
        'duration_s': duration,
        'delays_s': list(delays.seconds(arm.dt)),
        'single_wall_s': best,
        'single_rtf': duration / best,
        'batch': batch,
        'batch_threads': threads,
        'batch_wall_s': batch_wall,
        'batch_rtf': batch * duration / batch_wall,
        'batch_finite': finite,
        'single_1thread_cpu_s': single_cpu,
        'batch_1thread_reach_cpu_s': batch_cpu / batch,
        'single_over_batch_reach': single_cpu * batch / batch_cpu,
        'single_recorded_1thread_cpu_s': recorded_cpu,
        'single_recorded_over_batch_reach': recorded_cpu * batch / batch_cpu,
        'compile_s': warm,
        'cpu_count': os.cpu_count(),
    }


def run(args: argparse.Namespace) -> int:
    """Run the chosen benchmark."""
    if args.bench == 'determinism':
        from neuroarm_ros.cli import bench_determinism
        return bench_determinism.run(args)
    if args.bench == 'sweep':
        from neuroarm_ros.cli import bench_sweep
        return bench_sweep.run(args)
    if args.bench == 'graph':
        if getattr(args, '_unavailable', None):
            print(f'neuroarm bench graph: unavailable: {args._unavailable}')
            return 1
        from neuroarm_ros.cli import bench_graph
        return bench_graph.run(args)
    if args.bench == 'startup':
        if getattr(args, '_unavailable', None):
            print(f'neuroarm bench startup: unavailable: {args._unavailable}')
            return 1
        from neuroarm_ros.cli import bench_startup
        return bench_startup.run(args)
    from neuroarm_ros.model import ModelError
    try:
        result = bench_reference(args.duration, args.batch, args.repeat, args.solver,
                                 args.threads,
                                 {p: getattr(args, f'{p}_delay') for p in PATHS})
    except ModelError as exc:
        print(f'neuroarm bench reference: error: {exc}', file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result))
        return 0
    print(f'solver: {result["solver"]} (warm-up {result["compile_s"]:.1f} s)\n'
          f'single reach: {result["duration_s"]:g} s simulated in '
          f'{result["single_wall_s"] * 1e3:.1f} ms -> {result["single_rtf"]:.1f}x real time\n'
          f'batch: {result["batch"]} reaches x {result["duration_s"]:g} s in '
          f'{result["batch_wall_s"]:.2f} s on {result["batch_threads"]} thread(s) -> '
          f'{result["batch_rtf"]:.0f}x real time in aggregate '
          f'({result["batch_finite"]} finite)\n'
          f'one thread, CPU time: single reach {result["single_1thread_cpu_s"] * 1e3:.1f} ms, '
          f'batch {result["batch_1thread_reach_cpu_s"] * 1e3:.2f} ms a reach -> the single '
          f'{result["single_over_batch_reach"]:.1f}x (both keeping the last state; the single '
          f'recording every step: {result["single_recorded_over_batch_reach"]:.1f}x)\n'
          f'loop delays: afferent, internal, efferent '
          f'{", ".join(f"{d * 1e3:g}" for d in result["delays_s"])} ms')
    return 0
