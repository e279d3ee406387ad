# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The compiled single steps (model/compiled_step.py) compute what the numpy steps compute.

Both are a model/backend.py ``Steps`` of an arm, chosen by ``steps_for``; an Arm is numpy.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from neuroarm_ros.model import Arm, backend, compiled, compiled_step, load_arm, PlantState
from neuroarm_ros.model.backend import NumpySteps, Steps
from neuroarm_ros.model.compiled_step import CompiledSteps
from neuroarm_ros.model.config import config_dir, load_network
from neuroarm_ros.model.pipeline import simulate_pipeline

__all__: list[str] = []

pytestmark = pytest.mark.skipif(not backend.available(), reason='numba is not installed')


SHIPPED = load_arm()
ROUND4 = load_arm(config_dir() / 'variants' / 'body_round4.yaml',
                  config_dir() / 'variants' / 'network_round4.yaml')
ARM = SHIPPED
ARMS = {
    'shipped': ARM,                                  # delta_clock goal
    'round4': ROUND4,                                # delta_clock sequence
    'round4 goal clock': Arm(ROUND4.body, dataclasses.replace(ROUND4.network,
                                                              delta_clock='goal')),
    'no gravity': SHIPPED.ablated('gravity'),
    'no passive': SHIPPED.ablated('passive'),
    'round4 no gravity': ROUND4.ablated('gravity'),
}


def _both(arm: Arm) -> tuple[Steps, Steps]:
    """The arm's compiled and numpy steps."""
    fast, slow = backend.steps_for(arm, 'compiled'), backend.steps_for(arm, 'numpy')
    assert isinstance(fast, CompiledSteps) and isinstance(slow, NumpySteps)
    return fast, slow


def _close(fast: np.ndarray, slow: np.ndarray, rtol: float) -> None:
    """Equal to ``rtol`` relative, or absolute where the numbers are O(1) or smaller."""
    assert fast.shape == slow.shape
    np.testing.assert_allclose(fast, slow, rtol=rtol, atol=rtol)


def _samples(arm: Arm, n: int, seed: int):
    """Random plant states, commands, networks' inputs, goals and times (small and large)."""
    rng = np.random.default_rng(seed)
    low, high = arm.soft_range.T + [[0.1], [-0.1]]      # postures within Table 1's ranges
    for k in range(n):
        q = rng.uniform(low, high)
        state = PlantState(q, rng.normal(0.0, 3.0, 3), rng.uniform(0.0, 1.0, 8))
        y = rng.uniform(0.0, 1.0, 8)
        u = np.clip(q + rng.normal(0.0, 0.1, 3), low, high)
        hand = arm.skeleton.hand(q)
        t_fb = rng.normal(0.0, 10.0, 3)
        goal = rng.uniform([0.2, -0.3], [0.65, 0.4])
        # t small, around 1 s (where kappa reaches kappa_max) and later (kappa capped).
        t = (rng.uniform(0.0, 0.05), rng.uniform(0.5, 1.5), rng.uniform(1.5, 4.0))[k % 3]
        origin = rng.normal(0.0, 5.0, 3) if k % 2 else None
        elapsed = rng.uniform(0.0, 3.0) if k % 4 >= 2 else 0.0
        qd = state.qd if k % 5 else None
        yield state, y, u, hand, t_fb, goal, t, arm.weight(goal, hand), origin, elapsed, qd


def _check_steps(arm: Arm, n: int = 60, seed: int = 1) -> None:
    fast, slow = _both(arm)
    for state, y, u, hand, t_fb, goal, t, w, origin, elapsed, qd in _samples(arm, n, seed):
        fast_p = fast.plant_step(state, y)
        slow_p = slow.plant_step(state, y)
        assert isinstance(fast_p, PlantState) and isinstance(slow_p, PlantState)
        for a, b in zip(fast_p, slow_p):
            _close(a, b, 1e-12)
        np.testing.assert_array_equal(slow_p.q, arm.plant_step(state, y).q)   # the Arm's
        assert not np.array_equal(fast_p.qd, state.qd)     # the step moved the plant
        fast_o = fast.plant_outputs(state)
        slow_o = slow.plant_outputs(state)
        assert fast_o._fields == slow_o._fields
        for name, a, b in zip(fast_o._fields, fast_o, slow_o):
            scale = 1e-12 * max(1.0, np.abs(b).max())      # forces are hundreds of N
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=scale, err_msg=name)
        args = (u, state.q, hand, t_fb, goal, t, w)
        fast_u = fast.posture_step(*args, origin=origin, elapsed=elapsed, qd=qd)
        slow_u = slow.posture_step(*args, origin=origin, elapsed=elapsed, qd=qd)
        assert np.all(np.isfinite(slow_u))
        _close(fast_u, slow_u, 1e-12)
        assert not np.array_equal(fast_u, u)            # the step moved u


