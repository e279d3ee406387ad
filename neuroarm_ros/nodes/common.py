# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""What every neuroarm node shares: the arm model, its parameters, diagnostics, ``main``.

:class:`ProcessNode` is a node that is the main of its process: it declares its parameter
table (:mod:`neuroarm_ros.nodes.params`) and says what it does once stopped
(:meth:`ProcessNode.on_stop`). :class:`ArmNode`, the base of the graph's nodes, declares the
parameters common to all nodes (``mode``, ``body_config``, ``network_config``), then the
node's own table, loads the arm model and starts the 1 Hz diagnostics timer (steady wall
clock, so it ticks also while the simulation is paused); the bag recorder is a
:class:`ProcessNode` without an arm. :func:`run_node` is the body of every node's ``main``
(the recorder's too): one line and exit status 2 (the recorder's: 1) for a refused parameter
or configuration, a clean shutdown on Ctrl-C or SIGTERM.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
import gc
import os
import signal
import sys
import time
from typing import Any, TYPE_CHECKING

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future

from neuroarm_ros import phases
from neuroarm_ros.nodes.compose import make_executor, STOP_POLL
from neuroarm_ros.nodes.diagnostics import Diagnostics
from neuroarm_ros.nodes.pacing import realtime_refusal
from neuroarm_ros.nodes.params import declare, ParameterError, ParamSpec
from neuroarm_ros.nodes.simtime import dt_ns

if TYPE_CHECKING:
    from neuroarm_ros.model.backend import Steps

__all__ = ['ArmNode', 'COMMON_PARAMS', 'flush', 'MODES', 'ProcessNode', 'StartupError',
           'make_executor', 'run_node', 'STEADY', 'STOP_POLL']

#: Timing modes of the graph (plant parameter ``mode``, shared by all nodes).
MODES = ('realtime', 'lockstep')

#: The steady wall clock, for timers that must tick whatever the simulation time does.
STEADY = Clock(clock_type=ClockType.STEADY_TIME)

COMMON_PARAMS = (
    ParamSpec('mode', 'string', 'timing mode of the graph: realtime (200 Hz wall timer) or '
              'lockstep (each tick waits for its command; deterministic)',
              choices=MODES, read_only=True),
    ParamSpec('body_config', 'string', '[path] body YAML ("" = the shipped config/body.yaml)',
              read_only=True),
    ParamSpec('network_config', 'string',
              '[path] network YAML ("" = the shipped config/network.yaml)', read_only=True),
    ParamSpec('realtime_priority', 'integer',
              '[1] realtime: the SCHED_RR priority the node process asks for where it is '
              'permitted (1-99; 0 = normal scheduling)', low=0, high=99, read_only=True),
)


class StartupError(ValueError):
    """A node cannot start: refused parameter or configuration (one line)."""


#: s a node waits at its end for its reliable subscribers to acknowledge its last messages.
FLUSH_TIMEOUT = 2.0


