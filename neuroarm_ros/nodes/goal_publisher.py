# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The goal publisher node: a sequence of reach goals, one after the other.

The goals come from parameter ``goal`` ([x, z] in metres, frame ``shoulder``) if set, else
from the YAML file ``goals_file`` (default: the shipped ``config/goals.yaml``). Every goal is
checked against the arm's workspace at start-up; a bad one refuses the start.

The current goal is published on ``goal`` (reliable, transient local, depth 1), stamped with
the tick it takes effect at in the posture network (docs/TIMING.md): 0 for the first goal,
else ``goal_lead`` after the tick after the last ``hand`` message. The lead keeps the switch
at that tick in lockstep, where the networks compute ticks ahead of the plant's state by the
loop delays; a reach's time counts from the stamp. The node moves on when the hand has stayed
within ``tolerance`` of the goal for ``settle_time`` of simulation time (reached), or when
``timeout`` of simulation time has passed since the goal was published (timed out), and logs
each reach's outcome. After the last goal it starts again (``loop``) or stays at the last goal
and reports ``done`` in diagnostics (and exits, with ``exit_when_done``). A plant reset (hand
stamps jumping backwards) restarts the sequence from its first goal.
"""

from __future__ import annotations

from pathlib import Path
import sys
from typing import NamedTuple

from geometry_msgs.msg import PointStamped
import numpy as np
import yaml

from neuroarm_ros.model.config import safe_load
from neuroarm_ros.nodes import chaos
from neuroarm_ros.nodes.cdr import PointDecoder
from neuroarm_ros.nodes.common import ArmNode, run_node, StartupError
from neuroarm_ros.nodes.convert import FRAME, MessageRejected
from neuroarm_ros.nodes.diagnostics import OK
from neuroarm_ros.nodes.params import ParamSpec
from neuroarm_ros.nodes.qos import topic_qos
from neuroarm_ros.nodes.simtime import set_stamp

__all__ = ['GoalPublisher', 'Reach', 'load_goals', 'main']


class Reach(NamedTuple):
    """The outcome of one reach."""

    index: int            #: position in the sequence, from 0
    goal: tuple           #: (x, z) m
    reached: bool         #: settled within tolerance (else timed out)
    time: float           #: s of simulation time from the goal to the outcome
    error: float          #: m, hand to goal at the outcome

    def describe(self, total: int) -> str:
        """One line for the log: ``reach 1/3 (0.450, 0.200) m: reached in 1.23 s, ...``."""
        verdict = 'reached' if self.reached else 'timed out'
        return (f'reach {self.index + 1}/{total} ({self.goal[0]:.3f}, {self.goal[1]:.3f}) m: '
                f'{verdict} after {self.time:.2f} s, error {self.error * 1e3:.1f} mm')


def load_goals(path: str | Path, arm) -> list[np.ndarray]:
    """The goals of a goals YAML file (``goals: [[x, z], ...]``, frame shoulder), checked.

    Raises:
        StartupError: unreadable file, wrong shape, or a goal the arm cannot reach.
    """
    path = Path(path)
    try:
        data = safe_load(path.read_text(encoding='utf-8'))
    except (OSError, yaml.YAMLError) as exc:
        raise StartupError(f'{path}: cannot read goals: {str(exc).splitlines()[0]}') from None
    if not isinstance(data, dict) or not isinstance(data.get('goals'), list) \
            or not data['goals']:
        raise StartupError(f'{path}: expected a mapping with a non-empty list "goals: '
                           '[[x, z], ...]" (metres, frame shoulder)')
    frame = data.get('frame', FRAME)
    if frame != FRAME:
        raise StartupError(f'{path}: frame {frame!r} unknown, expected {FRAME!r}')
    goals = []
    for i, entry in enumerate(data['goals']):
        try:
            goals.append(arm.check_goal(entry))
        except ValueError as exc:
            raise StartupError(f'{path}: goal {i + 1}: {exc}') from None
    return goals


class GoalPublisher(ArmNode):
    """Publishes goals in turn, judging each reach from the hand position."""

    NAME = 'goal_publisher'
    PARAMS = (
        ParamSpec('goal', 'double_array',
                  '[m] one goal [x, z] in frame shoulder (empty = use goals_file)',
                  read_only=True),
        ParamSpec('goals_file', 'string',
                  '[path] goals YAML ("" = the shipped config/goals.yaml)', read_only=True),
        ParamSpec('tolerance', 'double', '[m] hand-goal distance counting as reached',
                  low=0.0005, high=0.2),
        ParamSpec('settle_time', 'double',
                  '[s] simulation time the hand must stay within tolerance', low=0.0, high=60.0),
        ParamSpec('timeout', 'double',
                  '[s] simulation time after which a reach is given up', low=0.1, high=3600.0),
        ParamSpec('goal_lead', 'double',
                  '[s] simulation time from the hand state that ended a reach to the tick the '
                  'next goal takes effect at (its stamp)', low=0.0, high=60.0),
        ParamSpec('loop', 'bool', 'start the sequence again after the last goal'),
        ParamSpec('exit_when_done', 'bool',
                  'exit the node after the last goal (when not looping)'),
    )

    def __init__(self, arm=None, **kwargs):
        """Load and check the goals, publish the first."""
        super().__init__(arm, **kwargs)
        if self.p['goal']:
            try:
                self.goals = [self.arm.check_goal(self.p['goal'])]
            except ValueError as exc:
                message = f'{self.get_name()}: parameter goal: {exc}'
                self.destroy_node()
                raise StartupError(message) from None
        else:
            path = self.p['goals_file']
            if not path:
                from neuroarm_ros.model.config import config_dir
                path = config_dir() / 'goals.yaml'
            try:
                self.goals = load_goals(path, self.arm)
            except StartupError:
                self.destroy_node()
                raise
        self._pub = self.create_publisher(PointStamped, 'goal', topic_qos('goal'))
        self._hand_reader = PointDecoder('hand', FRAME)     # raw: no message object a tick
        self.create_subscription(PointStamped, 'hand', self._on_hand, topic_qos('hand'),
                                 raw=True)
        self._msg = PointStamped()
        self._msg.header.frame_id = FRAME
        self.reaches: list[Reach] = []
        self.done = False
        self._last_ns = -1
        self.t_ns = 0
        chaos.instrument(self, chaos.for_node(self))
        self._start(0)

    def _start(self, index: int) -> None:
        """Publish goal ``index`` now."""
        self.index = index
        self.goal = self.goals[index]
        stamp = 0
        if self._last_ns >= 0:
            lead = int(round(self.p['goal_lead'] / self.dt)) * self.dt_ns
            stamp = self._last_ns + self.dt_ns + lead
        self._goal_ns: int | None = None if self._last_ns < 0 else stamp
        self._settled_ns: int | None = None
        msg = self._msg
        set_stamp(msg.header.stamp, stamp)
        msg.point.x = float(self.goal[0])
        msg.point.z = float(self.goal[1])
        self._pub.publish(msg)

    def _on_hand(self, data: bytes) -> None:
        try:
            ns, hand = self._hand_reader.decode(data)
        except MessageRejected:
            return
        if ns < self._last_ns:
            self.get_logger().info('plant reset: goal sequence from the start')
            self._last_ns = ns
            self.done = False
            self._start(0)
        self._last_ns = ns
        self.t_ns = ns
        if self.done:
            return
        if self._goal_ns is None:
            self._goal_ns = ns
        error = float(np.hypot(*(hand - self.goal)))
        if error <= self.p['tolerance']:
            if self._settled_ns is None:
                self._settled_ns = ns
            if ns - self._settled_ns >= self.p['settle_time'] * 1e9:
                self._outcome(True, ns, error)
                return
        else:
            self._settled_ns = None
        if ns - self._goal_ns >= self.p['timeout'] * 1e9:
            self._outcome(False, ns, error)

    def _outcome(self, reached: bool, ns: int, error: float) -> None:
        reach = Reach(self.index, (float(self.goal[0]), float(self.goal[1])), reached,
                      (ns - self._goal_ns) * 1e-9, error)
        self.reaches.append(reach)
        text = reach.describe(len(self.goals))
        self.get_logger().info(text)
        if self.index + 1 < len(self.goals):
            self._start(self.index + 1)
        elif self.p['loop']:
            self._start(0)
        else:
            self.done = True
        self.publish_diagnostics()
        if self.done and self.p['exit_when_done'] and not self.finished.done():
            self.finished.set_result(True)

    def publish_diagnostics(self, periodic: bool = False) -> None:
        """Publish the goal in force and the reach outcomes so far."""
        values = {'goal_index': self.index, 'goals': len(self.goals),
                  'goal_x_m': float(self.goal[0]), 'goal_z_m': float(self.goal[1]),
                  'reaches': len(self.reaches),
                  'reached': sum(r.reached for r in self.reaches),
                  'timed_out': sum(not r.reached for r in self.reaches),
                  'done': self.done, 'sim_time_s': self.t_ns * 1e-9}
        if self.reaches:
            values['last_reach'] = self.reaches[-1].describe(len(self.goals))
        message = 'done' if self.done else f'goal {self.index + 1}/{len(self.goals)}'
        self.diagnostics.publish(self.t_ns, OK, message, values)


def main(args: list[str] | None = None) -> int:
    """Run the goal publisher node."""
    return run_node(GoalPublisher, args)


if __name__ == '__main__':
    sys.exit(main())
