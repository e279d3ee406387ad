# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm reference``: one reach with the coupled RK4 solver, metrics and an optional CSV.

The loop delays default to config/network.yaml and can be set per path
(``--afferent-delay`` etc.); ``--ablate gravity`` / ``--ablate passive`` run the arm without
gravity or without the passive elastic torque, in plant and networks alike. An ablated
arm has no rest posture of its own: a reach that would start from rest starts from the
intact arm's rest posture, held by the ablated arm (and the output says so).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys

import numpy as np

from neuroarm_ros.cli.args import (
    add_delay_arguments, finite_float, one_line_errors, positive_float, with_delays)
from neuroarm_ros.model import load_arm, ModelError
from neuroarm_ros.model.arm import ABLATIONS
from neuroarm_ros.model.config import load_scenarios
from neuroarm_ros.model.metrics import reach_metrics
from neuroarm_ros.model.reference import (
    resolve_solver, simulate, SOLVERS, Trajectory)

__all__ = ['HELP', 'add_arguments', 'csv_header', 'run', 'write_csv']

HELP = 'simulate one reach with the coupled reference solver and print its metrics'
MAX_DURATION = 600.0
#: What the output says when an ablated arm starts from the intact arm's rest posture.
ABLATED_START = ("the intact arm's rest posture, held by the ablated arm "
                 '(an ablated arm has no rest of its own)')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the verb's options."""
    one_line_errors(parser)
    parser.add_argument('--goal', nargs=2, type=finite_float, metavar=('X', 'Z'),
                        help='goal point, m, shoulder frame (x forward, z up)')
    where = parser.add_mutually_exclusive_group()
    where.add_argument('--start', nargs=3, type=finite_float, metavar=('Q1', 'Q2', 'Q3'),
                       help='start posture (shoulder, elbow, wrist), rad, held still; '
                            'default: the arm at rest')
    where.add_argument('--scenario', metavar='NAME',
                       help='a scenario of config/scenarios.yaml (goal, start, duration), '
                            "or 'all' to run every scenario")
    parser.add_argument('--duration', type=positive_float, metavar='S',
                        help="simulated time, s (default: the scenario's, else 3)")
    parser.add_argument('--out', metavar='FILE.csv', help='write the trajectory as CSV')
    parser.add_argument('--json', action='store_true', help='print the metrics as JSON')
    parser.add_argument('--solver', choices=SOLVERS, default='auto',
                        help='integrator: compiled (numba) or numpy; default auto (compiled '
                             'where numba is installed)')
    add_delay_arguments(parser)
    parser.add_argument('--ablate', action='append', choices=ABLATIONS, default=[],
                        help='leave gravity or the passive elastic torque alpha out of plant '
                             'and networks (repeatable)')
    parser.add_argument('--body', metavar='FILE', help='body config (default config/body.yaml)')
    parser.add_argument('--network', metavar='FILE',
                        help='network config (default config/network.yaml)')


def csv_header(arm) -> list[str]:
    """Column names of the trajectory CSV."""
    j, m = arm.joint_names, arm.muscle_names
    return (['t'] + [f'q_{n}' for n in j] + [f'qd_{n}' for n in j] + ['hand_x', 'hand_z']
            + [f'u_{n}' for n in j] + [f'v_{n}' for n in m] + [f'y_{n}' for n in m]
            + [f'a_{n}' for n in m] + [f'F_{n}' for n in m])


