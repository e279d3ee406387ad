# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm bag info|repair|synth``: inspect, recover and synthesise bags (no rclpy).

* ``info PATH``: files, duration, counts, types and QoS, as ``ros2 bag info``.
* ``repair PATH``: after the recorder was killed, rebuild the MCAP summary/footer from
  the complete chunks on disk and write metadata.yaml (as ``ros2 bag reindex``).
* ``synth PATH``: a bag of the graph's topics computed by the model library (the
  pipeline of stamped ticks the graph equals), for trying the analysis without ROS.
"""

from __future__ import annotations

import argparse
import json
import sys

from neuroarm_ros.bag.errors import BagError
from neuroarm_ros.cli.args import finite_float, positive_float

__all__ = ['HELP', 'add_arguments', 'run']

HELP = 'bag tools: info (as ros2 bag info), repair (after a crash), synth (from the model)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the sub-verbs."""
    sub = parser.add_subparsers(dest='action', metavar='ACTION')
    sub.required = True
    info = sub.add_parser('info', help='print what a bag holds')
    info.add_argument('path', metavar='PATH')
    info.add_argument('--json', action='store_true', help='print JSON')
    rep = sub.add_parser('repair', help='recover a bag whose recorder was killed')
    rep.add_argument('path', metavar='PATH')
    syn = sub.add_parser('synth', help='write a bag of a simulated run (model library)')
    syn.add_argument('path', metavar='PATH', help='new bag directory')
    syn.add_argument('--goal', nargs=2, type=finite_float, action='append',
                     metavar=('X', 'Z'), help='goal, m (repeatable; default 2 goals)')
    syn.add_argument('--duration', type=positive_float, default=1.5, metavar='S',
                     help='simulated seconds per goal (default 1.5)')
    syn.add_argument('--namespace', default='', metavar='NS')
    syn.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap')
    syn.add_argument('--solver', choices=('pipeline', 'reference'), default='pipeline')
    syn.add_argument('--compression', choices=('none', 'zstd'), default='zstd')


def run(args: argparse.Namespace) -> int:
    """Run the sub-verb; return the exit status."""
    try:
        if args.action == 'info':
            from neuroarm_ros.bag.reader import bag_info, format_info
            info = bag_info(args.path)
            print(json.dumps(info, indent=1) if args.json else format_info(info))
        elif args.action == 'repair':
            from neuroarm_ros.bag.repair import repair_bag
            report = repair_bag(args.path)
            for f in report.files:
                what = (f'rebuilt, {f.dropped_bytes} bytes of an incomplete tail dropped'
                        if f.repaired else 'complete')
                print(f'{f.path.name}: {f.messages} messages, {what}')
            print(f'{report.path}: metadata.yaml written' if report.metadata_written
                  else f'{report.path}: nothing to repair')
        else:
            return _synth(args)
    except BagError as exc:
        print(f'neuroarm bag {args.action}: {exc}', file=sys.stderr)
        return 1
    return 0


def _synth(args: argparse.Namespace) -> int:
    from neuroarm_ros.bag.synthetic import simulate_run, write_run_bag
    from neuroarm_ros.model import load_arm
    arm = load_arm()
    goals = args.goal or [(0.55, 0.0), (0.45, 0.25)]
    for g in goals:
        try:
            arm.check_goal(g)
        except ValueError as exc:
            print(f'neuroarm bag synth: {exc}', file=sys.stderr)
            return 2
    trajs = simulate_run(arm, goals, args.duration, solver=args.solver)
    path = write_run_bag(args.path, arm, trajs, namespace=args.namespace,
                         storage=args.storage,
                         compression=None if args.compression == 'none' else 'zstd')
    print(f'wrote {path}')
    return 0