class ProcessNode(Node):
    """A node that is the main of its process (:func:`run_node`): its parameters, its stop.

    Its parameters are declared from ``specs`` with their defaults from config/nodes.yaml
    (:func:`~neuroarm_ros.nodes.params.declare`); ``self.p`` holds the values in force.
    What :func:`run_node` reads besides: :attr:`REFUSED_STATUS`, ``p['executor']`` if the
    node has that parameter (else :func:`make_executor`'s choice), ``p['mode']`` and
    ``p['realtime_priority']`` if it has those (its scheduling), :attr:`finished`,
    :attr:`exit_code`, and :meth:`on_stop`.
    """

    #: Default node name, also the section of config/nodes.yaml with the defaults.
    NAME = ''
    #: The node's own parameters (an ArmNode's besides COMMON_PARAMS).
    PARAMS: tuple[ParamSpec, ...] = ()
    #: Exit status of :func:`run_node` when the node refuses to start (StartupError).
    REFUSED_STATUS = 2

    def __init__(self, specs: Sequence[ParamSpec], *,
                 on_change: Callable[[dict[str, Any]], None] | None = None,
                 accepted: Collection[str] = (), **kwargs: Any):
        """Make the node (named ``node_name`` or :attr:`NAME`) and declare ``specs``.

        Args:
            specs: its parameter table.
            on_change: called with ``{name: value}`` after accepted run-time changes.
            accepted: names it accepts at start-up without declaring them
                (:func:`~neuroarm_ros.nodes.params.declare`).
            **kwargs: passed to :class:`rclpy.node.Node`.

        Raises:
            StartupError: a parameter value is refused (the node is destroyed).
        """
        name = kwargs.pop('node_name', None) or self.NAME
        super().__init__(name, **kwargs)
        #: Completed when the node has finished its work (goal sequence done, ...).
        self.finished = Future()
        self.exit_code = 0
        try:
            self.p = declare(self, self.NAME, specs, on_change=on_change, accepted=accepted)
        except ParameterError as exc:
            self.destroy_node()
            raise StartupError(str(exc)) from None

    def on_stop(self, executor) -> None:
        """What the node does once it stopped spinning, before :func:`run_node` destroys it.

        Called after the stop (a signal, a shutdown, :attr:`finished`) and the ``stopping``
        phase, with the executor that spun the node; it shuts ``executor`` down. By default
        it does so first, then waits for the node's reliable subscribers to acknowledge its
        last messages (:func:`flush`), phase ``flushed``. The bag recorder drains its queue
        and closes the bag instead.
        """
        executor.shutdown(timeout_sec=1.0)
        flush(self)
        phases.mark(self.NAME, 'flushed')


class ArmNode(ProcessNode):
    """Base of the neuroarm nodes: parameters from config/nodes.yaml, the arm, diagnostics."""

    #: The backend of the node's single-sample steps ``self.steps`` (model/backend.py):
    #: ``numpy``, or None for the default (compiled where numba is installed), which the
    #: nodes that step the plant or the posture network one sample a tick take.
    STEPS: str | None = 'numpy'

    def __init__(self, arm=None, steps: Steps | None = None, **kwargs: Any):
        """Declare COMMON_PARAMS and PARAMS, load the model (unless ``arm``), start diagnostics.

        Args:
            arm: a model :class:`~neuroarm_ros.model.Arm` to use instead of loading one
                (tests, several nodes in one process).
            steps: the arm's single-sample steps to use instead of those of the backend
                :attr:`STEPS` (a test's stand-in).
            **kwargs: passed to :class:`rclpy.node.Node` (``context``, ``namespace``,
                ``parameter_overrides``, ``cli_args``, ``node_name``).

        Raises:
            StartupError: a parameter value or a config file is refused.
        """
        super().__init__(COMMON_PARAMS + self.PARAMS, on_change=self._params_changed, **kwargs)
        if arm is None:
            from neuroarm_ros.model import load_arm
            try:
                arm = load_arm(body=self.p['body_config'] or None,
                               network=self.p['network_config'] or None)
            except (OSError, ValueError) as exc:
                message = f'{self.get_name()}: {exc}'
                self.destroy_node()
                raise StartupError(message) from None
        refusal = realtime_refusal(self.p['mode'], arm)
        if refusal:
            message = f'{self.get_name()}: {refusal}'
            self.destroy_node()
            raise StartupError(message)
        self.arm = arm
        if steps is None:
            from neuroarm_ros.model import backend
            steps = backend.steps_for(arm, self.STEPS)
        #: The single-sample plant and posture steps (a model/backend.py ``Steps``), chosen
        #: once here: what the node steps one sample a tick with.
        self.steps = steps
        arm.reachable((0.0, 0.0))    # build the workspace raster now, not at the first goal
        self.dt = float(arm.dt)
        self.dt_ns = dt_ns(self.dt)
        self.lockstep = self.p['mode'] == 'lockstep'
        self.diagnostics = Diagnostics(self)
        self._diag_timer = self.create_timer(
            1.0, lambda: self.publish_diagnostics(periodic=True), clock=STEADY)

    def _params_changed(self, values: dict[str, Any]) -> None:
        """Keep ``self.p`` current after accepted run-time parameter changes."""
        self.p.update(values)
        self.on_parameters(values)

    def on_parameters(self, values: dict[str, Any]) -> None:
        """React to accepted run-time parameter changes (override)."""

    def publish_diagnostics(self, periodic: bool = False) -> None:
        """Publish the node's DiagnosticStatus (override); ``periodic`` for the 1 Hz call."""


