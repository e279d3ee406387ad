# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Assembling the graph in one process: the executor, and the nodes from the interface table.

:func:`make_executor` is the one place the executor of a neuroarm process is chosen (every
node process, the recorder, ``neuroarm run`` and ``neuroarm bench graph``);
:func:`build_in_process` makes the nodes of :data:`neuroarm_ros.interface.NODE_NAMES` named
by a caller, each from its entry of the interface table (module and class), with the
parameters the caller sets, as ``neuroarm run --in-process`` and ``neuroarm bench graph``
build them.
"""

from __future__ import annotations

import importlib
import os
from typing import Mapping, Sequence

from neuroarm_ros import interface

__all__ = ['build_in_process', 'EXECUTOR_ENV', 'EXECUTORS', 'executor_kind', 'make_executor',
           'node_class', 'STOP_POLL']

#: The executors a neuroarm process may spin: rclpy's EventsExecutor (the default) or its
#: SingleThreadedExecutor.
EXECUTORS = ('events', 'single')
#: The environment variable that chooses the executor (``single`` or ``events``).
EXECUTOR_ENV = 'NEUROARM_EXECUTOR'
#: s a node process's spin waits for work at most before it looks for SIGINT / SIGTERM
#: (every node and the recorder): a signal does not wake the executor's wait (its Python
#: handler runs once the wait returns), so this bounds how late a process starts to stop.
#: An idle wake-up costs some microseconds.
STOP_POLL = 0.02


def executor_kind(kind: str | None = None) -> str:
    """``kind``, else ``NEUROARM_EXECUTOR``, else ``events``; refused if not in EXECUTORS.

    Raises:
        ValueError: not one of :data:`EXECUTORS`.
    """
    kind = kind or os.environ.get(EXECUTOR_ENV, '').strip() or 'events'
    if kind not in EXECUTORS:
        raise ValueError(f'executor {kind!r}: one of {", ".join(EXECUTORS)}')
    return kind


def make_executor(context=None, kind: str | None = None):
    """The executor a neuroarm process spins (:func:`executor_kind`).

    Measured with ``neuroarm bench graph`` (docs/TIMING.md): against the
    SingleThreadedExecutor the EventsExecutor halves the CPU per node and brings the 200 Hz
    loop from ~157 Hz with 75 ms latency p99 to 200 Hz with ~6 ms on a loaded 2-core
    machine.
    """
    if executor_kind(kind) == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    from rclpy.executors import SingleThreadedExecutor
    return SingleThreadedExecutor(context=context)


def node_class(name: str) -> type:
    """The node class of graph node ``name``, from its entry of the interface table."""
    info = interface.node_info(name)
    return getattr(importlib.import_module(info.module), info.cls)


def build_in_process(names: Sequence[str], context, *, namespace: str = '/',
                     params_file: str | None = None,
                     parameters: Mapping[str, Mapping[str, object]] | None = None,
                     arm=None) -> list:
    """Make the nodes ``names`` on ``context``, in that order.

    Args:
        names: graph nodes (of :data:`neuroarm_ros.interface.NODE_NAMES`).
        context: the rclpy context they live on.
        namespace: their namespace.
        params_file: a ``ros__parameters`` YAML each node reads (``--params``), or None.
        parameters: per node, ``{parameter: value}`` set over the defaults and the file.
        arm: one model every node shares; None: each loads its own (its ``body_config``
            and ``network_config``).

    Returns:
        The nodes. If one refuses to start, those made before it are destroyed.

    Raises:
        neuroarm_ros.nodes.common.StartupError: a node refused its parameters or config
            (the message begins with its name).
    """
    from rclpy.parameter import Parameter

    from neuroarm_ros.nodes.common import StartupError
    parameters = parameters or {}
    argv = ['--ros-args'] + (['--params-file', params_file] if params_file else [])
    classes = [node_class(name) for name in names]
    nodes = []
    try:
        for name, cls in zip(names, classes):
            values = parameters.get(name, {})
            try:
                nodes.append(cls(arm, context=context, namespace=namespace, cli_args=argv,
                                 parameter_overrides=[Parameter(k, value=v)
                                                      for k, v in values.items()]))
            except StartupError as exc:
                raise StartupError(f'{name}: {exc}') from None
    except BaseException:
        for node in reversed(nodes):
            node.destroy_node()
        raise
    return nodes
