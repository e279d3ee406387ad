# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The rclpy side of live inspection: one hidden node that reads the graph.

:class:`Session` owns a private rclpy ``Context``, one node named
``_neuroarm_inspect_<pid>`` (a hidden name, like ros2cli's daemon) and a
``SingleThreadedExecutor``. It lists topics with their endpoints, waits for a
topic to appear, and picks a subscription QoS that matches what the
publishers offer, as ros2cli's ``choose_qos`` does, so latched (transient
local) and best-effort topics are echoed correctly.
"""

from __future__ import annotations

import os
import threading
import time
from typing import Callable, NamedTuple

import rclpy
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile,
                       ReliabilityPolicy)
from rclpy.signals import SignalHandlerOptions
from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden

from neuroarm_ros import network as net

__all__ = [
    'DISCOVERY_RANGE_ENV',
    'Endpoint',
    'QosChoice',
    'Session',
    'TopicInfo',
    'choose_qos',
    'configure_environment',
    'qos_summary',
]

#: Environment variable that bounds DDS discovery (rcl, Jazzy).
DISCOVERY_RANGE_ENV = net.RANGE_ENV

_INFINITE_NS = 0x7FFFFFFFFFFFFFFF


def configure_environment(environ: dict | None = None,
                          network: net.Network = net.DEFAULT_NETWORK) -> tuple[str, ...]:
    """Put the environment on ``network`` (this machine only by default).

    See :mod:`neuroarm_ros.network`. Must run before ``rclpy.init``.

    Args:
        environ: The environment to change; ``os.environ`` by default.
        network: The network mode and peers.

    Returns:
        Notes for the user (a Fast DDS configuration of theirs left in place, ...).
    """
    return net.apply(network, os.environ if environ is None else environ)


class Endpoint(NamedTuple):
    """One publisher or subscription of a topic.

    Attributes:
        node: Fully qualified node name (``/ns/name``).
        msg_type: Message type name, ``pkg/msg/Type``.
        kind: ``'publisher'`` or ``'subscription'``.
        qos: The endpoint's QoS profile as the graph reports it.
    """

    node: str
    msg_type: str
    kind: str
    qos: QoSProfile


class TopicInfo(NamedTuple):
    """A topic of the graph, without the inspector's own endpoints.

    Attributes:
        name: Fully qualified topic name.
        types: Message type names seen on the topic.
        publishers: Its publishers.
        subscriptions: Its subscriptions.
    """

    name: str
    types: tuple[str, ...]
    publishers: tuple[Endpoint, ...]
    subscriptions: tuple[Endpoint, ...]


class QosChoice(NamedTuple):
    """A subscription QoS chosen from the graph, with the reason for the user."""

    profile: QoSProfile
    source: str


def _duration_text(duration) -> str:
    ns = duration.nanoseconds
    if ns >= _INFINITE_NS or ns >= 2147483647 * 10 ** 9:
        return 'infinite'
    if ns == 0:
        return 'default'
    return f'{ns * 1e-9:g}s'


def qos_summary(qos: QoSProfile) -> str:
    """Return a one-line description of a QoS profile.

    Args:
        qos: A profile, for example ``Endpoint.qos``.

    Returns:
        For example ``RELIABLE TRANSIENT_LOCAL history=UNKNOWN deadline=infinite ...``.
    """
    history = qos.history.name
    if qos.history == HistoryPolicy.KEEP_LAST:
        history = f'KEEP_LAST({qos.depth})'
    return (f'{qos.reliability.name} {qos.durability.name} history={history} '
            f'deadline={_duration_text(qos.deadline)} '
            f'lifespan={_duration_text(qos.lifespan)} '
            f'liveliness={qos.liveliness.name} '
            f'lease={_duration_text(qos.liveliness_lease_duration)}')


def choose_qos(publishers: tuple[Endpoint, ...] | list[Endpoint],
               subscriptions: tuple[Endpoint, ...] | list[Endpoint] = (),
               depth: int = 10,
               reliability: str | None = None,
               durability: str | None = None) -> QosChoice:
    """Pick a subscription QoS that every offered publisher QoS satisfies.

    As ros2cli's ``choose_qos``: reliable only if every publisher is reliable,
    transient local only if every publisher is. With no publisher, mirror the
    subscriptions (a publisher they accept is accepted by us too); with
    neither, reliable and volatile. Explicit ``reliability`` /
    ``durability`` override the choice.

    Args:
        publishers: Publishers of the topic.
        subscriptions: Subscriptions of the topic.
        depth: History depth (keep last).
        reliability: ``'reliable'``, ``'best_effort'`` or None to choose.
        durability: ``'volatile'``, ``'transient_local'`` or None to choose.

    Returns:
        The profile and a word on where it came from.
    """
    pool, source = list(publishers), 'publishers'
    if not pool:
        pool, source = list(subscriptions), 'subscriptions'
    if pool:
        reliable = all(e.qos.reliability == ReliabilityPolicy.RELIABLE for e in pool)
        latched = all(e.qos.durability == DurabilityPolicy.TRANSIENT_LOCAL for e in pool)
    else:
        reliable, latched, source = True, False, 'defaults'
    if reliability is not None:
        reliable, source = reliability == 'reliable', 'options'
    if durability is not None:
        latched, source = durability == 'transient_local', 'options'
    profile = QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if latched
                    else DurabilityPolicy.VOLATILE))
    return QosChoice(profile, source)


def _fqn(namespace: str, name: str) -> str:
    return (namespace.rstrip('/') + '/' + name) if name else namespace


#: Seconds an interrupted session's teardown may take before the inspector ends anyway.
CLOSE_BOUND_S = 3.0


class Session:
    """A private rclpy context with one hidden node, used as a context manager.

    Args:
        namespace: Namespace of the node; relative topic names resolve under it.
        domain_id: ROS domain id, or None for ``ROS_DOMAIN_ID`` (default 0).
        network: The network boundary to start rclpy in (:mod:`neuroarm_ros.network`).
        interrupted: Asked at every turn of :meth:`spin_until`: the exception class of a
            stop requested meanwhile (a signal), raised there; None: go on.
    """

    def __init__(self, namespace: str = '', domain_id: int | None = None,
                 network: net.Network = net.DEFAULT_NETWORK,
                 interrupted: Callable[[], type[BaseException] | None] | None = None
                 ) -> None:
        """Remember the settings; rclpy starts in ``__enter__``."""
        self._namespace = namespace or '/'
        self._domain_id = domain_id
        self._network = network
        self._interrupted = interrupted
        self.context: Context | None = None
        self.node: Node | None = None
        self.executor: SingleThreadedExecutor | None = None

    def __enter__(self) -> Session:
        """Initialise rclpy, create the node and the executor."""
        configure_environment(network=self._network)
        self.context = Context()
        rclpy.init(context=self.context, domain_id=self._domain_id,
                   signal_handler_options=SignalHandlerOptions.NO)
        try:
            self.node = Node(f'_neuroarm_inspect_{os.getpid()}', namespace=self._namespace,
                             context=self.context, enable_rosout=False,
                             start_parameter_services=False)
            self.executor = SingleThreadedExecutor(context=self.context)
            self.executor.add_node(self.node)
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        """Tear down in the order executor, node, context; after Ctrl-C, for CLOSE_BOUND_S.

        Interrupted, the teardown runs in a thread that is given :data:`CLOSE_BOUND_S`: an
        inspector stopped by Ctrl-C ends then even if Fast DDS's teardown blocks (the
        process exits; its participant's lease then ends it for the graph).
        """
        if exc and exc[0] is not None and issubclass(exc[0], KeyboardInterrupt):
            import faulthandler
            faulthandler.dump_traceback_later(CLOSE_BOUND_S + 5.0, exit=False)
            closer = threading.Thread(target=self.close, name='inspect-close', daemon=True)
            closer.start()
            closer.join(CLOSE_BOUND_S)
            if not closer.is_alive():
                faulthandler.cancel_dump_traceback_later()
            return
        self.close()

    def close(self) -> None:
        """Release the executor, the node and the context (idempotent)."""
        if self.executor is not None:
            self.executor.shutdown(timeout_sec=1.0)
            self.executor = None
        if self.node is not None:
            self.node.destroy_node()
            self.node = None
        if self.context is not None:
            self.context.try_shutdown()
            self.context = None

    @property
    def own_name(self) -> str:
        """Fully qualified name of the inspector's node."""
        return _fqn(self.node.get_namespace(), self.node.get_name())

    def resolve(self, topic: str) -> str:
        """Expand and remap a topic name against the node's namespace.

        Raises:
            ValueError: If the name is no valid topic name.
        """
        try:
            return self.node.resolve_topic_name(topic)
        except Exception as exc:  # rclpy raises several types for bad names
            raise ValueError(f'invalid topic name {topic!r}: {exc}') from None

    def spin_until(self, done: Callable[[], bool], deadline: float | None,
                   step: float = 0.05) -> bool:
        """Spin the executor until ``done()`` or ``time.monotonic()`` passes ``deadline``.

        Returns:
            Whether ``done()`` became true.

        Raises:
            BaseException: what ``interrupted`` answers, once it answers one.
        """
        while True:
            stop = self._interrupted() if self._interrupted is not None else None
            if stop is not None:
                raise stop()
            if done():
                break
            now = time.monotonic()
            if deadline is not None and now >= deadline:
                return False
            timeout = step if deadline is None else max(0.0, min(step, deadline - now))
            try:
                self.executor.spin_once(timeout_sec=timeout)
            except ExternalShutdownException:
                raise KeyboardInterrupt from None
        return True

    def endpoints(self, topic: str) -> tuple[tuple[Endpoint, ...], tuple[Endpoint, ...]]:
        """Return the publishers and subscriptions of a topic, except the inspector's own."""
        own = self.own_name

        def convert(infos, kind):
            out = []
            for info in infos:
                node = _fqn(info.node_namespace, info.node_name)
                if node != own:
                    out.append(Endpoint(node, info.topic_type, kind, info.qos_profile))
            return tuple(out)

        return (convert(self.node.get_publishers_info_by_topic(topic), 'publisher'),
                convert(self.node.get_subscriptions_info_by_topic(topic), 'subscription'))

    def topic_types(self, topic: str) -> list[str]:
        """Return the types the graph knows for a fully qualified topic."""
        for name, types in self.node.get_topic_names_and_types():
            if name == topic:
                return list(types)
        return []

    def topics(self, include_hidden: bool = False, namespace: str | None = None
               ) -> list[TopicInfo]:
        """List the topics of the graph, sorted by name.

        Args:
            include_hidden: Also list hidden topics (a name part starting with ``_``).
            namespace: Only topics under this namespace (e.g. ``/arm1``).

        Returns:
            One record a topic that has at least one endpoint besides the inspector's.
        """
        prefix = None
        if namespace and namespace != '/':
            prefix = namespace.rstrip('/') + '/'
        out = []
        for name, types in sorted(self.node.get_topic_names_and_types()):
            if not include_hidden and topic_or_service_is_hidden(name):
                continue
            if prefix is not None and not name.startswith(prefix):
                continue
            pubs, subs = self.endpoints(name)
            if pubs or subs:
                out.append(TopicInfo(name, tuple(types), pubs, subs))
        return out

    def wait_discovery(self, seconds: float) -> None:
        """Spin for ``seconds`` so that discovery can fill in the graph.

        There is no sign that discovery is complete. A remote participant that
        misses our first announcements is found only at its next periodic
        announcement, every 3 s with Fast DDS's defaults (measured here: about
        half of the joins take 1-3 s), so a complete picture needs ~3 s.

        Args:
            seconds: How long to wait.
        """
        self.spin_until(lambda: False, time.monotonic() + seconds)

    def wait_for_publisher(self, topic: str, deadline: float | None) -> bool:
        """Wait until the topic has a publisher other than ours.

        Returns:
            Whether one appeared before ``deadline``.
        """
        return self.spin_until(lambda: bool(self.endpoints(topic)[0]), deadline)