def test_dt_none_is_the_arms_tick():
    fast, slow = _both(ARM)
    state, y, u, hand, t_fb, goal, t, w, _, _, _ = next(_samples(ARM, 1, seed=2))
    args = (u, state.q, hand, t_fb, goal, t, w)
    for steps in (fast, slow):
        np.testing.assert_array_equal(steps.plant_step(state, y).q,
                                      steps.plant_step(state, y, ARM.dt).q)
        np.testing.assert_array_equal(steps.posture_step(*args), steps.posture_step(*args, ARM.dt))
        assert not np.array_equal(steps.posture_step(*args), steps.posture_step(*args, 2 * ARM.dt))


@pytest.mark.parametrize('name', ARMS)
def test_single_steps_equal_numpy(name):
    _check_steps(ARMS[name], seed=len(name))


def test_single_steps_equal_numpy_with_damping(damped_network):
    arm = Arm(ARM.body, load_network(damped_network))
    assert arm.network.damping == 1.0
    _check_steps(arm, seed=5)
    # The damping term reaches the compiled step: without qd the result differs.
    fast, _ = _both(arm)
    state, _, u, hand, t_fb, goal, t, w, _, _, _ = next(_samples(arm, 1, seed=9))
    args = (u, state.q, hand, t_fb, goal, t, w)
    assert not np.allclose(fast.posture_step(*args, qd=state.qd), fast.posture_step(*args))


@pytest.mark.parametrize('name', ['shipped', 'round4', 'round4 goal clock'])
def test_clock_options_reach_the_compiled_step(name):
    """kappa_max caps kappa, and the delta clock follows elapsed only with 'sequence'."""
    arm = ARMS[name]
    fast, slow = _both(arm)
    assert arm.posture.kappa(3.0) == arm.network.kappa_max
    state, _, u, hand, t_fb, goal, _, w, origin, _, qd = next(_samples(arm, 1, seed=3))
    for t in (0.0, 0.004, 0.9, 3.0, 6.0):
        for elapsed in (0.0, 2.5):
            args = (u, state.q, hand, t_fb, goal, t, w)
            _close(fast.posture_step(*args, origin=origin, elapsed=elapsed, qd=qd),
                   slow.posture_step(*args, origin=origin, elapsed=elapsed, qd=qd), 1e-12)
    args = (u, state.q, hand, t_fb, goal, 0.2, w)
    moved = not np.array_equal(fast.posture_step(*args, elapsed=0.0),
                               fast.posture_step(*args, elapsed=2.5))
    assert moved == (arm.network.delta_clock == 'sequence')


@pytest.mark.parametrize('name', ['shipped', 'round4'])
def test_one_second_of_the_pipeline_equals_numpy(name):
    """200 ticks of every hop (a goal switch half way): compiled and numpy agree to 1e-9."""
    arm = ARMS[name]
    switches = [(100, (0.35, 0.25))]
    fast = simulate_pipeline(arm, (0.5, 0.1), 1.0, switches=switches, backend='compiled')
    slow = simulate_pipeline(arm, (0.5, 0.1), 1.0, switches=switches, backend='numpy')
    assert np.ptp(slow.q, axis=0).max() > 0.1                       # the arm did reach
    for field in ('q', 'qd', 'a', 'u', 'v'):
        _close(getattr(fast, field), getattr(slow, field), 1e-9)


