# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bench``: speed benchmarks (targets live here, not in unit tests).

``bench reference`` times the coupled reference solver; ``bench graph`` (in
:mod:`neuroarm_ros.cli.bench_graph`) times the node graph.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np

from neuroarm_ros.cli.args import positive_float, positive_int

__all__ = ['HELP', 'add_arguments', 'run']

HELP = 'benchmarks: reference (the coupled solver) and graph (the ROS 2 node graph)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the two benchmarks as sub-verbs."""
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
                     help='single-reach repetitions; the best is reported (default 3)')
    ref.add_argument('--json', action='store_true', help='print one JSON object')
    graph = sub.add_parser('graph', help='rate, jitter, latency and lockstep speed of the graph')
    try:
        from neuroarm_ros.cli import bench_graph
    except ImportError as exc:  # rclpy missing: say so when used
        graph.set_defaults(_unavailable=str(exc))
    else:
        bench_graph.add_arguments(graph)


def bench_reference(duration: float, batch: int, repeat: int, solver: str | None = None,
                    threads: int | None = None) -> dict:
    """Measure the reference solver; return the figures as a dict.

    The compiled solver is compiled (or loaded from numba's cache) by a warm-up reach
    before timing; ``compile_s`` reports how long that took.
    """
    from neuroarm_ros.model import compiled, load_arm
    from neuroarm_ros.model.criteria import random_goals
    from neuroarm_ros.model.reference import resolve_solver
    solver = resolve_solver(solver or 'auto')
    arm = load_arm()
    goals = random_goals(arm, batch)
    previous = compiled.threads()
    if solver == 'compiled' and threads is not None:
        compiled.set_threads(threads)
    try:
        return _measure(arm, goals, duration, repeat, solver)
    finally:
        compiled.set_threads(previous)


def _measure(arm, goals: np.ndarray, duration: float, repeat: int, solver: str) -> dict:
    from neuroarm_ros.model import compiled
    from neuroarm_ros.model.reference import simulate, simulate_batch
    batch = len(goals)
    t0 = time.perf_counter()
    simulate(arm, (0.55, 0.0), arm.dt, solver=solver)
    simulate_batch(arm, goals[:compiled.LANES], arm.dt, solver=solver)
    warm = time.perf_counter() - t0
    single = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        simulate(arm, (0.55, 0.0), duration, solver=solver)
        single.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    traj = simulate_batch(arm, goals, duration, stride=int(round(duration / arm.dt)),
                          solver=solver)
    batch_wall = time.perf_counter() - t0
    best = min(single)
    return {
        'solver': solver,
        'duration_s': duration,
        'single_wall_s': best,
        'single_rtf': duration / best,
        'batch': batch,
        'batch_threads': compiled.threads() if solver == 'compiled' else 1,
        'batch_wall_s': batch_wall,
        'batch_rtf': batch * duration / batch_wall,
        'batch_finite': int(np.isfinite(traj.hand[-1]).all(axis=-1).sum()),
        'compile_s': warm,
        'cpu_count': os.cpu_count(),
    }


def run(args: argparse.Namespace) -> int:
    """Run the chosen benchmark."""
    if args.bench == 'graph':
        if getattr(args, '_unavailable', None):
            print(f'neuroarm bench graph: unavailable: {args._unavailable}')
            return 1
        from neuroarm_ros.cli import bench_graph
        return bench_graph.run(args)
    from neuroarm_ros.model import ModelError
    try:
        result = bench_reference(args.duration, args.batch, args.repeat, args.solver,
                                 args.threads)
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
          f'({result["batch_finite"]} finite)')
    return 0
