# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The motoneuron network node: motoneuron states v (Eq. 13) and motor command y (Eq. 14).

Tick k (``torque_command`` N_k and the plant's ``joint_states`` effort T_k, matched by
stamp t_k):

* T_fb = feedback_torque(T_k, y_k), y_k = this node's previous output (0 at the start);
* publish ``motoneuron_state`` = v_k stamped t_k (the state at that time);
* v_{k+1} = motoneuron_step(v_k, N_k, T_fb, dt);
* publish ``motor_command`` position = y_{k+1} = motor_command(v_{k+1}), stamped t_k.

The network starts at v_0 = 0. A tick stamped earlier than the last one seen is a reset of the
plant: v and y start again from 0. A torque command received twice (lockstep resend) is
answered again with the same messages.
"""

from __future__ import annotations

import sys

import numpy as np
from sensor_msgs.msg import JointState

from neuroarm_ros.nodes.common import ArmNode, run_node
from neuroarm_ros.nodes.convert import JointStateReader, JointStateWriter
from neuroarm_ros.nodes.diagnostics import InputCounters
from neuroarm_ros.nodes.qos import SIGNAL_QOS
from neuroarm_ros.nodes.simtime import stamp_ns

__all__ = ['MotoneuronNetwork', 'main']

#: Ticks kept waiting for a matching partner message.
_KEEP = 64


class MotoneuronNetwork(ArmNode):
    """Integrates v from the torque command and the muscle torque; outputs y."""

    NAME = 'motoneuron_network'
    PARAMS = ()

    def __init__(self, arm=None, **kwargs):
        """Set up topics; v starts at 0."""
        super().__init__(arm, **kwargs)
        arm = self.arm
        self._js_reader = JointStateReader(arm.joint_names, 'joint_states')
        self._n_reader = JointStateReader(arm.joint_names, 'torque_command')
        self._cmd_out = JointStateWriter(arm.muscle_names)
        self._state_out = JointStateWriter(arm.muscle_names)
        self._pub_cmd = self.create_publisher(JointState, 'motor_command', SIGNAL_QOS)
        self._pub_state = self.create_publisher(JointState, 'motoneuron_state', SIGNAL_QOS)
        self.create_subscription(JointState, 'joint_states', self._on_joint_states, SIGNAL_QOS)
        self.create_subscription(JointState, 'torque_command', self._on_torque, SIGNAL_QOS)
        self.inputs = InputCounters(('joint_states', 'torque_command'), self.get_logger())
        self.rejected = self.inputs.rejected
        self.resets = 0
        self._latest_js = -1
        self._restart()

    def _restart(self) -> None:
        """Start again: v = 0, y = 0, empty buffers (start-up, plant reset)."""
        n = len(self.arm.muscle_names)
        self.v = np.zeros(n)
        self.y = np.zeros(n)
        self._torques: dict[int, np.ndarray] = {}
        self._commands: dict[int, np.ndarray] = {}
        self._done_ns = -1
        self.t_ns = 0

    def _on_joint_states(self, msg: JointState) -> None:
        ns = stamp_ns(msg.header.stamp)
        torque = self.inputs.read('joint_states', lambda: self._js_reader.read(msg, 'effort'))
        if torque is None:
            return
        if ns < self._latest_js:
            self.resets += 1
            self._restart()
        self._latest_js = ns
        if ns <= self._done_ns:
            return
        self._torques[ns] = torque
        self._try(ns)

    def _on_torque(self, msg: JointState) -> None:
        ns = stamp_ns(msg.header.stamp)
        n = self.inputs.read('torque_command', lambda: self._n_reader.read(msg, 'effort'))
        if n is None:
            return
        if ns > self._latest_js + 2 * self.dt_ns:
            return     # from before a reset
        if ns == self._done_ns:
            self._pub_state.publish(self._state_out.msg)     # a resend: answer again
            self._pub_cmd.publish(self._cmd_out.msg)
            return
        if ns < self._done_ns:
            return
        self._commands[ns] = n
        self._try(ns)

    def _try(self, ns: int) -> None:
        if ns not in self._torques or ns not in self._commands:
            return
        arm = self.arm
        t_fb = arm.feedback_torque(self._torques[ns], self.y)
        self._pub_state.publish(self._state_out.fill(ns, self.v))
        v1 = arm.motoneuron_step(self.v, self._commands[ns], t_fb, self.dt)
        y1 = arm.motor_command(v1)
        self._pub_cmd.publish(self._cmd_out.fill(ns, y1))
        self.v, self.y = v1, y1
        self._done_ns = ns
        self.t_ns = ns
        self.inputs.tick()
        for buf in (self._torques, self._commands):
            for key in [k for k in buf if k <= ns]:
                del buf[key]
            if len(buf) > _KEEP:
                for key in sorted(buf)[:-_KEEP]:
                    del buf[key]

    def publish_diagnostics(self, periodic: bool = False) -> None:
        """Publish rate and counts of rejected inputs."""
        level, message, values = self.inputs.status(periodic)
        self.diagnostics.publish(self.t_ns, level, message, {
            'mode': self.p['mode'], 'sim_time_s': self.t_ns * 1e-9, 'resets': self.resets,
            **values})


def main(args: list[str] | None = None) -> int:
    """Run the motoneuron network node."""
    return run_node(MotoneuronNetwork, args)


if __name__ == '__main__':
    sys.exit(main())
