# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The node graphs that ``neuroarm bench graph`` measures, realtime and lockstep.

A :class:`Graph` starts the node processes of one or more arms as ``neuroarm run`` starts
them (its plan and node arguments) and follows each plant with a :class:`Monitor`;
:func:`realtime` and :func:`lockstep_processes` / :func:`lockstep_in_process` measure them.
"""

from __future__ import annotations

import os
from pathlib import Path
import sys
import time

from neuroarm_ros.cli.bench_graph.load import cpu_seconds
from neuroarm_ros.cli.monitor import Monitor
from neuroarm_ros.cli.reporter import Reporter
from neuroarm_ros.cli.run_plan import node_arguments, NODES, RECORDER, RunPlan
from neuroarm_ros.cli.supervisor import Child, child_env, start_ros, stop_children

__all__ = ['arm_figures', 'arm_namespaces', 'Graph', 'GraphArm', 'lockstep_in_process',
           'lockstep_processes', 'realtime', 'RESET_RESEND', 'RESET_TIMEOUT', 'totals']

#: s after which a plant that has not answered the bench's reset is asked again.
RESET_RESEND = 1.0
#: s the bench waits in all for every plant to answer its reset.
RESET_TIMEOUT = 30.0


def arm_namespaces(arms: int) -> list[str]:
    """The namespaces of ``arms`` graphs: ``/`` for one, else ``/arm1`` ... ``/armN``."""
    return ['/'] if arms == 1 else [f'/arm{i}' for i in range(1, arms + 1)]


class GraphArm:
    """One graph: its namespace, its node processes, and the monitor of its diagnostics."""

    def __init__(self, namespace: str, bag: str | None):
        self.namespace = namespace
        self.bag = bag
        self.children: list = []
        self.node = None
        self.monitor: Monitor | None = None
        self.reset_wall = 0.0

    @property
    def plant(self):
        """The plant's last status (a PlantStatus), None until one came."""
        return self.monitor.plant if self.monitor is not None else None

    @property
    def plant_wall(self) -> float:
        """When (time.monotonic) the plant's last status came; 0.0 before."""
        return self.monitor.plant_time if self.monitor is not None else 0.0

    @property
    def finished_wall(self) -> float:
        """When the plant first reported ``finished``; 0.0 before."""
        return self.monitor.finished_time if self.monitor is not None else 0.0

    @property
    def ticks(self) -> int:
        """The plant's tick in its last status (0 before one came)."""
        return self.plant.tick if self.plant is not None else 0

    def cpu(self) -> dict[str, float]:
        """CPU seconds so far of each of the arm's processes, by name."""
        return {c.name: cpu_seconds(c.proc.pid) for c in self.children}


