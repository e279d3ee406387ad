# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The posture network node: neural joint angles u (Eq. 10*) and torque command N (Eq. 11).

Tick k (the plant's ``joint_states`` and ``hand`` stamped t_k, matched by stamp):

* T_fb = feedback_torque(T_k, y_k), y_k = the motor command the plant stepped with into
  tick k, the ``motor_command`` stamped t_{command_tick(k - 1)} (:mod:`.pacing`). The network
  waits for it, in both modes: it is released by the command, by a later ``joint_states``
  tick (the plant stepped on without the loop: its commands were stale) or after
  ``input_timeout`` of wall time; the last two use the freshest command and count
  ``waited_out``. So realtime computes what lockstep computes (docs/TIMING.md);
* publish ``posture_state`` = u_k stamped t_k (the state at that time);
* u_{k+1} = posture_step(u_k, q_k, hand_k, T_fb, goal, t_k - t_goal_set, w, dt, origin,
  t_goal_set - t_sequence, qd_k);
* publish ``torque_command`` effort = N_k = torque_command(u_{k+1}, q_k, w, qd_k), stamped t_k
  (qd_k, the joint_states velocity, is read only when the network's ``damping`` is set).

The network starts at u_0 = q_0. A goal (``goal``, PointStamped in frame ``shoulder``) takes
effect at the first tick whose time is at or after its stamp (the goal publisher stamps a
goal with the tick after the hand state it judged). A goal that arrives when that tick has
already been computed (an unstamped goal, or a late one: counted ``late_goals``), or whose
stamp lies more than 1 s of simulation ahead of the newest tick (a wall-clock stamp), takes
effect at the next tick computed. The tick is recorded (``goal_tick`` in diagnostics,
:attr:`PostureNetwork.goal_ticks`). t_goal_set is that tick's time and
w = arm.weight(goal, hand at that tick) and origin = (g - alpha)(u at that tick), the delta
term's origin (docs/MODEL.md "The delta term"). t_sequence, where the delta clock starts, is
the time the first goal took effect: later goals continue its movement sequence (docs/MODEL.md
"The delta clock"). Goals that are not finite, not reachable, in another frame, or that come
faster than ``max_goal_rate`` (wall time) are refused with a warning and counted; the last
valid goal stays. The network waits for its first goal before it computes its first tick
(in both modes, so that a realtime run starts as a lockstep run does; the plant, without
commands, goes stale and holds the rest posture with y = 0 meanwhile).

A gap of more than ``outage_timeout`` between the stamps of motor commands (simulation time:
a pause of the plant is no outage) is an outage of the motoneuron network (the plant has
stepped with y = 0): when commands return, the goal is applied anew at the next tick, as a
later goal of the same sequence (kappa(t) restarts, w and the origin are taken anew). Without
this, an outage of more than about 0.4 s left the arm 10-22 cm off the goal, muscles
saturated (docs/MODEL.md "Outages").

A tick stamped earlier than the last one seen is a reset of the plant: u, the goal's time, its
origin, the delta clock and the buffers start again (the goal is re-applied, its origin taken
anew). A tick received twice (lockstep resend) is answered again with the same messages.
"""

from __future__ import annotations

import sys

from geometry_msgs.msg import PointStamped
import numpy as np
from sensor_msgs.msg import JointState

from neuroarm_ros.nodes.common import ArmNode, run_node, STEADY
from neuroarm_ros.nodes.convert import (
    goal_from_msg, JointStateReader, JointStateWriter, point_from_msg)
from neuroarm_ros.nodes.diagnostics import InputCounters
from neuroarm_ros.nodes.pacing import command_tick
from neuroarm_ros.nodes.params import ParamSpec
from neuroarm_ros.nodes.qos import GOAL_QOS, SIGNAL_QOS
from neuroarm_ros.nodes.simtime import stamp_ns, wall_ns

__all__ = ['PostureNetwork', 'main']

#: Ticks kept waiting for a matching partner message.
_KEEP = 64
#: ns of simulation: a goal stamped further ahead of the newest tick is not in simulation
#: time (a wall-clock stamp) and takes effect at the next tick.
_GOAL_LEAD_MAX = 1_000_000_000


class PostureNetwork(ArmNode):
    """Integrates u from joint states, hand, goal and motor command; outputs N."""

    NAME = 'posture_network'
    PARAMS = (
        ParamSpec('max_goal_rate', 'double',
                  '[Hz] goals arriving faster than this (wall time) are refused',
                  low=0.01, high=1000.0),
        ParamSpec('input_timeout', 'double',
                  '[s] wall time to wait for the motor command of the previous tick before '
                  'computing with the freshest one', low=0.001, high=600.0),
        ParamSpec('outage_timeout', 'double',
                  '[s] a gap in the stamps of the motor commands longer than this '
                  '(simulation time, so a pause is none) is an outage of the motoneurons; when '
                  'they return the goal is applied anew', low=0.001, high=60.0),
    )

    def __init__(self, arm=None, **kwargs):
        """Set up topics; the network state starts at the first tick."""
        super().__init__(arm, **kwargs)
        arm = self.arm
        self._js_reader = JointStateReader(arm.joint_names, 'joint_states')
        self._cmd_reader = JointStateReader(arm.muscle_names, 'motor_command')
        self._state_out = JointStateWriter(arm.joint_names)
        self._torque_out = JointStateWriter(arm.joint_names)
        self._pub_state = self.create_publisher(JointState, 'posture_state', SIGNAL_QOS)
        self._pub_torque = self.create_publisher(JointState, 'torque_command', SIGNAL_QOS)
        self.create_subscription(JointState, 'joint_states', self._on_joint_states, SIGNAL_QOS)
        self.create_subscription(PointStamped, 'hand', self._on_hand, SIGNAL_QOS)
        self.create_subscription(JointState, 'motor_command', self._on_command, SIGNAL_QOS)
        self.create_subscription(PointStamped, 'goal', self._on_goal, GOAL_QOS)
        self.create_timer(0.01, self._on_timer, clock=STEADY)
        self.goal: np.ndarray | None = None
        self._next_goal: np.ndarray | None = None
        self._next_goal_ns = -1          # stamp from which it applies (-1: the next tick)
        self._goal_wall = 0
        self.accepted_goals = 0
        self.late_goals = 0
        #: (tick, goal) of every goal that took effect since start or reset
        self.goal_ticks: list[tuple[int, tuple[float, float]]] = []
        self.inputs = InputCounters(('joint_states', 'hand', 'motor_command', 'goal'),
                                    self.get_logger())
        self.rejected = self.inputs.rejected
        self.skipped = 0
        self.waited_out = 0
        self.resets = 0
        self.outages = 0
        self._restart()
        self._latest_js = -1

    def _restart(self) -> None:
        """Forget the network state and buffers (start-up, plant reset)."""
        self.u: np.ndarray | None = None
        self.w = self.arm.network.w_up
        self.t_goal_ns: int | None = None
        self.t_sequence_ns: int | None = None     # when the first goal took effect
        self.origin: np.ndarray | None = None     # (g - alpha)(u) when the goal took effect
        if self.goal is not None and self._next_goal is None:
            self._next_goal = self.goal      # the goal applies anew from the rest posture
            self._next_goal_ns = -1
        self.goal_ticks = []
        self._js: dict[int, tuple[np.ndarray, np.ndarray, int]] = {}
        self._hands: dict[int, np.ndarray] = {}
        self._ys: dict[int, np.ndarray] = {}
        self._cmd_ns: int | None = None           # stamp of the latest motor command
        self._y = np.zeros(len(self.arm.muscle_names))
        self._done_ns = -1
        self.t_ns = 0

    # --- inputs -----------------------------------------------------------------------------
    def _on_joint_states(self, msg: JointState) -> None:
        ns = stamp_ns(msg.header.stamp)
        read = self.inputs.read('joint_states', lambda: self._read_joint_states(msg))
        if read is None:
            return
        q, qd, torque = read
        if ns < self._latest_js:
            self.resets += 1
            self._restart()
        if ns == self._done_ns:
            self._resend()
            return
        self._latest_js = ns
        self._js[ns] = (q, qd, torque, wall_ns())
        self._try_pending()

    def _read_joint_states(self, msg: JointState):
        """(q, qd, T) of a joint_states message; qd only with the damping term (else None)."""
        qd = self._js_reader.read(msg, 'velocity') if self.arm.network.damping else None
        return (self._js_reader.read(msg, 'position'), qd, self._js_reader.read(msg, 'effort'))

    def _on_hand(self, msg: PointStamped) -> None:
        ns = stamp_ns(msg.header.stamp)
        hand = self.inputs.read('hand', lambda: point_from_msg(msg, 'hand'))
        if hand is None:
            return
        if ns > self._latest_js + 2 * self.dt_ns or ns <= self._done_ns:
            return      # from before a reset, or already used
        self._hands[ns] = hand
        self._try_pending()

    def _on_command(self, msg: JointState) -> None:
        ns = stamp_ns(msg.header.stamp)
        y = self.inputs.read('motor_command', lambda: self._cmd_reader.read(msg, 'position'))
        if y is None:
            return
        if ns > self._latest_js:
            return      # from before a reset
        if (self._cmd_ns is not None and self.goal is not None
                and ns - self._cmd_ns > self.p['outage_timeout'] * 1e9):
            self.outages += 1     # the plant stepped without the motoneurons: reach anew
            self.get_logger().warning(
                f'motor commands back after {(ns - self._cmd_ns) * 1e-9:.2f} s of simulation '
                'without them: the goal applies anew')
            if self._next_goal is None:
                self._next_goal = self.goal
                self._next_goal_ns = -1
        self._cmd_ns = max(ns, self._cmd_ns or 0)
        self._y = y
        self._ys[ns] = y
        self._try_pending()

    def _on_goal(self, msg: PointStamped) -> None:
        # A bad goal is refused for what is wrong with it; a good one may then be too soon.
        goal = self.inputs.read('goal', lambda: goal_from_msg(msg, self.arm))
        if goal is None:
            return
        now = wall_ns()
        if now - self._goal_wall < 1e9 / self.p['max_goal_rate']:
            self.inputs.reject('goal', 'goal refused: more than '
                               f'{self.p["max_goal_rate"]:g} goals/s')
            return
        self._goal_wall = now
        self.accepted_goals += 1
        current = self._next_goal if self._next_goal is not None else self.goal
        if current is not None and np.array_equal(goal, current):
            return
        self._next_goal = goal
        self._next_goal_ns = self._goal_stamp(stamp_ns(msg.header.stamp))
        self._try_pending()

    def _goal_stamp(self, ns: int) -> int:
        """The time of the tick a goal stamped ``ns`` takes effect at (-1: the next tick)."""
        tick_ns = -(-ns // self.dt_ns) * self.dt_ns        # the first tick at or after it
        if tick_ns > max(self._latest_js, 0) + _GOAL_LEAD_MAX:
            return -1                                      # not a simulation time
        if tick_ns <= self._done_ns:
            self.late_goals += 1                           # its tick is computed already
            return -1
        return tick_ns

    # --- one tick ---------------------------------------------------------------------------
    def _try_pending(self, timed_out: bool = False) -> None:
        """Compute the buffered ticks in order, as far as their inputs allow.

        ``timed_out``: waited ``input_timeout``; a tick still missing its hand is skipped.
        """
        for ns in sorted(self._js):
            if ns <= self._done_ns:
                continue
            if self._try(ns, timed_out):
                timed_out = False
            elif not (timed_out and ns not in self._hands):
                return

    def _try(self, ns: int, timed_out: bool = False) -> bool:
        """Compute tick ``ns`` if its inputs are complete; whether it was computed."""
        if ns <= self._done_ns or ns not in self._js or ns not in self._hands:
            return False
        if self.goal is None and self._next_goal is None:
            return False     # the network starts with the first goal
        y = self._y
        if self._done_ns == ns - self.dt_ns:
            prev = self._ys.get(command_tick(ns // self.dt_ns - 1) * self.dt_ns)
            if prev is not None:
                y = prev
            elif timed_out or self._latest_js > ns:
                self.waited_out += 1    # the plant stepped on without it, or it is not coming
            else:
                return False            # wait for the command the plant stepped with
        self._compute(ns, y)
        return True

    def _compute(self, ns: int, y: np.ndarray) -> None:
        arm = self.arm
        q, qd, torque, _ = self._js[ns]
        hand = self._hands[ns]
        if self.u is None:
            self.u = q.copy()
        if self._next_goal is not None and ns >= self._next_goal_ns:
            self.goal = self._next_goal
            self._next_goal = None
            self.t_goal_ns = ns
            self.goal_ticks.append((ns // self.dt_ns, (float(self.goal[0]), float(self.goal[1]))))
            if self.t_sequence_ns is None:
                self.t_sequence_ns = ns
            self.w = arm.weight(self.goal, hand)
            self.origin = arm.posture_origin(self.u)
        t_fb = arm.feedback_torque(torque, y)
        self._pub_state.publish(self._state_out.fill(ns, self.u))
        t_goal = elapsed = 0.0
        if self.t_goal_ns is not None:
            t_goal = (ns - self.t_goal_ns) * 1e-9
            elapsed = (self.t_goal_ns - self.t_sequence_ns) * 1e-9
        u1 = arm.posture_step(self.u, q, hand, t_fb, self.goal, t_goal, self.w, self.dt,
                              self.origin, elapsed, qd)
        n = arm.torque_command(u1, q, self.w, qd)
        self._pub_torque.publish(self._torque_out.fill(ns, None, None, n))
        self.u = u1
        if self._done_ns >= 0 and ns - self._done_ns > self.dt_ns:
            self.skipped += (ns - self._done_ns) // self.dt_ns - 1
        self._done_ns = ns
        self.t_ns = ns
        self.inputs.tick()
        self._prune(ns)

    def _resend(self) -> None:
        """Answer a repeated tick with the same messages."""
        self._pub_state.publish(self._state_out.msg)
        self._pub_torque.publish(self._torque_out.msg)

    def _prune(self, ns: int) -> None:
        for buf in (self._js, self._hands):
            for key in [k for k in buf if k <= ns]:
                del buf[key]
        for key in [k for k in self._ys if k < ns - _KEEP * self.dt_ns]:
            del self._ys[key]

    def _on_timer(self) -> None:
        """Give up waiting for a motor command after ``input_timeout``."""
        pending = [ns for ns in self._js if ns > self._done_ns]
        if not pending:
            return
        arrived = self._js[min(pending)][-1]
        if wall_ns() - arrived > self.p['input_timeout'] * 1e9:
            self._try_pending(timed_out=True)
        if len(self._js) > _KEEP:
            for key in sorted(self._js)[:-_KEEP]:
                del self._js[key]
        if len(self._hands) > _KEEP:
            for key in sorted(self._hands)[:-_KEEP]:
                del self._hands[key]

    # --- diagnostics ------------------------------------------------------------------------
    def publish_diagnostics(self, periodic: bool = False) -> None:
        """Publish rate, counts of rejected inputs, the goal in force."""
        level, message, values = self.inputs.status(periodic)
        values.update({'mode': self.p['mode'], 'sim_time_s': self.t_ns * 1e-9,
                       'skipped_ticks': self.skipped, 'waited_out': self.waited_out,
                       'resets': self.resets, 'outages': self.outages,
                       'accepted_goals': self.accepted_goals, 'late_goals': self.late_goals})
        if self.goal is not None:
            values.update(goal_x_m=float(self.goal[0]), goal_z_m=float(self.goal[1]),
                          w=float(self.w))
        if self.t_goal_ns is not None:
            values['goal_tick'] = self.t_goal_ns // self.dt_ns
        self.diagnostics.publish(self.t_ns, level, message, values)


def main(args: list[str] | None = None) -> int:
    """Run the posture network node."""
    return run_node(PostureNetwork, args)


if __name__ == '__main__':
    sys.exit(main())