def flush(node: Node, timeout: float = FLUSH_TIMEOUT) -> bool:
    """Wait until every reliable subscriber has acknowledged what ``node`` published.

    Called before a node is destroyed: its writers' histories go with it, so a recorder
    still taking the last ticks of a run (lockstep runs faster than a loaded recorder
    writes) would lose them. At most ``timeout`` s in all (a subscriber that died never
    acknowledges); True if everything was acknowledged.
    """
    deadline = time.monotonic() + timeout
    acked = True
    for pub in list(node.publishers):
        left = max(deadline - time.monotonic(), 0.0)
        acked = pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))) and acked
    return acked


def _ask_for_priority(node: ProcessNode) -> None:
    """Realtime: schedule this process SCHED_RR at ``realtime_priority`` if permitted."""
    prio = node.p.get('realtime_priority')
    if node.p.get('mode') != 'realtime' or not prio:
        return
    try:
        # every thread: the executor's and the middleware's (which receive the messages)
        for task in os.listdir('/proc/self/task'):
            os.sched_setscheduler(int(task), os.SCHED_RR, os.sched_param(prio))
    except (PermissionError, OSError) as exc:
        node.get_logger().info(f'realtime_priority {prio}: not permitted here ({exc}); '
                               'normal scheduling')


def run_node(node_class: type[ProcessNode], args: list[str] | None = None) -> int:
    """Create ``node_class`` and spin it until shutdown; return the exit status.

    Status :attr:`~ProcessNode.REFUSED_STATUS` (2; the recorder's 1) and one line on stderr
    for a refused parameter or config file; else the node's ``exit_code`` (0 after Ctrl-C,
    SIGTERM or the node finishing its work). SIGINT and SIGTERM stop the spin between
    callbacks (no exception inside one, no traceback); then the node's
    :meth:`~ProcessNode.on_stop`, and it is destroyed. Phases (:mod:`neuroarm_ros.phases`):
    ``main``, ``rclpy_init``, ``constructed``, ``stopping``, those of ``on_stop``, ``exit``.
    """
    name = node_class.NAME
    phases.mark(name, 'main')
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    phases.mark(name, 'rclpy_init')
    stop = []

    def on_signal(signum, _frame):
        stop.append(signum)      # checked between callbacks: no exception inside one

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    try:
        node = node_class()
    except StartupError as exc:
        print(f'{name}: error: {exc}', file=sys.stderr)
        rclpy.try_shutdown()
        return node_class.REFUSED_STATUS
    executor = make_executor(kind=node.p.get('executor'))
    executor.add_node(node)
    phases.mark(name, 'constructed')
    # what start-up made (modules, the model, the workspace raster) lives as long as the
    # process: out of the garbage collector's sight, so its passes stay short
    gc.freeze()
    _ask_for_priority(node)
    try:
        # spin_once in a loop: rclpy's EventsExecutor hangs in spin_until_future_complete
        # without a timeout (rclpy 7.1.6)
        while node.context.ok() and not node.finished.done() and not stop:
            executor.spin_once(timeout_sec=STOP_POLL)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        phases.mark(name, 'stopping')
        try:
            node.on_stop(executor)
        finally:
            node.destroy_node()
            rclpy.try_shutdown()
            phases.mark(name, 'exit')
    return node.exit_code
