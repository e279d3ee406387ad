# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The Foxglove WebSocket side of the view, through ``foxglove-sdk``.

Every topic of the graph becomes a channel named as the topic (``/joint_states``), with
the schema ``pkg/msg/Type`` in ``ros2msg`` encoding (:mod:`.schema`) and messages in
``cdr``: the bytes rclpy receives, untouched, so Foxglove and Lichtblick decode them as
they decode a ROS 2 bag. A topic is subscribed to in the graph only while a client
subscribes to its channel. Clients may publish (the Publish panel) on topics whose type
is installed; a message on ``goal`` then goes out with the goal's QoS.

One channel is the view's own: ``/neuroarm_view/hand_speed`` (JSON: simulation time ``t`` s,
hand ``x``, ``z`` m and tangential ``speed`` m/s of every ``joint_states`` sample of the arms
the view follows, with their ``namespace``), since no topic of the graph carries the speed.
"""

from __future__ import annotations

import threading
import time

import foxglove
from foxglove.websocket import Capability, ChannelView, Client, ClientChannel

from neuroarm_ros.view.link import GraphLink
from neuroarm_ros.view.schema import ros2msg_schema, SchemaError

__all__ = ['FoxgloveServer', 'HAND_SPEED_TOPIC']

#: The view's own channel: the hand's speed, computed from ``joint_states``.
HAND_SPEED_TOPIC = '/neuroarm_view/hand_speed'

_HAND_SPEED_SCHEMA = {
    'type': 'object', 'title': 'neuroarm hand speed',
    'properties': {'namespace': {'type': 'string'},
                   't': {'type': 'number', 'description': 'simulation time, s'},
                   'x': {'type': 'number', 'description': 'hand forward, m (frame shoulder)'},
                   'z': {'type': 'number', 'description': 'hand up, m (frame shoulder)'},
                   'speed': {'type': 'number', 'description': 'tangential speed, m/s'}}}


class FoxgloveServer:
    """A Foxglove WebSocket server showing the topics of a :class:`GraphLink`."""

    def __init__(self, port: int, host: str = '127.0.0.1'):
        """Bind ``host:port`` (0: a free port) and start serving.

        Raises:
            OSError: the port cannot be bound (in use).
        """
        self.link: GraphLink | None = None
        self._context = foxglove.Context()
        self._channels: dict[str, foxglove.Channel] = {}
        self._client_channels: dict[tuple[int, int], ClientChannel] = {}
        self._publishers: dict[str, object] = {}
        self._lock = threading.Lock()
        try:
            self._server = foxglove.start_server(
                name='neuroarm view', host=host, port=port, context=self._context,
                capabilities=[Capability.ClientPublish], supported_encodings=['cdr'],
                server_listener=self)
        except RuntimeError as exc:
            reason = str(exc).split(': ', 1)[-1]
            if 'in use' in reason:
                reason = 'the port is in use'
            raise OSError(f'cannot serve Foxglove on {host}:{port}: {reason}') from None
        self.host = host
        self._hand = foxglove.Channel(HAND_SPEED_TOPIC, schema=_HAND_SPEED_SCHEMA,
                                      message_encoding='json', context=self._context)

    @property
    def port(self) -> int:
        """The port served."""
        return int(self._server.port)

    @property
    def url(self) -> str:
        """``ws://host:port``."""
        return f'ws://{self.host}:{self.port}'

    def on_topics(self, topics: dict[str, str]) -> None:
        """Advertise a channel for every topic (and close those gone); the link calls it."""
        with self._lock:
            for topic in [t for t in self._channels if t not in topics]:
                self._channels.pop(topic).close()
            for topic, kind in topics.items():
                current = self._channels.get(topic)
                if topic == HAND_SPEED_TOPIC:
                    continue
                if current is not None and current.schema_name() == kind:
                    continue
                if current is not None:
                    current.close()
                try:
                    text = ros2msg_schema(kind)
                except SchemaError:
                    continue
                schema = foxglove.Schema(name=kind, encoding='ros2msg', data=text.encode())
                self._channels[topic] = foxglove.Channel(
                    topic, schema=schema, message_encoding='cdr', context=self._context)

    def on_hand(self, namespace: str, view) -> None:
        """Log the arm's newest hand sample on the hand speed channel (if anyone listens)."""
        if not self._hand.has_sinks():
            return
        sample = view.last_sample()
        if sample is not None:
            _, t, x, z, speed = sample
            self._hand.log({'namespace': namespace, 't': t, 'x': x, 'z': z, 'speed': speed},
                           log_time=time.time_ns())

    # --- ServerListener ---------------------------------------------------------------------
    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        """A client subscribed: subscribe to the topic's bytes (first client)."""
        target = self._channels.get(channel.topic)
        if target is None or self.link is None:
            return

        def sink(data: bytes, target=target) -> None:
            target.log(bytes(data), log_time=time.time_ns())
        self.link.submit(lambda: self.link.want_raw(channel.topic, sink))

    def on_unsubscribe(self, client: Client, channel: ChannelView) -> None:
        """A client left a channel: unsubscribe when it was the last."""
        if self.link is not None:
            self.link.submit(lambda: self.link.want_raw(channel.topic, None))

    def on_client_advertise(self, client: Client, channel: ClientChannel) -> None:
        """A client will publish on ``channel.topic``."""
        with self._lock:
            self._client_channels[(client.id, channel.id)] = channel

    def on_client_unadvertise(self, client: Client, client_channel_id: int) -> None:
        """A client stopped publishing."""
        with self._lock:
            self._client_channels.pop((client.id, client_channel_id), None)

    def on_message_data(self, client: Client, client_channel_id: int, data: bytes) -> None:
        """A client published a CDR message: send it to the graph."""
        with self._lock:
            channel = self._client_channels.get((client.id, client_channel_id))
        if channel is None or self.link is None or channel.encoding != 'cdr':
            return
        payload = bytes(data)
        self.link.submit(lambda: self._publish(channel.topic, channel.schema_name, payload))

    def _publish(self, topic: str, kind: str, payload: bytes) -> None:
        from neuroarm_ros.inspect.message import import_message_type
        from neuroarm_ros.nodes.qos import GOAL_QOS
        topic = topic if topic.startswith('/') else '/' + topic
        pub = self._publishers.get(topic)
        if pub is None:
            qos = GOAL_QOS if topic.rsplit('/', 1)[-1] == 'goal' else 10
            pub = self._publishers[topic] = self.link.create_publisher(
                import_message_type(kind), topic, qos)
        pub.publish(payload)

    def stop(self) -> None:
        """Stop serving."""
        self._server.stop()
