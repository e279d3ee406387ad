# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The plant node: the musculo-skeletal arm (Eq. 1-6) integrated by RK4 at dt = 5 ms.

Tick k: the plant holds state s_k at simulation time t_k = k dt and publishes, stamped t_k,
``joint_states`` (q, qd, effort = muscle torque T), ``hand``, ``muscle_states`` (a, F),
``clock`` and (at most ``marker_rate``) ``arm_markers``. It then steps to s_{k+1} with the
motor command y of tick :func:`~neuroarm_ros.nodes.tickjoin.command_tick` (k) = k + 1 - e
(e the efferent delay in ticks; before tick 0: tick 0) held over the step
(:meth:`Arm.plant_step`, by the node's ``steps``, compiled where numba is:
:mod:`neuroarm_ros.model.backend`). Commands that come early wait in a buffer for their
step. When it steps is the business of its pacer (:mod:`neuroarm_ros.nodes.pacing`,
docs/TIMING.md):

* ``realtime``: a steady 200 Hz wall timer marks each tick's deadline, on a fixed schedule.
  The plant steps at the deadline if the command of the step is here; otherwise it counts a
  missed deadline (against the posture or the motoneuron hop, told apart by the arrival of
  the ``torque_command`` that command uses), waits and steps as soon as the command arrives:
  the schedule slips, the real-time factor drops, the numbers stay those of lockstep. A
  plant held up itself (its timer fired after a later tick's deadline) steps the ticks due at
  once, and a command late only by as much as the plant published its source states late
  is stepped on arrival; so it keeps its schedule (``catch_up_steps``), up to
  ``catch_up_window``; held up longer, it counts a miss against the plant and slips. No
  command for ``command_timeout`` (50 ms) after the tick was published makes the commands
  stale: y = 0 (a silent motoneuron pool, the activations decay) at the timer's pace until
  commands come back. Realtime needs every loop delay >= 1 tick
  (:func:`~neuroarm_ros.nodes.pacing.realtime_refusal`).
* ``lockstep``: the plant steps as soon as the command of the step is here, and on while the
  next one is too. It re-publishes its tick every ``resend_period`` while waiting (a
  late-joining node gets it), and waits as long as the command can still come. Only when it
  cannot (a later command came first: the motoneuron network restarted; or no motoneuron
  network has published motor commands for ``lockstep_timeout``, once commands had come) it
  treats commands as stale and steps on with y = 0 at the real-time pace until a command
  arrives again.

Its parts: :class:`~neuroarm_ros.nodes.start_gate.StartGate` (the first step),
:class:`~neuroarm_ros.nodes.commands.CommandBuffer` (the commands by tick),
:class:`~neuroarm_ros.nodes.commands.PublishLog` (when each tick went out), the pacer; with
``NEUROARM_CHAOS`` set, :mod:`neuroarm_ros.nodes.chaos` delays its messages and takes its
gate and resends at random moments.

Latency (diagnostics, per network): the wall time from publishing joint_states of tick j to
the arrival of the output of the tick that uses it first, j + a (a the afferent delay):
``torque_command`` (``latency_posture``: plant -> posture network -> plant) and
``motor_command`` (``latency``: plant -> motoneuron network -> plant).

The plant also watches the joint angles: a tick with a joint more than
:data:`JOINT_RANGE_MARGIN` beyond its soft range (Table 1, k3..k6) counts as a joint-range
breach in diagnostics (``neuroarm run`` fails such a run).

Services: ``reset`` (std_srvs/Trigger) puts the arm back at rest and the simulation time back
to 0; the networks see the time jump backwards and start again from the rest posture; the
plant's timing statistics, missed deadlines and late-command counts restart too.
``pause`` (std_srvs/SetBool) stops and resumes stepping. A state that fails
:meth:`Arm.plant_ok` is never published: the plant stops stepping, reports ERROR in
diagnostics and holds the last good state until reset.
"""

from __future__ import annotations

import sys
from typing import NamedTuple

from geometry_msgs.msg import PointStamped
import numpy as np
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import MarkerArray

from neuroarm_ros import phases
from neuroarm_ros.model.criteria import RUN_JOINT_MARGIN
from neuroarm_ros.nodes import chaos
from neuroarm_ros.nodes.cdr import (
    clock_layout, JOINT_STATE_FIELDS, joint_state_layout, JointStateDecoder, point_layout,
    stamp_of)
from neuroarm_ros.nodes.commands import Arrival, CommandBuffer, PublishLog
from neuroarm_ros.nodes.common import ArmNode, run_node, STEADY
from neuroarm_ros.nodes.convert import FRAME, goal_from_msg, MarkerPicture, MessageRejected
from neuroarm_ros.nodes.diagnostics import ERROR, OK, RingStats, WARN
from neuroarm_ros.nodes.pacing import Action, HOPS, LockstepPacer, RealtimePacer
from neuroarm_ros.nodes.params import ParamSpec
from neuroarm_ros.nodes.qos import CLOCK_QOS, GOAL_QOS, MARKER_QOS, SIGNAL_QOS
from neuroarm_ros.nodes.simtime import wall_ns
from neuroarm_ros.nodes.start_gate import StartGate

__all__ = ['JOINT_RANGE_MARGIN', 'Plant', 'main']

#: Ticks whose publication wall time is kept, to measure the loop latency.
_HISTORY = 1024
#: Chaos mode: the chance, at each timer firing, of an extra resend of the current tick.
_CHAOS_RESEND = 0.05
#: A timeout of zero: poll.
_NO_WAIT = Duration(seconds=0)
#: rad a joint may go beyond its soft range (k3..k6) before the tick counts as a joint-range
#: breach. The shipped goal sequence in the pipeline goes at most 0.083 rad beyond (the
#: elbow); an arm flailing under stale commands went 1.5 rad beyond (shoulder at 192 deg).
JOINT_RANGE_MARGIN = RUN_JOINT_MARGIN      # one home: model/criteria.py


class _Prepared(NamedTuple):
    """Realtime: the step from ``tick`` with command ``y``, computed when ``y`` came."""

    tick: int
    y: np.ndarray        #: the command object itself (identity: the same command)
    state: object        #: s_{tick+1}
    outputs: object      #: its outputs


class Plant(ArmNode):
    """Integrates the arm, publishes its state each tick, steps on the motor command."""

    NAME = 'plant'
    STEPS = None        # Eq. 1-6 one sample a tick: compiled where numba is
    PARAMS = (
        ParamSpec('command_timeout', 'double',
                  '[s] realtime: wall time without the motor command of a tick after it was '
                  'published, after which commands are stale and y = 0', low=0.001, high=600.0),
        ParamSpec('lockstep_timeout', 'double',
                  '[s] lockstep, no motoneuron network publishing: wall time to wait for the '
                  'command of a tick before stepping on with y = 0', low=0.01, high=600.0),
        ParamSpec('resend_period', 'double',
                  '[s] re-publish the waiting tick after this wall time',
                  low=0.005, high=60.0),
        ParamSpec('real_time_factor', 'double',
                  '[1] realtime: simulation seconds per wall second (1 = 200 Hz)',
                  low=0.01, high=10.0, read_only=True),
        ParamSpec('duration', 'double',
                  '[s] simulation time at which the plant stops stepping (0 = never)',
                  low=0.0, high=1e7),
        ParamSpec('start_subscribers', 'integer',
                  '[1] do not step before joint_states has this many subscriptions (the two '
                  'networks, plus a recorder or a test probe); 0 = start at once',
                  low=0, high=1000),
        ParamSpec('catch_up_window', 'double',
                  '[s] realtime: how far the plant may fall behind its schedule by its own '
                  'delay (a stall of its process) and catch up without a missed deadline',
                  low=0.0, high=10.0, read_only=True),
        ParamSpec('marker_rate', 'double',
                  '[Hz] maximum wall rate of arm_markers (0 = none)', low=0.0, high=30.0),
    )

    def __init__(self, arm=None, **kwargs):
        """Set up publishers, subscriptions, services and the pacer of the chosen mode."""
        super().__init__(arm, **kwargs)
        arm = self.arm
        # the signals as serialized bytes (nodes/cdr.py): no message objects a tick
        self._cmd_reader = JointStateDecoder(arm.muscle_names, 'motor_command', ('position',))
        self._js = joint_state_layout(arm.joint_names, JOINT_STATE_FIELDS)
        self._ms = joint_state_layout(arm.muscle_names, ('position', 'effort'))
        self._hand = point_layout(FRAME)
        self._clock_out = clock_layout()
        self._markers = MarkerPicture()
        self._pub_hand = self.create_publisher(PointStamped, 'hand', SIGNAL_QOS)
        self._pub_ms = self.create_publisher(JointState, 'muscle_states', SIGNAL_QOS)
        self._pub_clock = self.create_publisher(ClockMsg, 'clock', CLOCK_QOS)
        self._pub_markers = self.create_publisher(MarkerArray, 'arm_markers', MARKER_QOS)
        # joint_states last: a participant announces its writers in the order they are made,
        # over one reliable channel, so a subscriber that acknowledged tick 0 of joint_states
        # (the start gate's proof) has matched every other writer of the plant too
        self._pub_js = self.create_publisher(JointState, 'joint_states', SIGNAL_QOS)
        # only the stamps: which hop a missed deadline counts against; created first, so an
        # executor that has both ready takes torque_command k before motor_command k
        self.create_subscription(JointState, 'torque_command', self._on_torque, SIGNAL_QOS,
                                 raw=True)
        self._cmd_sub = self.create_subscription(JointState, 'motor_command', self._on_command,
                                                 SIGNAL_QOS, raw=True)
        self.create_subscription(PointStamped, 'goal', self._on_goal, GOAL_QOS)
        self.create_service(Trigger, 'reset', self._on_reset)
        self.create_service(SetBool, 'pause', self._on_pause)

        self.goal: np.ndarray | None = None
        self.paused = False
        self.diverged = False
        self.finished_sim = False
        # counters (since start)
        self.late_commands = 0
        self.rejected_commands = 0
        self.rejected_goals = 0
        self.resends = 0
        self.resets = 0
        self.ticks_total = 0
        self._last_reject = ''
        # timing statistics
        self.jitter = RingStats(16384)       # |timer period - nominal|, s
        self.latency = RingStats(16384)      # joint_states j published -> y_{j+a} arrived, s
        self.latency_posture = RingStats(16384)   # joint_states j published -> N_{j+a}, s
        #: when each recent tick went out first, and how late against its deadline
        self.log = PublishLog(_HISTORY)
        #: the motor commands by tick (and the torque commands' arrivals)
        self.commands = CommandBuffer(arm.delays)
        self._diag_ticks = 0
        self._diag_wall = wall_ns()
        self._diag_sim = 0
        self._marker_wall = 0
        self.period_ns = int(round(self.dt_ns / self.p['real_time_factor']))
        pacer = LockstepPacer if self.lockstep else RealtimePacer
        timing = (self.period_ns, int(self.p[pacer.TIMEOUT_PARAM] * 1e9),
                  int(self.p['resend_period'] * 1e9))
        catch_up = int(round(self.p['catch_up_window'] / arm.dt))
        self.pacer = (LockstepPacer(*timing) if self.lockstep else
                      RealtimePacer(*timing, catch_up=catch_up))
        self._afferent = self.commands.afferent
        self._internal = self.commands.internal
        self._chaos = chaos.for_node(self)
        self.gate = StartGate(self.p['start_subscribers'], chaos=self._chaos)
        self._restart()
        self._tick_timer = self.create_timer(self.period_ns * 1e-9, self._on_timer, clock=STEADY)
        chaos.instrument(self, self._chaos)
        self._publish_tick()

    def on_parameters(self, values: dict) -> None:
        """A new ``start_subscribers`` applies to the gate (while it is closed)."""
        if 'start_subscribers' in values:
            self.gate.required = int(values['start_subscribers'])

    # --- counters other code reads --------------------------------------------------------
    @property
    def needed(self) -> int:
        """The tick of the motor command the step from the current tick uses."""
        return self.commands.needed

    @property
    def stale(self) -> bool:
        """True while the motor commands are stale: the plant steps with y = 0."""
        return self.pacer.stale

    @property
    def stale_events(self) -> int:
        """How often the commands went stale since the start or the last reset."""
        return self.pacer.stale_events

    @property
    def missed_deadlines(self) -> int:
        """Realtime deadlines missed since the start or the last reset (all hops)."""
        return self.pacer.missed_deadlines

    # --- state ------------------------------------------------------------------------------
    def _restart(self, reset: bool = False) -> None:
        """Back to rest at tick 0 (start-up and the reset service).

        A reset of a plant that had stepped makes the networks start again (they see the
        tick jump back): the commands in flight until their first of the new run are the
        old run's (:class:`CommandBuffer`). One at tick 0 changes nothing for them: the
        commands stay.
        """
        stepped = getattr(self, 'k', 0) > 0
        self.k = 0
        self.t_ns = 0
        self.state = self.arm.rest_state()
        self.outputs = self.steps.plant_outputs(self.state)
        if stepped or not reset:
            self.commands.restart(synced=not reset)
        self._pre: _Prepared | None = None      # realtime: the step prepared on arrival
        self.diverged = False
        self.finished_sim = False
        self.range_breaches = 0      # ticks with a joint beyond its soft range + margin
        self.range_worst = 0.0       # rad, the largest excursion beyond a soft range
        self.range_worst_joint = ''
        self.log.clear()
        self._stale_logged = 0       # stale events logged so far
        self.pacer.restart(wall_ns())

    def _publish_tick(self, resend: bool = False) -> None:
        """Publish the current state s_k stamped t_k."""
        ns = self.t_ns
        state, out = self.state, self.outputs
        self._pub_js.publish(self._js.pack(ns, state.q, state.qd, out.T))
        hand = out.hand
        self._pub_hand.publish(self._hand.pack(ns, (float(hand[0]), 0.0, float(hand[1]))))
        self._pub_ms.publish(self._ms.pack(ns, state.a, None, out.F))
        self._pub_clock.publish(self._clock_out.pack(ns))
        now = wall_ns()
        if not resend:
            due = self.pacer.step_due
            self.log.published(self.k, now, now - due if due else 0)
        self.pacer.published(now, resend)
        rate = self.p['marker_rate']
        if rate > 0 and now - self._marker_wall >= 1e9 / rate:
            self._marker_wall = now
            self._pub_markers.publish(self._markers.fill(ns, out.joints, self.goal))

    def _gate_open(self) -> bool:
        """Whether the first step may happen (:class:`StartGate`); tick 0 once more then.

        Tick 0 also goes out when the subscribers are all there, for them to acknowledge.
        With a posture network on ``torque_command``, the gate waits for its first torque
        command: the network computes nothing before its first goal, so the arm rests at
        tick 0 until it has one, and a realtime run starts with the loop closed, as a
        lockstep run does. In lockstep it also waits for the motor command of the first step
        while a motoneuron network publishes (proof that motor_command reaches the plant:
        the network re-sends it with every resend of tick 0).
        """
        step = self.gate.poll(
            wall_ns(), self._pub_js.get_subscription_count(),
            lambda: self._pub_js.wait_for_all_acked(_NO_WAIT),
            lambda: (not self.commands.torque_seen
                     and bool(self.count_publishers('torque_command'))),
            lambda: (self.lockstep and not self._first_command_here()
                     and bool(self.count_publishers('motor_command'))))
        if step.announce:
            phases.mark('plant', 'gate_subscribers')
            self._publish_tick(resend=True)      # for the subscribers to acknowledge
        if step.open:
            phases.mark('plant', 'gate_open')
        if step.unacked:
            self.get_logger().warning(
                f'joint_states not acknowledged by every subscriber after '
                f'{self.gate.ack_max_ns * 1e-9:.0f} s: starting anyway')
        if step.open:
            self._publish_tick()          # tick 0 once more, for the subscribers just matched
        return step.open

    def _first_command_here(self) -> bool:
        """The start gate: the command of the first step is here (tick 0: y_0).

        Without an efferent delay the first step uses y_1, which may need that step's own
        outcome (zero delays): then any command of the motoneuron network will do.
        """
        commands = self.commands
        return commands.have if commands.needed == 0 else commands.newest >= 0

    def _can_step(self) -> bool:
        return self.gate.opened and not (self.paused or self.diverged or self.finished_sim)

    def _have_command(self) -> bool:
        """Whether the motor command the step from the current tick uses has arrived."""
        return self.commands.have

    @property
    def _cmd(self) -> np.ndarray:
        return self.commands.command

    def _late_hop(self) -> str:
        """What a missed deadline of the current tick counts against (:data:`HOPS`).

        The posture hop if the ``torque_command`` its motor command uses had not come by the
        deadline, else the motoneuron hop if the motor command had not, else the plant (held
        up for longer than ``catch_up_window``).
        """
        deadline = self.pacer.deadline
        needed = self.needed
        wall = self.commands.torque_wall(needed - self._internal)
        if wall is None or wall > deadline:
            return HOPS[0]
        wall = self.commands.wall(needed)
        if wall is None or wall > deadline:
            return HOPS[1]
        return HOPS[2]

    def _step(self, y: np.ndarray, stale: bool = False) -> bool:
        """Advance to s_{k+1} by plant_step with y held, publish tick k+1; False if stopped."""
        if not self._can_step():
            return False
        state, outputs = self._precomputed(y)
        if not self.arm.plant_ok(state):
            self.diverged = True
            self.get_logger().error(
                f'plant state diverged stepping from t = {self.t_ns * 1e-9:.3f} s; holding the '
                'last good state (call reset)')
            self.publish_diagnostics()
            return False
        self.state = state
        self.outputs = outputs
        self.k += 1
        if self.k == 1:
            phases.mark('plant', 'first_step')
        self.commands.stepped(self.k, stale)
        self.t_ns += self.dt_ns
        self.ticks_total += 1
        self._diag_ticks += 1
        self._watch_ranges(state.q)
        self.pacer.stepped(wall_ns(), self.t_ns, stale)
        duration = self.p['duration']
        if duration > 0 and self.t_ns >= round(duration * 1e9):
            self.finished_sim = True
            phases.mark('plant', 'last_tick')
        self._publish_tick()
        if self.finished_sim:
            self.publish_diagnostics()
        return True

    def _watch_ranges(self, q: np.ndarray) -> None:
        """Count a joint-range breach: a joint more than the margin beyond its soft range."""
        lo, hi = self.arm.soft_range[:, 0], self.arm.soft_range[:, 1]
        beyond = np.maximum(lo - q, q - hi)
        worst = int(np.argmax(beyond))
        if beyond[worst] > JOINT_RANGE_MARGIN:
            self.range_breaches += 1
        if beyond[worst] > self.range_worst:
            self.range_worst = float(beyond[worst])
            self.range_worst_joint = self.arm.joint_names[worst]

    def _precomputed(self, y: np.ndarray):
        """s_{k+1} and its outputs for command y: prepared on arrival (realtime) or now."""
        pre = self._pre
        if pre is not None and pre.tick == self.k and pre.y is y:
            return pre.state, pre.outputs
        state = self.steps.plant_step(self.state, y, self.dt)
        return state, self.steps.plant_outputs(state)

    def _prepare(self, y: np.ndarray) -> None:
        """Realtime: step as soon as the command of tick k is here; the timer only publishes.

        The same arithmetic as stepping at the timer (the command of the tick is the only
        one the plant steps with), but the tick goes out at the timer instant, which gives
        the loop ~1 ms more slack.
        """
        state = self.steps.plant_step(self.state, y, self.dt)
        self._pre = _Prepared(self.k, y, state, self.steps.plant_outputs(state))

    # --- inputs -----------------------------------------------------------------------------
    def _on_command(self, data: bytes) -> None:
        now = wall_ns()
        ns = self._cmd_reader.decode(data)
        try:
            y = self._cmd_reader.read('position')
        except MessageRejected as exc:
            self._reject(str(exc))
            return
        arrival, first = self.commands.put(ns // self.dt_ns, y, now)
        if first:      # commands come in order: not a resend
            latency = self.log.since(ns // self.dt_ns - self._afferent, now)
            if latency is not None:
                self.latency.add(latency)
        if arrival is Arrival.NEEDED:
            self._on_needed(now)
        elif arrival is Arrival.LATE:
            # a command of a tick the plant stepped past while the commands were stale
            self.late_commands += 1
            if self.pacer.commands_back(now):
                self.get_logger().info('motor commands are back')
        # else: early (kept), a resend, one no step uses, or from before a reset

    def _on_needed(self, now: int) -> None:
        """The command the step from the current tick uses is here: the pacer decides."""
        if not self._can_step():
            self.pacer.commands_back(now)
            return     # held until the gate opens or the plant resumes
        was_stale = self.pacer.stale
        action = self.pacer.on_command(now, self._late_hop(), self._source_lag())
        if was_stale:
            self.get_logger().info('motor commands are back')
        if action is Action.STEP:
            self._step_on()
            self._catch_up()
        elif action is Action.STEP_LATE:
            if self._step(self._cmd):
                self._rephase()     # the schedule slips: the next deadline a period from now
        else:
            self._prepare(self._cmd)     # step at the deadline; the arithmetic done now

    def _source_lag(self) -> int:
        """How late (ns) the states of the needed command were published (realtime).

        The motor command of tick c comes from joint_states of c - a (motoneuron network)
        and the torque command of c - i, from joint_states of c - i - a (posture network).
        """
        source = self.needed - self._afferent
        return max(self.log.lag(source), self.log.lag(source - self._internal))

    def _catch_up(self) -> None:
        """Realtime, held up: step the ticks whose deadlines have passed, while commands came."""
        if self.lockstep:
            return     # it steps on arrival: no deadline to catch up with or to prepare for
        while self._have_command() and self.pacer.behind(wall_ns()):
            self._step(self._cmd)
        if self._have_command():
            self._prepare(self._cmd)     # the next step's arithmetic, before its deadline

    def _step_on(self) -> None:
        """Step with the command of the tick; lockstep: on while the next one is here too."""
        while self._step(self._cmd) and self.lockstep and self._have_command():
            self.pacer.on_command(wall_ns())

    def _rephase(self) -> None:
        """Start the timer's schedule now: the next deadline one period on."""
        self._tick_timer.reset()
        self.pacer.rephase(wall_ns())
        self.log.forgive()           # lateness against the old schedule excuses nothing

    def _on_torque(self, data: bytes) -> None:
        # (arrival, not the source timestamp: rclpy's EventsExecutor passes no message info)
        tick = stamp_of(data, JointState) // self.dt_ns
        now = wall_ns()
        if self.commands.torque(tick, now):
            latency = self.log.since(tick - self._afferent, now)
            if latency is not None:
                self.latency_posture.add(latency)

    def _reject(self, reason: str) -> None:
        self.rejected_commands += 1
        self._last_reject = reason
        self.get_logger().warning(f'rejected: {reason}', throttle_duration_sec=1.0)

    def _on_goal(self, msg: PointStamped) -> None:
        try:
            self.goal = goal_from_msg(msg, self.arm)
        except MessageRejected:
            self.rejected_goals += 1     # the posture network reports the reason

    # --- timing -----------------------------------------------------------------------------
    def _on_timer(self) -> None:
        """One firing of the steady timer: the pacer says what to do."""
        if self.paused or self.diverged or self.finished_sim:
            return
        now = wall_ns()
        if self._chaos is not None and self._chaos.chance(_CHAOS_RESEND):
            self._publish_tick(resend=True)       # chaos: a resend at a random moment
        if not self.gate.opened:
            if self._gate_open():
                self._rephase()
            elif self.pacer.resend_due(now):
                self._publish_tick(resend=True)   # waiting for subscribers: tick 0 now and then
            return
        commands = self.commands
        orphaned = (self.lockstep and not commands.have
                    and not self._cmd_sub.get_publisher_count())
        action = self.pacer.on_timer(now, commands.have, self._late_hop(), commands.lost,
                                     orphaned)
        interval = self.pacer.last_interval
        if interval:
            self.jitter.add(abs(interval - self.period_ns) * 1e-9)
        if action is Action.STEP:
            self._step_on()
            self._catch_up()
        elif action is Action.STEP_LATE:
            if self._step(self._cmd):
                self._rephase()     # held up too long: the schedule slips
        elif action is Action.STEP_STALE:
            if self.pacer.stale_events != self._stale_logged:
                self._stale_logged = self.pacer.stale_events
                self.get_logger().warning(
                    f'motor commands stale at t = {self.t_ns * 1e-9:.3f} s: y = 0 until they '
                    'return')
                self.publish_diagnostics()
            self._step(np.zeros(len(self.arm.muscle_names)), stale=True)
        elif action is Action.RESEND:
            self.resends += 1
            self._publish_tick(resend=True)

    # --- services ---------------------------------------------------------------------------
    def _on_reset(self, request: Trigger.Request, response: Trigger.Response):
        self.resets += 1
        self._restart(reset=True)
        # timing statistics and late-command counts describe the run since the last reset
        self.jitter.clear()
        self.latency.clear()
        self.latency_posture.clear()
        self.late_commands = 0
        self._publish_tick()
        if self.gate.opened:
            self._rephase()
        self.publish_diagnostics()
        response.success = True
        response.message = 'arm at rest, simulation time 0'
        return response

    def _on_pause(self, request: SetBool.Request, response: SetBool.Response):
        was = self.paused
        self.paused = bool(request.data)
        if was and not self.paused:
            self._tick_timer.reset()     # a paused loop is not a stale one
            if self.pacer.on_resume(wall_ns(), self._have_command()) is Action.STEP:
                self._step_on()
            else:
                self._publish_tick(resend=True)
        response.success = True
        response.message = 'paused' if self.paused else 'running'
        self.publish_diagnostics()
        return response

    # --- diagnostics ------------------------------------------------------------------------
    def status(self) -> tuple[bytes, str, dict]:
        """Level, message and values of the plant's diagnostics."""
        now = wall_ns()
        span = max(now - self._diag_wall, 1) * 1e-9
        sim_span = (self.t_ns - self._diag_sim) * 1e-9
        pacer = self.pacer
        values: dict = {
            'mode': self.p['mode'],
            'sim_time_s': self.t_ns * 1e-9,
            'tick': self.k,
            'rate_hz': self._diag_ticks / span,
            'real_time_factor': max(sim_span, 0.0) / span,
            'run_real_time_factor': pacer.real_time_factor(now, self.t_ns),
        }
        if pacer.first_step_wall:
            # wall time from the first step (after start or reset) to now: for the RTF of a run
            values['wall_since_first_step_s'] = (now - pacer.first_step_wall) * 1e-9
        if pacer.HAS_DEADLINES:
            p50, p99 = self.jitter.percentiles(50, 99)
            values.update(jitter_p50_ms=p50 * 1e3, jitter_p99_ms=p99 * 1e3,
                          jitter_max_ms=float(self.jitter.values().max(initial=0.0)) * 1e3,
                          catch_up_steps=pacer.catch_up_steps)
        lat50, lat99 = self.latency.percentiles(50, 99)
        post50, post99 = self.latency_posture.percentiles(50, 99)
        hand = self.outputs.hand
        values.update(latency_p50_ms=lat50 * 1e3, latency_p99_ms=lat99 * 1e3,
                      latency_posture_p50_ms=post50 * 1e3, latency_posture_p99_ms=post99 * 1e3,
                      missed_deadlines=pacer.missed_deadlines,
                      **{f'missed_{hop}': n for hop, n in pacer.missed.items()},
                      late_commands=self.late_commands,
                      stale=pacer.stale, stale_events=pacer.stale_events,
                      stale_steps=pacer.stale_steps,
                      joint_range_breaches=self.range_breaches,
                      joint_range_worst_rad=self.range_worst,
                      rejected_commands=self.rejected_commands,
                      rejected_goals=self.rejected_goals, resends=self.resends,
                      resets=self.resets, paused=self.paused, diverged=self.diverged,
                      finished=self.finished_sim, hand_x_m=float(hand[0]),
                      hand_z_m=float(hand[1]))
        if self.range_worst_joint:
            values['joint_range_worst_joint'] = self.range_worst_joint
        if self.goal is not None:
            values.update(goal_x_m=float(self.goal[0]), goal_z_m=float(self.goal[1]),
                          hand_error_m=float(np.hypot(*(hand - self.goal))))
        if self._last_reject:
            values['last_rejected'] = self._last_reject
        if self.diverged:
            return ERROR, 'state diverged: holding, call reset', values
        if pacer.stale:
            return WARN, 'motor commands stale: y = 0', values
        if self.finished_sim:
            return OK, 'finished', values
        if self.paused:
            return OK, 'paused', values
        if not self.gate.opened:
            return OK, 'at rest, waiting for the loop (a goal, the networks, the recorder)', values
        return OK, 'running', values

    def publish_diagnostics(self, periodic: bool = False) -> None:
        """Publish the status; the periodic (1 Hz) call restarts the rate window."""
        level, message, values = self.status()
        self.diagnostics.publish(self.t_ns, level, message, values)
        if not periodic:
            return
        self._diag_ticks = 0
        self._diag_wall = wall_ns()
        self._diag_sim = self.t_ns


def main(args: list[str] | None = None) -> int:
    """Run the plant node."""
    return run_node(Plant, args)


if __name__ == '__main__':
    sys.exit(main())