class Graph:
    """The node processes of one or more arms, and a node per arm following its plant.

    Each arm in its namespace, all on this process's ROS domain; the processes are started
    as ``neuroarm run`` starts them (its plan and node arguments).
    """

    def __init__(self, mode: str, executor: str, duration: float | None, log,
                 bags: list[str | None] | None = None, nodes: tuple[str, ...] | None = None,
                 network=None, namespaces: list[str] | None = None,
                 params: str | None = None):
        from rclpy.node import Node

        from neuroarm_ros import network as net
        from neuroarm_ros.nodes.compose import make_executor
        network = network or net.DEFAULT_NETWORK
        namespaces = namespaces or ['/']
        bags = bags or [None] * len(namespaces)
        env = child_env(network)
        env['NEUROARM_EXECUTOR'] = executor
        self.reporter = Reporter(open(os.devnull, 'w'))
        self.arms = [GraphArm(ns, bag) for ns, bag in zip(namespaces, bags)]
        self.log = log
        self.context = self.executor = None
        plans = []
        try:
            for arm in self.arms:
                plan = RunPlan(mode, arm.namespace, params, None, None, duration, False,
                               arm.bag is not None, arm.bag, 'error', network)
                plans.append(plan)
                names = ((RECORDER,) if arm.bag is not None else ()) + tuple(
                    nodes if nodes is not None else NODES)
                for name in names:
                    argv = [sys.executable, '-m', f'neuroarm_ros.nodes.{name}',
                            *node_arguments(plan, name), '--log-level', 'error']
                    if name == 'goal_publisher':
                        argv += ['-p', 'loop:=true']
                    arm.children.append(Child(name, argv, env, self.reporter))
            self.context = start_ros('error')
            self.executor = make_executor(self.context)
            for arm, plan in zip(self.arms, plans):
                arm.node = Node('neuroarm_bench', namespace=arm.namespace,
                                context=self.context)
                arm.monitor = Monitor(arm.node, plan, self.reporter)
                self.executor.add_node(arm.node)
        except BaseException:
            self.close()
            raise

    @property
    def children(self) -> list:
        """Every node process of every arm."""
        return [c for arm in self.arms for c in arm.children]

    def spin(self, seconds: float, until=None) -> None:
        """Spin ``seconds`` or until ``until()``; RuntimeError if a node process exits."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)
            for arm in self.arms:
                for child in arm.children:
                    if child.proc.poll() is not None:
                        where = '' if arm.namespace == '/' else f' ({arm.namespace})'
                        raise RuntimeError(f'{child.name}{where} exited with status '
                                           f'{child.proc.returncode}: {"; ".join(child.tail)}')
            if until is not None and until():
                return

    def reset(self) -> None:
        """Reset every plant, as nearly together as the calls go; note when each answered.

        A plant that has not answered within :data:`RESET_RESEND` s is asked again (a reset
        more changes nothing the bench measures): Fast DDS drops a service's response when
        the client's response reader has not matched within 100 ms (ros2/rmw_fastrtps#467),
        which a loaded machine makes happen. :data:`RESET_TIMEOUT` s in all.
        """
        from std_srvs.srv import Trigger
        calls = []
        for arm in self.arms:
            client = arm.node.create_client(Trigger, 'reset')
            if not client.wait_for_service(timeout_sec=10.0):
                raise RuntimeError(f'plant reset service not available in {arm.namespace}')
            calls.append((arm, client))
        futures = {arm.namespace: [client.call_async(Trigger.Request())] for arm, client in calls}
        start = asked = time.monotonic()
        while any(not arm.reset_wall for arm, _ in calls):
            now = time.monotonic()
            if now - start > RESET_TIMEOUT:
                late = [arm.namespace for arm, _ in calls if not arm.reset_wall]
                raise RuntimeError(f'plant reset did not answer in {", ".join(late)} '
                                   f'within {RESET_TIMEOUT:g} s')
            if now - asked > RESET_RESEND:
                for arm, client in calls:
                    if not arm.reset_wall:
                        futures[arm.namespace].append(client.call_async(Trigger.Request()))
                asked = now
            self.executor.spin_once(timeout_sec=0.01)
            for arm, _ in calls:
                if not arm.reset_wall and any(f.done() for f in futures[arm.namespace]):
                    arm.reset_wall = time.monotonic()

    def close(self) -> None:
        """Stop the node processes, then the monitors' nodes and their context."""
        stop_children(self.children)
        if self.executor is not None:
            self.executor.shutdown(timeout_sec=1.0)
        for arm in self.arms:
            if arm.node is not None:
                arm.node.destroy_node()
        if self.context is not None:
            self.context.try_shutdown()


def bag_bytes(path: str | None) -> int | None:
    if path is None:
        return None
    return sum(f.stat().st_size for f in Path(path).rglob('*') if f.is_file())


def realtime(seconds: float, executor: str, log, bags: list[str | None] | None = None,
             nodes: tuple[str, ...] | None = None, network=None,
             namespaces: list[str] | None = None, params: str | None = None) -> dict:
    """``{'arms': [figures of each arm], 'totals': {...}}`` of a realtime run of the arms."""
    graph = Graph('realtime', executor, None, log, bags, nodes, network, namespaces, params)
    try:
        graph.spin(30.0 + 10.0 * len(graph.arms), until=lambda: all(
            arm.ticks > 200 for arm in graph.arms))
        silent = [arm.namespace for arm in graph.arms if arm.plant is None]
        if silent:
            raise RuntimeError(f'no diagnostics from the plant in {", ".join(silent)} '
                               'within the warm-up')
        graph.spin(1.0)
        graph.reset()
        start_wall = time.monotonic()
        cpu0 = [arm.cpu() for arm in graph.arms]
        log(f'realtime: measuring {seconds:g} s ...')
        graph.spin(seconds)
        cpu1 = [arm.cpu() for arm in graph.arms]
        wall = time.monotonic() - start_wall
        # the next periodic status of each plant covers the whole window since its reset
        seen = [arm.plant_wall for arm in graph.arms]
        graph.spin(2.0, until=lambda: all(
            arm.plant_wall > s for arm, s in zip(graph.arms, seen)))
        arms = [arm_figures(arm, c0, c1, wall) for arm, c0, c1 in
                zip(graph.arms, cpu0, cpu1)]
    finally:
        graph.close()
    for arm, figures in zip(graph.arms, arms):
        if arm.bag is not None:
            figures['bag_bytes'] = bag_bytes(arm.bag)
    return {'arms': arms, 'totals': totals(arms)}


