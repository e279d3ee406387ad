# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The posture network node: neural joint angles u (Eq. 10*) and torque command N (Eq. 11).

Tick m, with the loop delays a (afferent), i (internal), e (efferent) in ticks
(:mod:`neuroarm_ros.nodes.tickjoin`; every message stamped with the tick of its content):

* the plant's ``joint_states`` and ``hand`` of tick m - a (q, qd, T, x), and the
  ``motor_command`` y_{m-a-e} the plant stepped with into that tick;
  T_fb = feedback_torque(T, y). The network waits for y in both modes; it is released by
  its arrival, by a joint_states tick so far on that the plant must have stepped without the
  loop (its commands were stale: tick m + i + e or later), or after ``input_timeout`` of wall
  time (in lockstep only while no motoneuron network publishes: a command that can still
  come is waited for); the last two use the freshest command and count ``waited_out``. So
  realtime computes what lockstep computes (docs/TIMING.md);
* u_m = posture_step(u_{m-1}, q, x, T_fb, goal, t_{m-1} - t_set, w, dt, origin, elapsed, qd);
* publish ``posture_state`` = u_m and ``torque_command`` effort = N_m =
  torque_command(u_m, q, w, qd), both stamped t_m (qd, the joint_states velocity, is read
  only when the network's ``damping`` is set).

The network starts at its origin tick o, the first joint_states tick it computes with a goal
(0 at the start of a run): u_o = q_o, and N_o is published at once; inputs of ticks before o
are those of tick o. It waits for its first goal before it computes anything, in both modes;
the plant waits for its first torque command (the arm rests at tick 0), so a realtime run
starts as a lockstep run does.

A goal (``goal``, PointStamped in frame ``shoulder``) takes effect at the tick g of its stamp
(the first tick at or after it): the step from g, computing u_{g+1}, is the first with it.
It begins a :class:`~neuroarm_ros.model.goal_epoch.GoalEpoch`: t_set = t_g, w =
arm.weight(goal, x seen by that step), origin = (g - alpha)(u_g), the delta term's origin
(docs/MODEL.md "The delta term"), and the delta clock continuing the movement sequence of the
first goal (docs/MODEL.md "The delta clock"). A goal that arrives when that step has been
computed (an unstamped goal, or a late one: counted ``late_goals``), or whose stamp lies more
than 1 s of simulation ahead of the newest tick (a wall-clock stamp), takes effect at the next
step computed. The tick is recorded (``goal_tick`` in diagnostics,
:attr:`PostureNetwork.goal_ticks`). Goals that are not finite, not reachable, in another
frame, or that come faster than ``max_goal_rate`` (wall time) are refused with a warning and
counted; the last valid goal stays.

A gap of more than ``outage_timeout`` between the stamps of motor commands (simulation time:
a pause of the plant is no outage) is an outage of the motoneuron network (the plant has
stepped with y = 0): when commands return, the goal is applied anew at the next step, as a
later goal of the same sequence (kappa(t) restarts, w and the origin are taken anew). Without
this, an outage of more than about 0.4 s left the arm 10-22 cm off the goal, muscles
saturated (docs/MODEL.md "Outages").

A tick stamped earlier than the last one seen is a reset of the plant: u, the goal epoch and
the buffers start again (the goal in force, or one still pending, applies from tick 0 of the
new run, its origin taken anew; a goal that comes after the reset, before that first tick, takes
effect at the tick of its own stamp, not in its place, whichever of the two the network sees
first: the goal publisher's restarted sequence, stamped ``goal_lead`` on, races the network's
first tick of the new run). A joint_states tick
received twice (lockstep resend) is answered with the last messages again; one later than the
next tick needs, while that one has not come, means the ticks between were lost: the network
goes on from the tick that uses it, u held, and counts them ``skipped``.
"""

from __future__ import annotations

import sys

from geometry_msgs.msg import PointStamped
import numpy as np
from sensor_msgs.msg import JointState

from neuroarm_ros.model.delays import pipeline_delays
from neuroarm_ros.model.goal_epoch import GoalEpoch
from neuroarm_ros.nodes import chaos
from neuroarm_ros.nodes.cdr import (
    JOINT_STATE_FIELDS, joint_state_layout, JointStateDecoder, PointDecoder)
from neuroarm_ros.nodes.common import ArmNode, run_node, STEADY
from neuroarm_ros.nodes.convert import FRAME, goal_from_msg
from neuroarm_ros.nodes.diagnostics import InputCounters
from neuroarm_ros.nodes.params import ParamSpec
from neuroarm_ros.nodes.qos import GOAL_QOS, SIGNAL_QOS
from neuroarm_ros.nodes.simtime import stamp_ns, wall_ns
from neuroarm_ros.nodes.tickjoin import (
    input_delays, lead_max, link_proof, REPEAT, RESET, TickJoin)

__all__ = ['PostureNetwork', 'main']

#: Ticks of one input kept waiting for the tick that needs them.
_KEEP = 256
#: ns of simulation: a goal stamped further ahead of the newest tick is not in simulation
#: time (a wall-clock stamp) and takes effect at the next tick.
_GOAL_LEAD_MAX = 1_000_000_000


class PostureNetwork(ArmNode):
    """Integrates u from joint states, hand, goal and motor command; outputs N."""

    NAME = 'posture_network'
    STEPS = None        # Eq. 10* one sample a tick: compiled where numba is
    PARAMS = (
        ParamSpec('max_goal_rate', 'double',
                  '[Hz] goals arriving faster than this (wall time) are refused',
                  low=0.01, high=1000.0),
        ParamSpec('input_timeout', 'double',
                  '[s] wall time to wait for the motor command of the previous tick before '
                  'computing with the freshest one (lockstep: only while no motoneuron network '
                  'publishes)', low=0.001, high=600.0),
        ParamSpec('outage_timeout', 'double',
                  '[s] a gap in the stamps of the motor commands longer than this '
                  '(simulation time, so a pause is none) is an outage of the motoneurons; when '
                  'they return the goal is applied anew', low=0.001, high=60.0),
    )

    def __init__(self, arm=None, **kwargs):
        """Set up topics; the network state starts at the first tick."""
        super().__init__(arm, **kwargs)
        arm = self.arm
        # the signals as serialized bytes (nodes/cdr.py): no message objects a tick
        self._js_reader = JointStateDecoder(arm.joint_names, 'joint_states', JOINT_STATE_FIELDS)
        self._hand_reader = PointDecoder('hand', FRAME)
        self._cmd_reader = JointStateDecoder(arm.muscle_names, 'motor_command', ('position',))
        self._state_out = joint_state_layout(arm.joint_names, ('position',))
        self._torque_out = joint_state_layout(arm.joint_names, ('effort',))
        self._pub_state = self.create_publisher(JointState, 'posture_state', SIGNAL_QOS)
        self._pub_torque = self.create_publisher(JointState, 'torque_command', SIGNAL_QOS)
        self.create_subscription(JointState, 'joint_states', self._on_joint_states, SIGNAL_QOS,
                                 raw=True)
        self.create_subscription(PointStamped, 'hand', self._on_hand, SIGNAL_QOS, raw=True)
        self._cmd_sub = self.create_subscription(JointState, 'motor_command', self._on_command,
                                                 SIGNAL_QOS, raw=True)
        self.create_subscription(PointStamped, 'goal', self._on_goal, GOAL_QOS)
        self.create_timer(0.01, self._on_timer, clock=STEADY)
        self.goal: np.ndarray | None = None
        self._next_goal: np.ndarray | None = None
        self._next_goal_tick = -1        # the tick it takes effect at (-1: the next computed)
        #: after a reset, the goal the new run starts with (the old run's, in force or pending)
        self._carried: np.ndarray | None = None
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
        self.join = TickJoin(input_delays(self.arm.delays)[self.NAME], _KEEP)
        self._lead_max = lead_max(self.arm.delays)      # further ahead: from before a reset
        d = pipeline_delays(self.arm.delays)
        #: ticks from the posture network's tick to the plant's first tick that needs it
        self._loop_rest = d.internal + d.efferent
        self._internal = d.internal
        self._restart()
        chaos.instrument(self, chaos.for_node(self))

    def _restart(self) -> None:
        """Forget the network state and buffers (start-up, plant reset)."""
        self.u: np.ndarray | None = None
        #: the goal in force, its w, delta origin and clocks (None: no goal yet)
        self.epoch: GoalEpoch | None = None
        # the goal in force applies anew from the rest posture; a pending goal's tick was the
        # old run's: it applies from the new origin (waiting for its tick held the network,
        # and so the plant, at tick 0 for good). Kept apart from the goals that come next, so
        # that one coming before the new run's first tick waits for its own tick.
        for goal in (self._next_goal, self.goal, self._carried):
            if goal is not None:
                self._carried = goal
                break
        self._next_goal = None
        self._next_goal_tick = -1
        self.goal = None
        self.goal_ticks = []
        self._arrived: dict[int, int] = {}        # joint_states tick -> wall ns it came
        self._cmd_ns: int | None = None           # stamp of the latest motor command
        self._y_newest = np.zeros(len(self.arm.muscle_names))
        self.t_ns = 0

    # --- the goal epoch, as the diagnostics and tests read it --------------------------------
    @property
    def w(self) -> float:
        """The w of W = w I in force (w_up before the first goal)."""
        return self.arm.network.w_up if self.epoch is None else self.epoch.w

    @property
    def origin(self) -> np.ndarray | None:
        """The goal's delta origin, (g - alpha) of u when it took effect (None: no goal yet)."""
        return None if self.epoch is None else self.epoch.origin

    @property
    def t_goal_ns(self) -> int | None:
        """Simulation ns of the tick the goal in force took effect at (None: none)."""
        return None if self.epoch is None else int(round(self.epoch.t_set * 1e9))

    @property
    def t_sequence_ns(self) -> int | None:
        """Simulation ns at which the movement sequence began (its first goal's tick)."""
        if self.epoch is None:
            return None
        return int(round((self.epoch.t_set - self.epoch.elapsed) * 1e9))

    # --- inputs -----------------------------------------------------------------------------
    def _on_joint_states(self, data: bytes) -> None:
        ns = self._js_reader.decode(data)
        read = self.inputs.read('joint_states', self._read_joint_states)
        if read is None:
            return
        tick = ns // self.dt_ns
        kind = self.join.clock(tick)      # a reset restarts the join itself
        if kind == RESET:
            self.resets += 1
            self._restart()
        if kind == REPEAT:
            self._resend()
            return
        self.join.put('joint_states', tick, read)
        self._arrived[tick] = wall_ns()
        if self.goal is not None:
            self.skipped += self.join.skip_to('joint_states', tick)   # ticks lost on the way
        self._try_pending()

    def _read_joint_states(self):
        """(q, qd, T) of the decoded joint_states; qd only with the damping term (else None)."""
        reader = self._js_reader
        qd = reader.read('velocity') if self.arm.network.damping else None
        return (reader.read('position'), qd, reader.read('effort'))

    def _on_hand(self, data: bytes) -> None:
        read = self.inputs.read('hand', lambda: self._hand_reader.decode(data))
        if read is None:
            return
        ns, hand = read
        tick = ns // self.dt_ns
        if tick > self.join.latest + self._lead_max:
            return      # from before a reset
        if self.join.put('hand', tick, hand):
            self._try_pending()

    def _on_command(self, data: bytes) -> None:
        ns = self._cmd_reader.decode(data)
        y = self.inputs.read('motor_command', lambda: self._cmd_reader.read('position'))
        if y is None:
            return
        tick = ns // self.dt_ns
        if tick > self.join.latest + self._lead_max:
            return      # from before a reset
        if (self._cmd_ns is not None and self.goal is not None
                and ns - self._cmd_ns > self.p['outage_timeout'] * 1e9):
            self.outages += 1     # the plant stepped without the motoneurons: reach anew
            self.get_logger().warning(
                f'motor commands back after {(ns - self._cmd_ns) * 1e-9:.2f} s of simulation '
                'without them: the goal applies anew')
            if self._next_goal is None:
                self._next_goal = self.goal
                self._next_goal_tick = -1
        if self._cmd_ns is None or ns > self._cmd_ns:
            self._cmd_ns = ns
            self._y_newest = y
        if self.join.put('motor_command', tick, y):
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
        current = next((g for g in (self._next_goal, self.goal, self._carried)
                        if g is not None), None)
        if current is not None and np.array_equal(goal, current):
            return
        self._next_goal = goal
        self._next_goal_tick = self._goal_tick(stamp_ns(msg.header.stamp))
        self._try_pending()

    def _goal_tick(self, ns: int) -> int:
        """The tick a goal stamped ``ns`` takes effect at (-1: the next tick computed)."""
        tick = -(-ns // self.dt_ns)                         # the first tick at or after it
        if tick * self.dt_ns > max(self.join.latest * self.dt_ns, 0) + _GOAL_LEAD_MAX:
            return -1                                      # not a simulation time
        if self.goal is not None and self.join.next is not None and tick < self.join.next - 1:
            self.late_goals += 1                           # the step from it is computed
            return -1
        return tick

    # --- one tick ---------------------------------------------------------------------------
    def _try_pending(self, timed_out: bool = False) -> None:
        """Compute the ticks whose inputs are here, in order (``timed_out``: see _on_timer)."""
        join = self.join
        while join.next is not None:
            m = join.next
            if self._unproven(m):
                return          # lockstep, start of a run: a link of the loop is unproven
            if self.goal is None:
                if not self._start(m):
                    return
                continue
            y = join.get('motor_command', m)
            if y is None:
                if not (join.has('joint_states', m) and join.has('hand', m)):
                    return
                # the plant is further on than the loop allows: it stepped without it
                ahead = join.latest >= m + self._loop_rest
                if not (timed_out or ahead):
                    return      # wait for the command the plant stepped with
                self.waited_out += 1
                y = self._y_newest
                timed_out = False
            elif not (join.has('joint_states', m) and join.has('hand', m)):
                return
            self._step(m, y)

    def _unproven(self, m: int) -> bool:
        """Lockstep: whether tick m waits for the motor command proving a link (link_proof)."""
        if not self.lockstep:
            return False
        join = self.join
        proof = link_proof(m, join.origin, self._internal)
        return (proof is not None and not join.holds('motor_command', proof)
                and join.latest < m + self._loop_rest)     # (else the plant went stale)

    def _start(self, m: int) -> bool:
        """Tick m as the network's first, with its first goal: u_m = q_m, N_m.

        After a reset the run starts at once with the old run's goal (:attr:`_carried`),
        unless a goal that came since takes effect by tick m (then that one); a later one
        waits for its tick (:meth:`_step`).
        """
        join = self.join
        carried = self._carried is not None and (
            self._next_goal is None or self._next_goal_tick > m)
        if carried:
            return self._first(m, carried=True)
        if self._next_goal is None:
            return False
        target = max(m, self._next_goal_tick)           # the first goal's own tick
        js = join.newest('joint_states')
        if js is not None and js[0] > target and not join.has('joint_states', target):
            target = js[0]                 # waited for the goal longer than the buffers
        if target != m:
            if js is None or js[0] < target:
                return False               # its tick is still to come
            self.skipped += target - m
            join.rebase(target)
            m = target
        return self._first(m)

    def _first(self, m: int, carried: bool = False) -> bool:
        """Compute tick m as the first of the run, with the pending (or ``carried``) goal."""
        join = self.join
        if not (join.has('joint_states', m) and join.has('hand', m)):
            return False
        q, qd, _ = join.get('joint_states', m)
        self.u = q.copy()
        self._apply_goal(m, join.get('hand', m), None, carried)
        self._publish(m, self.arm.torque_command(self.u, q, self.epoch.w, qd))
        join.done(m)
        return True

    def _apply_goal(self, tick: int, hand: np.ndarray, previous: GoalEpoch | None,
                    carried: bool = False) -> None:
        """The pending (or ``carried``) goal takes effect at ``tick``: a new epoch."""
        if carried:
            self.goal = self._carried
        else:
            self.goal, self._next_goal = self._next_goal, None
        self._carried = None
        self.epoch = GoalEpoch.begin(self.arm, self.goal, hand, self.u, tick * self.dt,
                                     previous)
        self.goal_ticks.append((tick, (float(self.goal[0]), float(self.goal[1]))))

    def _step(self, m: int, y: np.ndarray) -> None:
        """u_m from u_{m-1} and the inputs tick m uses; publish u_m, N_m stamped t_m."""
        arm, join = self.arm, self.join
        q, qd, torque = join.get('joint_states', m)
        hand = join.get('hand', m)
        if self._next_goal is not None and m - 1 >= self._next_goal_tick:
            self._apply_goal(m - 1, hand, self.epoch)      # the step from m - 1 is its first
        epoch = self.epoch
        t_fb = arm.feedback_torque(torque, y)
        self.u = self.steps.posture_step(self.u, q, hand, t_fb, epoch.goal,
                                         epoch.since((m - 1) * self.dt), epoch.w, self.dt,
                                         epoch.origin, epoch.elapsed, qd)
        self._publish(m, arm.torque_command(self.u, q, epoch.w, qd))
        join.done(m)
        self.inputs.tick()
        for tick in [t for t in self._arrived if t < join.need('joint_states', m + 1)]:
            del self._arrived[tick]

    def _publish(self, m: int, n: np.ndarray) -> None:
        ns = m * self.dt_ns
        self._pub_state.publish(self._state_out.pack(ns, self.u, None, None))
        self._pub_torque.publish(self._torque_out.pack(ns, None, None, n))
        self.t_ns = ns

    def _resend(self) -> None:
        """Answer a repeated tick with the same messages."""
        if self.join.next is not None and self.join.next > (self.join.origin or 0):
            self._pub_state.publish(self._state_out.data)
            self._pub_torque.publish(self._torque_out.data)

    def _on_timer(self) -> None:
        """Give up waiting for a motor command after ``input_timeout``."""
        m = self.join.next
        if m is None or self.goal is None:
            return
        arrived = self._arrived.get(self.join.need('joint_states', m))
        if arrived is not None and wall_ns() - arrived > self.p['input_timeout'] * 1e9:
            if self.lockstep and self._cmd_sub.get_publisher_count():
                return      # lockstep: the command can still come, however long it takes
            self._try_pending(timed_out=True)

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
