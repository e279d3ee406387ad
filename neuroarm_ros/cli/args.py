# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""argparse ``type=`` functions shared by the verbs (as ros2topic's ``positive_float``).

Also the loop-delay options that ``reference`` and ``fidelity`` share
(:func:`add_delay_arguments`, :func:`with_delays`) and one-line argument errors.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys

# The model (numpy, numba) is imported by the functions that need it: every verb imports this
# module, and ``neuroarm inspect`` or ``--help`` should not wait seconds for numba.

__all__ = ['add_delay_arguments', 'delay_seconds', 'domain_id', 'finite_float',
           'nonnegative_float', 'nonnegative_int', 'one_line_errors', 'positive_float',
           'positive_int', 'with_delays']


def finite_float(text: str) -> float:
    """A finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'{text!r} is not finite')
    return value


def positive_float(text: str) -> float:
    """A finite number > 0."""
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f'{text!r} must be > 0')
    return value


def nonnegative_float(text: str) -> float:
    """A finite number >= 0."""
    value = finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f'{text!r} must be >= 0')
    return value


def _whole(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a whole number') from None


def positive_int(text: str) -> int:
    """A whole number > 0."""
    value = _whole(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f'{text!r} must be > 0')
    return value


def nonnegative_int(text: str) -> int:
    """A whole number >= 0."""
    value = _whole(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f'{text!r} must be >= 0')
    return value


def domain_id(text: str) -> int:
    """A ROS domain id, 0 to 232."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'not an integer: {text!r}') from None
    if not 0 <= value <= 232:
        raise argparse.ArgumentTypeError(f'ROS domain id must be in 0..232, got {text!r}')
    return value


def one_line_errors(parser: argparse.ArgumentParser) -> None:
    """Make ``parser`` and its sub-parsers report a bad argument in one line, status 2."""
    def error(message: str, prog=parser.prog):
        print(f'{prog}: error: {message} (see --help)', file=sys.stderr)
        raise SystemExit(2)
    parser.error = error
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in action.choices.values():
                one_line_errors(child)


def delay_seconds(dt: float | None):
    """An argparse type: a loop delay in s, >= 0 and a whole multiple of ``dt`` s.

    ``dt`` None (the network config unreadable when the parser is built): only >= 0 is
    checked here; :func:`with_delays` checks the multiple against the arm's dt.
    """
    from neuroarm_ros.model.delays import LoopDelays
    from neuroarm_ros.model.errors import ModelError

    def parse(text: str) -> float:
        value = finite_float(text)
        if value < 0:
            raise argparse.ArgumentTypeError(f'{text!r} must be >= 0 s')
        if dt is not None:
            try:
                LoopDelays.from_seconds(dt, afferent=value)
            except ModelError:
                raise argparse.ArgumentTypeError(
                    f'{text!r} s is not a whole multiple of dt = {dt * 1e3:g} ms') from None
        return value
    return parse


def add_delay_arguments(parser: argparse.ArgumentParser) -> None:
    """``--afferent-delay S``, ``--internal-delay S``, ``--efferent-delay S``."""
    from neuroarm_ros.model.config import load_network
    from neuroarm_ros.model.delays import PATHS
    from neuroarm_ros.model.errors import ConfigError
    try:
        dt = load_network().dt
    except ConfigError:
        dt = None
    what = {'afferent': 'plant -> networks (q, qd, hand, muscle-force feedback)',
            'internal': 'posture -> motoneuron network (the torque command N)',
            'efferent': 'motoneuron network -> muscles (the motor command y)'}
    for path in PATHS:
        parser.add_argument(f'--{path}-delay', type=delay_seconds(dt), metavar='S',
                            help=f'loop delay {what[path]}, s, a multiple of dt '
                                 '(default: config/network.yaml)')


def with_delays(arm, args: argparse.Namespace):
    """``arm`` with the loop delays given on the command line (the others from its config).

    Raises ModelError (one line) for a delay that is not a multiple of the arm's dt.
    """
    from neuroarm_ros.model.delays import LoopDelays, PATHS
    given = {p: getattr(args, f'{p}_delay', None) for p in PATHS}
    if all(v is None for v in given.values()):
        return arm
    net = arm.network
    seconds = {p: getattr(net, f'{p}_delay') if v is None else v
               for p, v in given.items()}
    LoopDelays.from_seconds(arm.dt, **seconds)
    network = dataclasses.replace(net, **{f'{p}_delay': v for p, v in seconds.items()})
    return type(arm)(arm.body, network, arm.ablate)
