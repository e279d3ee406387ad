# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""``neuroarm analyze BAG``: reaches, metrics, the Fig. 3 plot and CSV tables of a bag.

Imports rosbags, numpy and matplotlib only (and the pure-numpy reach metrics), so
it runs where rclpy is not installed.
"""

from __future__ import annotations

import argparse
import json
import sys

from neuroarm_ros.bag.errors import BagError

__all__ = ['HELP', 'add_arguments', 'run']

HELP = 'analyse a recorded run: reaches and their metrics, --plot a figure, --csv tables'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the verb's options."""
    parser.add_argument('bag', metavar='BAG', help='bag directory (or one .mcap/.db3 file)')
    parser.add_argument('--json', action='store_true',
                        help='print one JSON object with a "reaches" list instead of a table')
    parser.add_argument('--plot', metavar='FILE.png',
                        help="write a figure laid out like the paper's Fig. 3")
    parser.add_argument('--csv', metavar='DIR', help='write every topic as a CSV file in DIR')
    parser.add_argument('--namespace', metavar='NS',
                        help="the arm's namespace in the bag (default: detected)")
    parser.add_argument('--reach', type=int, action='append', metavar='I',
                        help='plot only reach I (repeatable)')


def run(args: argparse.Namespace) -> int:
    """Analyse the bag; return the exit status (1 on a bad bag, with one line on stderr)."""
    from neuroarm_ros.bag.analysis import analyze_run, load_run
    try:
        data = load_run(args.bag, args.namespace)
        result = analyze_run(data)
        if args.csv:
            from neuroarm_ros.bag.export import export_csv
            files = export_csv(args.bag, args.csv)
            result['csv'] = [str(f) for f in files]
        if args.plot:
            from neuroarm_ros.bag.figures import plot_run
            try:
                plot_run(data, result, args.plot, reaches=args.reach)
            except ValueError as exc:
                raise BagError(f'cannot plot: {exc}') from None
            except OSError as exc:
                raise BagError(f'cannot write {args.plot}: {exc.strerror}') from None
            result['plot'] = args.plot
    except BagError as exc:
        print(f'neuroarm analyze: {exc}', file=sys.stderr)
        return 1
    try:
        _print(args, result)
    except BrokenPipeError:                     # e.g. piped into head: not an error
        sys.stdout = None
    return 0


def _print(args: argparse.Namespace, result: dict) -> None:
    from neuroarm_ros.bag.analysis import format_table
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print(format_table(result))
        if args.csv:
            print(f'wrote {len(result["csv"])} CSV files to {args.csv}')
        if args.plot:
            print(f'wrote {args.plot}')
