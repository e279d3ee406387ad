# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Message conversion: JointState by name, points in the shoulder frame, the marker picture.

Incoming JointState entries are matched by name, never by position: a message whose names
are not exactly the expected set (missing, unknown, duplicated) or whose arrays do not match
the names in length is refused with :class:`MessageRejected`; a reordered message is
reordered. Outgoing messages are preallocated and refilled each tick.
"""

from __future__ import annotations

from collections.abc import Sequence
import math

from geometry_msgs.msg import Point, PointStamped
import numpy as np
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from neuroarm_ros.nodes.simtime import set_stamp

__all__ = [
    'FRAME', 'GoalRejected', 'JointStateReader', 'JointStateWriter', 'MarkerPicture',
    'MessageRejected', 'goal_from_msg', 'point_from_msg',
]

#: The frame of every point: origin at the shoulder, x forward, z up (REP 103), metres.
FRAME = 'shoulder'
#: Frame ids accepted on input: the shoulder frame, or none given.
ACCEPTED_FRAMES = (FRAME, '')


class MessageRejected(ValueError):
    """An incoming message cannot be used; the message says why in one line."""


class GoalRejected(MessageRejected):
    """A goal message is not a valid goal (frame, finiteness, workspace)."""


class JointStateReader:
    """Reads named JointState arrays in a fixed order of expected names."""

    def __init__(self, names: Sequence[str], topic: str):
        """Expect exactly ``names`` on ``topic`` (the topic only names the error)."""
        self.names = tuple(names)
        self.topic = topic
        self._index = {name: i for i, name in enumerate(self.names)}
        self._last_names: list[str] | None = list(self.names)
        self._last_perm: np.ndarray | None = None

    def _permutation(self, names: list[str]) -> np.ndarray | None:
        """Index array taking message order to expected order; None for the same order."""
        if names == self._last_names:
            return self._last_perm
        n = len(self.names)
        if len(names) != n:
            raise MessageRejected(
                f'{self.topic}: {len(names)} names, expected {n} ({", ".join(self.names)})')
        if len(set(names)) != n:
            raise MessageRejected(f'{self.topic}: duplicated names {names}')
        unknown = [name for name in names if name not in self._index]
        if unknown:
            raise MessageRejected(
                f'{self.topic}: unknown names {unknown}, expected {list(self.names)}')
        perm = np.empty(n, dtype=np.intp)
        for i, name in enumerate(names):
            perm[self._index[name]] = i
        if np.array_equal(perm, np.arange(n)):
            perm = None
        self._last_names = list(names)
        self._last_perm = perm
        return perm

    def read(self, msg: JointState, field: str) -> np.ndarray:
        """The values of ``field`` (position, velocity, effort) in expected name order.

        Raises:
            MessageRejected: names do not match, the field's length differs, or a value
                is not finite.
        """
        perm = self._permutation(list(msg.name))
        values = np.array(getattr(msg, field), dtype=float)
        if values.shape[0] != len(self.names):
            raise MessageRejected(
                f'{self.topic}: {field} has {values.shape[0]} entries for '
                f'{len(self.names)} names')
        if not np.all(np.isfinite(values)):
            raise MessageRejected(f'{self.topic}: {field} holds a non-finite value')
        return values if perm is None else values[perm]


class JointStateWriter:
    """A preallocated JointState with fixed names, refilled and published each tick."""

    def __init__(self, names: Sequence[str], frame_id: str = ''):
        """Allocate the message once with ``names``."""
        self.msg = JointState()
        self.msg.name = list(names)
        self.msg.header.frame_id = frame_id

    def fill(self, ns: int, position: np.ndarray | None = None,
             velocity: np.ndarray | None = None, effort: np.ndarray | None = None) -> JointState:
        """Set the stamp (integer ns) and the given arrays; return the message."""
        msg = self.msg
        set_stamp(msg.header.stamp, ns)
        if position is not None:
            msg.position = position.tolist()
        if velocity is not None:
            msg.velocity = velocity.tolist()
        if effort is not None:
            msg.effort = effort.tolist()
        return msg


def point_from_msg(msg: PointStamped, topic: str) -> np.ndarray:
    """The (x, z) of a point in the shoulder frame (y is ignored: the arm is planar).

    Raises:
        MessageRejected: unknown frame or a non-finite coordinate.
    """
    if msg.header.frame_id not in ACCEPTED_FRAMES:
        raise MessageRejected(
            f'{topic}: frame {msg.header.frame_id!r} unknown, expected {FRAME!r}')
    x, y, z = msg.point.x, msg.point.y, msg.point.z
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        raise MessageRejected(f'{topic}: point ({x}, {y}, {z}) is not finite')
    return np.array([x, z])


def goal_from_msg(msg: PointStamped, arm) -> np.ndarray:
    """A validated goal (x, z) from a goal message.

    Raises:
        GoalRejected: unknown frame, non-finite or unreachable (the model's GoalError text).
    """
    try:
        point = point_from_msg(msg, 'goal')
        return arm.check_goal(point)
    except ValueError as exc:   # MessageRejected or the model's GoalError
        raise GoalRejected(str(exc)) from None


class MarkerPicture:
    """The stick figure (shoulder, elbow, wrist, hand) and the goal as a MarkerArray."""

    def __init__(self, frame_id: str = FRAME):
        """Allocate the two markers once."""
        arm = Marker()
        arm.header.frame_id = frame_id
        arm.ns = 'arm'
        arm.id = 0
        arm.type = Marker.LINE_STRIP
        arm.action = Marker.ADD
        arm.pose.orientation.w = 1.0
        arm.scale.x = 0.02
        arm.color = ColorRGBA(r=0.9, g=0.6, b=0.3, a=1.0)
        arm.points = [Point() for _ in range(4)]
        goal = Marker()
        goal.header.frame_id = frame_id
        goal.ns = 'goal'
        goal.id = 1
        goal.type = Marker.SPHERE
        goal.action = Marker.DELETE
        goal.pose.orientation.w = 1.0
        goal.scale.x = goal.scale.y = goal.scale.z = 0.03
        goal.color = ColorRGBA(r=0.2, g=0.8, b=0.2, a=1.0)
        self.arm = arm
        self.goal = goal
        self.msg = MarkerArray(markers=[arm, goal])

    def fill(self, ns: int, joints: np.ndarray, goal: np.ndarray | None) -> MarkerArray:
        """Set the joint points (4, 2) [x, z] and the goal (or none) for stamp ``ns``."""
        for marker in self.msg.markers:
            set_stamp(marker.header.stamp, ns)
        for point, (x, z) in zip(self.arm.points, joints.tolist()):
            point.x = x
            point.z = z
        if goal is None:
            self.goal.action = Marker.DELETE
        else:
            self.goal.action = Marker.ADD
            self.goal.pose.position.x = float(goal[0])
            self.goal.pose.position.z = float(goal[1])
        return self.msg
