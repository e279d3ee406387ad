# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The plant's start gate: when the first step may happen (docs/TIMING.md).

The plant publishes tick 0 and rests there until the loop is closed. A DDS writer sees a
subscription before the subscriber has matched the writer, so stepping at once would lose
the first ticks for it; and the posture network computes nothing before its first goal.
:class:`StartGate` decides, polled by the plant's timer, from what the plant can observe:
the ``joint_states`` subscription count, whether every reliable subscriber acknowledged
tick 0, whether a posture network is on ``torque_command`` and whether its first torque
command came. Pure Python, no rclpy.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

__all__ = ['ACK_WAIT_MAX', 'GateStep', 'START_GRACE', 'StartGate']

#: Wall ns between the subscribers' arrival and the first step (discovery to settle). The
#: acknowledgements of tick 0 prove the links; the grace is a margin over them (it was 200
#: ms, 0.2 s of every start, from before the gate waited for acknowledgements).
START_GRACE = 20_000_000
#: Wall ns the gate waits at most for the subscribers to acknowledge tick 0 (a
#: subscriber's side of discovery took over 5 s on a loaded 2-core machine).
ACK_WAIT_MAX = 30_000_000_000


class GateStep(NamedTuple):
    """What the plant does after a poll of the gate."""

    announce: bool = False    #: publish tick 0 once more, for the subscribers to acknowledge
    open: bool = False        #: the gate opened now: publish tick 0 once more and step on
    unacked: bool = False     #: it opened without every acknowledgement (ACK_WAIT_MAX passed)


class StartGate:
    """Opens once, when the loop can start without losing a tick for anyone.

    Invariant: :attr:`opened` becomes True at most once, and only at a poll where at least
    ``required`` subscriptions of ``joint_states`` have been matched without a break for
    the grace (``grace_ns``; with chaos, drawn anew each time the count is reached), every
    reliable subscriber has acknowledged tick 0 (or ``ack_max_ns`` have passed since the
    count was reached), if a posture network publishes ``torque_command``, its first
    torque command has come, and (lockstep) if a motoneuron network publishes
    ``motor_command``, the command of the first step has come: every link that ends at the
    plant has delivered. With ``required`` 0 only the last two conditions hold it.

    Args:
        required: joint_states subscriptions to wait for (0: none).
        grace_ns: wall ns the count must hold before the gate opens.
        ack_max_ns: wall ns to wait at most for the acknowledgements.
        chaos: a :class:`~neuroarm_ros.nodes.chaos.Chaos` (None: off): draws each grace
            uniform in [0, 2 grace], so the gate opens at random moments.
    """

    def __init__(self, required: int, grace_ns: int = START_GRACE,
                 ack_max_ns: int = ACK_WAIT_MAX, chaos=None):
        """Closed, the count not reached."""
        self.required = int(required)
        self.grace_ns = int(grace_ns)
        self.ack_max_ns = int(ack_max_ns)
        self.chaos = chaos
        self.opened = False
        self._since: int | None = None     # wall ns the count was reached
        self._grace = self.grace_ns

    def poll(self, now: int, subscribers: int, acked: Callable[[], bool],
             posture_waiting: Callable[[], bool],
             command_waiting: Callable[[], bool] = lambda: False) -> GateStep:
        """Check the gate at ``now``; once open it stays open.

        Args:
            now: wall ns.
            subscribers: the joint_states subscription count now.
            acked: whether every reliable subscriber has acknowledged what was published.
            posture_waiting: whether a posture network is there whose first torque command
                has not come yet (a graph query).
            command_waiting: whether a motoneuron network is there whose motor command of
                the first step has not come yet (lockstep; asked last: a graph query).
        """
        if self.opened:
            return GateStep()
        if subscribers < self.required:
            self._since = None
            return GateStep()
        announce = False
        if self._since is None:
            self._since = now
            announce = True
            if self.chaos is not None:
                self._grace = int(self.chaos.uniform(0.0, 2.0 * self.grace_ns))
        waited = now - self._since
        unacked = False
        if self.required:
            if waited < self._grace:
                return GateStep(announce)
            if not acked():
                if waited < self.ack_max_ns:
                    return GateStep(announce)      # a subscriber has not matched yet
                unacked = True
        if posture_waiting():
            return GateStep(announce)     # the posture network has no goal yet: loop open
        if command_waiting():
            return GateStep(announce)     # motor_command has not reached the plant yet
        self.opened = True
        return GateStep(announce, True, unacked)