def test_the_arm_computes_with_numpy_whatever_the_steps():
    """Making steps leaves the arm as it was: no backend attribute, batches stay numpy."""
    before = dict(vars(ARM))
    _both(ARM)
    assert vars(ARM).keys() == before.keys() and not hasattr(ARM, 'steps')
    state = ARM.rest_state()
    batch = PlantState(*(np.stack((x, x)) for x in state))
    y = np.full(8, 0.3)
    stepped = ARM.plant_step(batch, y)
    np.testing.assert_array_equal(stepped.q[0], stepped.q[1])
    np.testing.assert_array_equal(stepped.q[0], NumpySteps(ARM).plant_step(state, y).q)
    assert ARM.plant_outputs(batch).F.shape == (2, 8)
    hand = ARM.skeleton.hand(state.q)
    u = ARM.posture_step(state.q + 0.1, state.q, hand, np.ones(3), None, 0.1, 6.3)
    assert u.shape == (3,) and np.all(np.isfinite(u))            # before any goal


def test_the_default_and_the_switch(monkeypatch):
    """The default backend is compiled (numba here) unless NEUROARM_COMPILED_STEPS is 0."""
    monkeypatch.delenv(backend.ENV, raising=False)
    assert backend.default() == 'compiled'
    assert isinstance(backend.steps_for(ARM), CompiledSteps)
    monkeypatch.setenv(backend.ENV, '0')
    assert backend.default() == 'numpy'
    assert isinstance(backend.steps_for(ARM), NumpySteps)
    assert isinstance(backend.steps_for(ARM, 'compiled'), CompiledSteps)   # explicit wins
    monkeypatch.setenv(backend.ENV, '1')
    assert isinstance(backend.steps_for(ARM), CompiledSteps)


@pytest.mark.parametrize('name', ['cuda', 'Numpy', ''])
def test_an_unknown_backend_is_one_line(name):
    with pytest.raises(ValueError, match='unknown step backend') as info:
        backend.steps_for(ARM, name)
    assert '\n' not in str(info.value) and 'numpy, compiled' in str(info.value)


def test_the_nodes_and_the_pipeline_take_the_default(monkeypatch):
    """Lockstep equals the pipeline: both step with the default (numba here, or the switch)."""
    from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork
    from neuroarm_ros.nodes.plant import Plant
    from neuroarm_ros.nodes.posture_network import PostureNetwork
    assert Plant.STEPS is None and PostureNetwork.STEPS is None
    assert MotoneuronNetwork.STEPS == 'numpy'          # it steps nothing compiled
    runs = {name: simulate_pipeline(ARM, (0.5, 0.1), 0.1, backend=name).u
            for name in backend.BACKENDS}
    assert not np.array_equal(runs['numpy'], runs['compiled'])   # rounding tells them apart
    for switch, name in (('1', 'compiled'), ('0', 'numpy')):
        monkeypatch.setenv(backend.ENV, switch)
        np.testing.assert_array_equal(simulate_pipeline(ARM, (0.5, 0.1), 0.1).u, runs[name])


def test_an_arm_loads_no_compiler():
    """Building an Arm, or its numpy steps, imports no numba: model readers start fast."""
    code = ('import sys; from neuroarm_ros.model import backend, load_arm; '
            'backend.steps_for(load_arm(), "numpy"); print("numba" in sys.modules)')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == 'False'


def test_warm_up_returns_seconds():
    assert 0.0 <= backend.warm_up() < 60.0


def test_the_kernels_are_defined_beside_the_parts_they_call():
    # numba's cache checks only the time stamp of a kernel's own file: a kernel defined in
    # compiled_step.py would keep stale code of compiled.py's parts after an edit of those.
    kernels = [v for v in vars(compiled_step).values() if hasattr(v, 'py_func')]
    assert kernels
    for kernel in kernels:
        assert kernel.py_func.__code__.co_filename == compiled.__file__, kernel


def test_warm_up_of_the_steps_skips_numbas_blas_probe():
    # a fresh process, as a node's: the steps load without scipy.linalg, which imports after
    script = ('import sys\n'
              'from neuroarm_ros.model import backend\n'
              'backend.warm_up()\n'
              'print("scipy.linalg" in sys.modules, "scipy.linalg.cython_blas" in sys.modules)\n'
              'import scipy.linalg.cython_blas\n'
              'print(scipy.linalg.cython_blas is not None)\n')
    out = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                         timeout=300, check=True).stdout.split()
    assert out == ['False', 'False', 'True']