def arm_figures(arm: GraphArm, cpu0: dict, cpu1: dict, wall: float) -> dict:
    """The realtime figures of one arm from its plant's last diagnostics and /proc."""
    p = arm.plant
    order = sorted(cpu0, key=lambda n: (n not in NODES, n))
    cpu = {name: 100.0 * (cpu1[name] - cpu0[name]) / wall for name in order}
    return {
        'namespace': arm.namespace,
        'rate_hz': p.tick / (arm.plant_wall - arm.reset_wall),
        'jitter_p50_ms': p.jitter_p50_ms,
        'jitter_p99_ms': p.jitter_p99_ms,
        'jitter_max_ms': p.jitter_max_ms,
        'latency_p50_ms': p.latency_p50_ms,
        'latency_p99_ms': p.latency_p99_ms,
        'latency_posture_p50_ms': p.latency_posture_p50_ms,
        'latency_posture_p99_ms': p.latency_posture_p99_ms,
        'late_commands': p.late_commands,
        'catch_up_steps': p.catch_up_steps,
        'missed_deadlines': p.missed_total,
        'missed_deadlines_per_hop': dict(p.missed),
        'real_time_factor': p.run_real_time_factor,
        'stale_events': p.stale_events,
        'cpu_percent': cpu,
        'cpu_percent_nodes': sum(v for k, v in cpu.items() if k in NODES),
        'cpu_percent_arm': sum(cpu.values()),
    }


def totals(arms: list[dict]) -> dict:
    """What the arms add up to, and the worst arm's figures."""
    hops: dict[str, int] = {}
    for arm in arms:
        for hop, count in arm['missed_deadlines_per_hop'].items():
            hops[hop] = hops.get(hop, 0) + count
    return {
        'arms': len(arms),
        'missed_deadlines': sum(a['missed_deadlines'] for a in arms),
        'missed_deadlines_per_hop': hops,
        'stale_events': sum(a['stale_events'] for a in arms),
        'cpu_percent': sum(a['cpu_percent_arm'] for a in arms),
        'cpu_percent_nodes': sum(a['cpu_percent_nodes'] for a in arms),
        'cpu_percent_arm_max': max(a['cpu_percent_arm'] for a in arms),
        'rate_hz_min': min(a['rate_hz'] for a in arms),
        'rate_hz_max': max(a['rate_hz'] for a in arms),
        'jitter_p99_ms_max': max(a['jitter_p99_ms'] for a in arms),
        'latency_p99_ms_max': max(a['latency_p99_ms'] for a in arms),
        'latency_posture_p99_ms_max': max(a['latency_posture_p99_ms'] for a in arms),
    }


def lockstep_processes(duration: float, executor: str, log, bag: str | None = None) -> float:
    """The real-time factor of a ``duration`` s lockstep reach as processes (``bag``: recorded)."""
    graph = Graph('lockstep', executor, duration, log, [bag])
    arm = graph.arms[0]
    try:
        graph.spin(duration * 20 + 30.0, until=lambda: arm.finished_wall > 0)
        if not arm.finished_wall:
            raise RuntimeError('lockstep run did not finish')
        return arm.plant.sim_time_s / arm.plant.wall_since_first_step_s
    finally:
        graph.close()


def lockstep_in_process(duration: float, executor: str) -> float:
    """The real-time factor of a ``duration`` s lockstep reach with every node in this process."""
    import rclpy
    from rclpy.context import Context

    from neuroarm_ros.interface import NODE_NAMES
    from neuroarm_ros.model import load_arm
    from neuroarm_ros.nodes.compose import build_in_process, make_executor
    context = Context()
    rclpy.init(context=context, args=['--ros-args', '--log-level', 'error'])
    ex = make_executor(context, executor)
    parameters = {name: {'mode': 'lockstep'} for name in NODE_NAMES}
    parameters['plant']['duration'] = float(duration)
    nodes = build_in_process(NODE_NAMES, context, parameters=parameters, arm=load_arm())
    plant = nodes[NODE_NAMES.index('plant')]
    for node in nodes:
        ex.add_node(node)
    start = None
    try:
        deadline = time.monotonic() + duration * 20 + 30.0
        while not plant.finished_sim and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
            if start is None and plant.k > 0:
                start = (time.monotonic(), plant.t_ns * 1e-9)
        if not plant.finished_sim or start is None:
            raise RuntimeError('in-process lockstep run did not finish')
        return (duration - start[1]) / (time.monotonic() - start[0])
    finally:
        ex.shutdown(timeout_sec=1.0)
        for node in nodes:
            node.destroy_node()
        context.try_shutdown()