def write_csv(path: str, arm, traj: Trajectory) -> None:
    """Write a trajectory with a header row (see :func:`csv_header`)."""
    table = np.column_stack((traj.t, traj.q, traj.qd, traj.hand, traj.u, traj.v, traj.y,
                             traj.a, traj.F))
    with open(path, 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(csv_header(arm))
        writer.writerows([f'{x:.9g}' for x in row] for row in table)


def _fail(message: str) -> int:
    print(f'neuroarm reference: error: {message}', file=sys.stderr)
    return 2


def _scenario_start(arm, intact, scenario, scenarios: dict, solver: str):
    """The ``start`` of a scenario's reach (model.reference.scenario_start, ablation-aware).

    A chained scenario starts from the Trajectory of the one before it; a scenario from
    rest starts, on an ablated arm, from the intact arm's rest posture held.
    """
    if isinstance(scenario.start, str):
        before = scenarios[scenario.start]
        return simulate(arm, before.goal, before.duration,
                        start=_scenario_start(arm, intact, before, scenarios, solver),
                        solver=solver)
    if scenario.start is None and arm.ablate:
        return intact.rest_posture()
    return scenario.start


def _rest_replaced(scenario, scenarios: dict) -> bool:
    while isinstance(scenario.start, str):
        scenario = scenarios[scenario.start]
    return scenario.start is None


def _jobs(args, arm, intact) -> list[tuple[str, np.ndarray, object, float, str]]:
    """(name, goal, start, duration, note) of each reach; note: how the start was chosen."""
    if args.scenario:
        scenarios = load_scenarios()
        if args.scenario == 'all':
            chosen = list(scenarios.values())
        elif args.scenario in scenarios:
            chosen = [scenarios[args.scenario]]
        else:
            raise ModelError(f'unknown scenario {args.scenario!r} '
                             f'(known: {", ".join(scenarios)}, all)')
        if args.goal is not None:
            raise ModelError('--goal cannot be combined with --scenario (a scenario has its '
                             'own goal; --start gives a start posture with --goal)')
        return [(s.name, np.array(args.goal) if args.goal else s.goal,
                 _scenario_start(arm, intact, s, scenarios, args.solver),
                 args.duration or s.duration,
                 ABLATED_START if arm.ablate and _rest_replaced(s, scenarios) else '')
                for s in chosen]
    if args.goal is None:
        raise ModelError('give --goal X Z or --scenario NAME')
    start, note = None, ''
    if args.start is not None:
        start = np.array(args.start)
        lo, hi = arm.soft_range[:, 0] - 0.1, arm.soft_range[:, 1] + 0.1
        if np.any(start < lo) or np.any(start > hi):
            raise ModelError('--start must lie within the Table 1 joint ranges plus 0.1 rad: '
                             + ', '.join(f'{n} [{a:.2f}, {b:.2f}]'
                                         for n, a, b in zip(arm.joint_names, lo, hi)))
    elif arm.ablate:
        start, note = intact.rest_posture(), ABLATED_START
    return [('reach', np.array(args.goal), start, args.duration or 3.0, note)]


def run(args: argparse.Namespace) -> int:
    """Run the verb; exit status 0, or 2 for bad arguments."""
    try:
        resolve_solver(args.solver)
        intact = with_delays(load_arm(args.body, args.network), args)
        arm = intact.ablated(*args.ablate) if args.ablate else intact
        jobs = _jobs(args, arm, intact)
        for _, goal, _, duration, _ in jobs:
            arm.check_goal(goal)
            if duration > MAX_DURATION:
                raise ModelError(f'--duration must be at most {MAX_DURATION:g} s')
    except ModelError as exc:
        return _fail(str(exc))
    if args.out and len(jobs) > 1:
        return _fail('--out needs a single reach (not --scenario all)')
    results = {}
    aff, internal, eff = arm.delays.seconds(arm.dt)
    for name, goal, start, duration, note in jobs:
        traj = simulate(arm, goal, duration, start=start, solver=args.solver)
        if not np.all(np.isfinite(traj.q)):
            print(f'neuroarm reference: {name}: the integration diverged', file=sys.stderr)
            return 1
        m = reach_metrics(traj.t, traj.hand, goal)
        results[name] = dict(goal=goal.tolist(), start=traj.hand[0].tolist(), **m._asdict(),
                             delays={'afferent': aff, 'internal': internal, 'efferent': eff},
                             ablate=sorted(arm.ablate), start_note=note)
        if args.out:
            try:
                write_csv(args.out, arm, traj)
            except OSError as exc:
                print(f'neuroarm reference: cannot write {args.out}: {exc.strerror}',
                      file=sys.stderr)
                return 1
            print(f'wrote {args.out}: {len(traj.t)} rows of {len(csv_header(arm))} columns '
                  f'({duration:g} s at {arm.dt * 1e3:g} ms)', file=sys.stderr)
    if args.json:
        print(json.dumps(results if len(results) > 1 else next(iter(results.values())),
                         indent=2))
        return 0
    for name, r in results.items():
        print(f'{name}: goal ({r["goal"][0]:.3f}, {r["goal"][1]:.3f}) m from '
              f'({r["start"][0]:.3f}, {r["start"][1]:.3f}) m\n'
              f'  loop delays       {arm.delays.describe(arm.dt)}\n'
              + (f'  ablated           {", ".join(r["ablate"])}\n' if r['ablate'] else '')
              + (f'  start             {r["start_note"]}\n' if r['start_note'] else '') +
              f'  final error       {r["final_error"] * 100:8.2f} cm\n'
              f'  movement time     {r["movement_time"]:8.3f} s\n'
              f'  peak speed        {r["peak_speed"]:8.3f} m/s\n'
              f'  peak time (rel.)  {r["peak_time_rel"]:8.3f}\n'
              f'  curvature index   {r["curvature"]:8.3f}\n'
              f'  speed peaks       {r["speed_peaks"]:8d}')
    return 0
