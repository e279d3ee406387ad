# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The run plan of ``neuroarm run``: what to start, checked, and each node's arguments.

:func:`plan_from_args` checks what argparse cannot (a ``--params`` file rcl could not parse,
goals against the workspace, the network, an existing ``--bag``) and builds the
:class:`RunPlan`; :func:`overrides` and :func:`node_arguments` give each node the
parameters the plan sets (:func:`neuroarm_ros.interface.run_overrides`), as Parameters or
as ``--ros-args``, and :func:`node_command` its command line. ``neuroarm bench graph`` and
``neuroarm bench determinism`` start their processes from a plan too.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import NamedTuple

from neuroarm_ros import interface
from neuroarm_ros import network as net

__all__ = ['check_params_file', 'known_parameters', 'node_arguments', 'node_command', 'NODES',
           'overrides', 'plan_from_args', 'RECORDER', 'RunPlan', 'UsageError']

#: The graph's nodes, in start order (the plant last, so the networks are listening).
NODES = interface.NODE_NAMES
RECORDER = interface.RECORDER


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


def check_params_file(path: str) -> dict:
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
        _check_names(path, str(node), params)
    return {key: params[key] for params in (s['ros__parameters'] for s in doc.values())
            for key in ('body_config', 'network_config') if params.get(key)}


def known_parameters(node: str) -> set[str]:
    """The parameter names node ``node`` (of the graph, or the recorder) takes.

    Its table and the common ones (which the recorder accepts and has no use for).
    """
    import importlib

    from neuroarm_ros.nodes.common import COMMON_PARAMS
    info = interface.node_info(node)
    cls = getattr(importlib.import_module(info.module), info.cls)
    return {spec.name for spec in (*COMMON_PARAMS, *cls.PARAMS)}


def _check_names(path: str, node: str, params: dict) -> None:
    """Refuse a parameter name no node of the section has (one line, naming the known)."""
    name = node.strip('/')
    if name == '**':
        known = set().union(*(known_parameters(n) for n in NODES))
        who = 'no node of the graph has it'
    elif name in (*NODES, RECORDER):
        known = known_parameters(name)
        who = f'{name} has: {", ".join(sorted(known))}'
    else:
        return          # a node of another graph sharing the file
    unknown = sorted(k for k in params if k not in known and k != 'use_sim_time')
    if unknown:
        raise UsageError(f'--params {path}: unknown parameter {unknown[0]!r} in section '
                         f'{node!r}; {who}')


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
        UsageError: an unreachable goal, a bad goals file, or an option of the view without
            ``--view``.
    """
    view_only = [flag for flag, given in (
        ('--allow-origin', getattr(args, 'allow_origin', None)),
        ('--debug-client-publish', getattr(args, 'debug_client_publish', False))) if given]
    if view_only and not getattr(args, 'view', False):
        raise UsageError(f'{view_only[0]} is an option of the view: add --view')
    from neuroarm_ros.nodes.common import StartupError
    from neuroarm_ros.nodes.goal_publisher import load_goals
    from neuroarm_ros.nodes.pacing import realtime_refusal
    configs = check_params_file(args.params) if args.params is not None else {}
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
    """The parameters ``plan`` sets on node ``name`` (:func:`interface.run_overrides`).

    A ``--params`` file's ``plant.start_subscribers`` counts the subscribers besides the
    run's own (the networks and one's probes); the run adds its recorder, view and monitor.
    """
    return interface.run_overrides(
        name, mode=plan.mode, duration=plan.duration, goal=plan.goal,
        goals_file=plan.goals_file, bag=plan.bag, record=plan.record, view=plan.view,
        subscribers=_start_subscribers(plan.params) if name == 'plant' else 2)


def _start_subscribers(path: str | None) -> int:
    """``plant.start_subscribers`` of the --params file ``path`` (checked already), else 2."""
    if path is None:
        return 2
    import yaml
    section = (yaml.safe_load(Path(path).read_text()) or {}).get('plant') or {}
    value = (section.get('ros__parameters') or {}).get('start_subscribers', 2)
    return value if isinstance(value, int) and not isinstance(value, bool) else 2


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


def node_command(plan: RunPlan, name: str) -> list[str]:
    """The command line of node ``name``'s process: ``python -m <module> --ros-args ...``."""
    import sys
    return [sys.executable, '-m', interface.node_info(name).module,
            *node_arguments(plan, name), '--log-level', plan.log_level]
