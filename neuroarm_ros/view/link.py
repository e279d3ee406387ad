# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The view's rclpy side: one node that watches the graph, feeds the pictures and steers.

:class:`GraphLink` finds the arms of the graph (a namespace with ``joint_states`` and
``muscle_states``), and for each arm that the page looks at subscribes to ``joint_states``,
``muscle_states`` (best effort: a display needs no retransmission, and the plant's writer
keeps no history for it), ``goal`` (reliable, transient local, to get the goal in force)
and ``diagnostics``. It publishes goals exactly as ``neuroarm inspect goal`` does
(PointStamped, frame ``shoulder``, reliable, transient local, depth 1) and calls the
plant's ``reset`` and ``pause`` services. It also lists every topic with its type for the
Foxglove side and subscribes to a topic's raw CDR bytes only while a Foxglove client
subscribes to it.

Every subscription, publisher and service call is made in the executor's thread: other
threads (the HTTP server, the Foxglove server) hand work over with :meth:`GraphLink.submit`.
"""

from __future__ import annotations

from collections.abc import Callable
import concurrent.futures
import os
import queue
import threading
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger

from neuroarm_ros.nodes.convert import (ACCEPTED_FRAMES, FRAME, goal_from_msg, JointStateReader,
                                        MessageRejected)
from neuroarm_ros.nodes.diagnostics import parse_status
from neuroarm_ros.nodes.qos import DIAGNOSTICS_QOS, GOAL_QOS
from neuroarm_ros.nodes.simtime import stamp_ns
from neuroarm_ros.view.goals import goal_refusal
from neuroarm_ros.view.state import ArmView

__all__ = ['GraphLink', 'topic_name']

#: A display's subscription to the loop's 200 Hz signals: newest samples, no retransmission.
DISPLAY_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=50,
                         reliability=ReliabilityPolicy.BEST_EFFORT)

#: Seconds between two looks at the graph's topics.
DISCOVERY_PERIOD = 1.0


def topic_name(namespace: str, name: str) -> str:
    """The full name of topic ``name`` of the arm in ``namespace``."""
    return namespace.rstrip('/') + '/' + name


class _Arm:
    """The subscriptions, publisher and clients of one arm, and its :class:`ArmView`."""

    def __init__(self, link: GraphLink, namespace: str):
        arm = link.arm
        self.view = ArmView(arm, namespace)
        self.namespace = namespace
        self._js = JointStateReader(arm.joint_names, 'joint_states')
        self._ms = JointStateReader(arm.muscle_names, 'muscle_states')
        self._arm = arm
        self._on_hand = link.on_hand
        name = topic_name(namespace, '')
        self.goal_pub = link.create_publisher(PointStamped, name + 'goal', GOAL_QOS)
        self.reset = link.create_client(Trigger, name + 'reset')
        self.pause = link.create_client(SetBool, name + 'pause')
        link.create_subscription(JointState, name + 'joint_states', self._on_joint_states,
                                 DISPLAY_QOS)
        # Only the newest activations are shown: keep the bytes, decode when asked.
        self._muscle_bytes: bytes | None = None
        self._muscle_lock = threading.Lock()
        link.create_subscription(JointState, name + 'muscle_states', self._on_muscles,
                                 DISPLAY_QOS, raw=True)
        link.create_subscription(PointStamped, name + 'goal', self._on_goal, GOAL_QOS)
        link.create_subscription(DiagnosticArray, name + 'diagnostics', self._on_diagnostics,
                                 DIAGNOSTICS_QOS)

    def _on_joint_states(self, msg: JointState) -> None:
        try:
            q = self._js.read(msg, 'position')
            qd = self._js.read(msg, 'velocity')
        except MessageRejected:
            return
        self.view.on_joint_state(stamp_ns(msg.header.stamp), q, qd)
        if self._on_hand is not None:
            self._on_hand(self.namespace, self.view)

    def _on_muscles(self, data: bytes) -> None:
        self._muscle_bytes = data

    def refresh(self) -> None:
        """Decode the newest ``muscle_states`` into the picture (any thread)."""
        with self._muscle_lock:
            data, self._muscle_bytes = self._muscle_bytes, None
            if data is None:
                return
            try:
                self.view.on_activations(
                    self._ms.read(deserialize_message(data, JointState), 'position'))
            except MessageRejected:
                return

    def _on_goal(self, msg: PointStamped) -> None:
        point = (float(msg.point.x), float(msg.point.z))
        try:
            self.view.on_goal(goal_from_msg(msg, self._arm))
        except ValueError as exc:
            cause = None if msg.header.frame_id not in ACCEPTED_FRAMES else goal_refusal(
                self._arm, *point)
            self.view.on_goal(None, cause or str(exc), point)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            kind = status.name.rsplit('/', 1)[-1]
            values = parse_status(status)
            if kind == 'plant':
                self.view.on_plant_diagnostics(values)
            elif kind == 'posture_network':
                self.view.on_posture_diagnostics(values)
            elif kind == 'goal_publisher':
                self.view.on_goal_publisher_diagnostics(values)


class GraphLink(Node):
    """The view's node; see the module docstring."""

    def __init__(self, arm, context=None, on_topics: Callable[[dict], None] | None = None,
                 on_hand: Callable[[str, ArmView], None] | None = None):
        """Join the graph of ``context``.

        Args:
            arm: the model (kinematics, workspace, names) to draw the arms with.
            context: the rclpy context (its domain is the graph's).
            on_topics: called in the executor thread with ``{topic: type}`` whenever the
                graph's topics change (the Foxglove side advertises them).
            on_hand: called in the executor thread with the namespace and the arm's picture
                after each new ``joint_states`` sample (the Foxglove side's hand speed).
        """
        super().__init__(f'neuroarm_view_{os.getpid()}', context=context)
        self.arm = arm
        self._arms: dict[str, _Arm] = {}
        self._arms_lock = threading.Lock()
        self._namespaces: list[str] = []
        self._topics: dict[str, str] = {}
        self._on_topics = on_topics
        self.on_hand = on_hand
        self._raw: dict[str, Any] = {}
        self._raw_users: dict[str, int] = {}
        self._todo: queue.SimpleQueue = queue.SimpleQueue()
        self.create_timer(0.05, self._drain)
        self.create_timer(DISCOVERY_PERIOD, self._discover)

    # --- work handed over from other threads -----------------------------------------------
    def submit(self, work: Callable[[], Any]) -> concurrent.futures.Future:
        """Run ``work()`` in the executor thread; its result (or error) in the future."""
        future: concurrent.futures.Future = concurrent.futures.Future()
        self._todo.put((work, future))
        return future

    def _drain(self) -> None:
        while True:
            try:
                work, future = self._todo.get_nowait()
            except queue.Empty:
                return
            try:
                future.set_result(work())
            except Exception as exc:   # noqa: B902 - handed to the caller
                future.set_exception(exc)

    # --- the graph --------------------------------------------------------------------------
    def _discover(self) -> None:
        topics = {name: types[0] for name, types in self.get_topic_names_and_types()
                  if types and not any(part.startswith('_') for part in name.split('/'))}
        arms = sorted(
            name[:-len('/joint_states')] or '/' for name, kind in topics.items()
            if name.endswith('/joint_states') and kind == 'sensor_msgs/msg/JointState'
            and topics.get(name[:-len('joint_states')] + 'muscle_states')
            == 'sensor_msgs/msg/JointState')
        self._namespaces = arms
        if topics != self._topics:
            self._topics = topics
            if self._on_topics is not None:
                self._on_topics(dict(topics))

    @property
    def namespaces(self) -> list[str]:
        """The namespaces of the arms found in the graph, sorted."""
        return list(self._namespaces)

    @property
    def topics(self) -> dict[str, str]:
        """Every (not hidden) topic of the graph with its first type."""
        return dict(self._topics)

    def arm_view(self, namespace: str) -> ArmView:
        """The picture of the arm in ``namespace``, subscribing to it the first time.

        Call from the executor thread (or through :meth:`submit`).
        """
        with self._arms_lock:
            found = self._arms.get(namespace)
            if found is None:
                found = self._arms[namespace] = _Arm(self, namespace)
            return found.view

    def existing_view(self, namespace: str) -> ArmView | None:
        """The picture of ``namespace`` if it is being followed, else None (any thread)."""
        with self._arms_lock:
            found = self._arms.get(namespace)
        if found is None:
            return None
        found.refresh()
        return found.view

    # --- steering ---------------------------------------------------------------------------
    def publish_goal(self, namespace: str, x: float, z: float) -> str:
        """Publish goal (x, z) m to the arm of ``namespace`` as ``neuroarm inspect goal`` does.

        Returns:
            The topic it went to.
        """
        self.arm_view(namespace)
        arm = self._arms[namespace]
        msg = PointStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = FRAME
        msg.point.x = float(x)
        msg.point.y = 0.0
        msg.point.z = float(z)
        arm.goal_pub.publish(msg)
        return topic_name(namespace, 'goal')

    def call_service(self, namespace: str, which: str, data: bool = False,
                     done: Callable[[bool, str], None] | None = None) -> None:
        """Call the plant's ``reset`` or ``pause`` (``data``: pause or resume).

        ``done(success, message)`` is called when it answers, or at once with False when the
        service is not there.
        """
        self.arm_view(namespace)
        arm = self._arms[namespace]
        client = arm.reset if which == 'reset' else arm.pause
        name = topic_name(namespace, which)
        if not client.service_is_ready():
            if done is not None:
                done(False, f'service {name} is not available (is the plant running?)')
            return
        request = Trigger.Request() if which == 'reset' else SetBool.Request(data=bool(data))
        future = client.call_async(request)
        if done is not None:
            def answered(fut) -> None:
                result = fut.result()
                done(bool(result.success), result.message or name)
            future.add_done_callback(answered)

    # --- raw subscriptions for Foxglove -----------------------------------------------------
    def want_raw(self, topic: str, sink: Callable[[bytes], None] | None) -> None:
        """Count one more (``sink`` given) or one fewer (None) user of ``topic``'s bytes.

        The first user subscribes (QoS matched to the publishers, as ``neuroarm inspect``
        does); the last one leaving unsubscribes. Call from the executor thread.
        """
        from neuroarm_ros.inspect.graph import choose_qos, Endpoint
        from neuroarm_ros.inspect.message import import_message_type
        users = self._raw_users.get(topic, 0) + (1 if sink is not None else -1)
        self._raw_users[topic] = max(users, 0)
        if users > 0 and topic not in self._raw:
            kind = self._topics.get(topic)
            if kind is None:
                return
            pubs = [Endpoint(i.node_name, i.topic_type, 'publisher', i.qos_profile)
                    for i in self.get_publishers_info_by_topic(topic)
                    if i.node_name != self.get_name()]
            qos = choose_qos(pubs, depth=100).profile
            self._raw[topic] = self.create_subscription(
                import_message_type(kind), topic, sink, qos, raw=True)
        elif users <= 0 and topic in self._raw:
            self.destroy_subscription(self._raw.pop(topic))
