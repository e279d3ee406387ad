# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The fidelity benchmark: a fixed battery of reaches and a scorecard against human data.

The battery (config/fidelity.yaml ``battery``, run on each goal set of ``goal_sets``):

- **rest**: ``rest_reaches`` random goals 10-60 cm from the hand at rest, from rest;
- **held**: up and down between the same two points at each of ``vertical_amplitudes``
  around the set's ``vertical_centre``, and forward at each of ``forward_amplitudes``
  around its ``forward_centre``, each from its start posture held ``hold`` s
  (:func:`posture_at`: the joint angles of a start point, the wrist as near its neutral
  angle as the soft ranges allow, every joint 0.1 rad inside them);
- **chained**: ``chains`` chains of random upper-workspace goals (the set's seed) side by
  side, each of ``chain_links`` scored reaches from where the reach before left the arm
  (a chain's first goal is reached from rest, unscored);
- **history**: the rest goals again, from the rest posture held ``hold`` s;
- **ablations**: the ``thesis_amplitude`` up, down and forward reaches with gravity and
  with the passive elastic torque ablated (:meth:`Arm.ablated`), each from the same
  posture held by the ablated arm.

Every reach runs ``duration`` s. The scorecard has one :class:`Row` a claim and goal set:

- ``reach.<start>.<metric>`` for start rest, held, chained and metric final_error,
  speed_peaks, movement_time, peak_ratio (peak speed x T / distance, T the movement time
  extended to the whole minimum-jerk duration, ``MT / 0.881``, so that minimum jerk gives
  1.875), at each delay level: ``zero``, ``default`` (the arm's or the ``delays`` given),
  ``scaled`` (``delay_factor`` x the default, :meth:`LoopDelays.scaled`);
- ``asymmetry.peak_time`` (relative time to peak speed down - up, least over the vertical
  pairs), ``asymmetry.upward_peak_time`` (every upward vertical reach);
- ``amplitude.growth`` (the least increase of movement time from one amplitude to the next,
  up, down and forward), ``amplitude.mt_30cm`` (up and down at 30 cm),
  ``amplitude.up_down`` (the largest |MT_up - MT_down| of a pair);
- ``thesis.curvature`` (the least curvature of the upward reaches), ``thesis.gravity`` and
  ``thesis.passive`` (the mean |change of curvature| over the ablated reaches; the direction
  of each bow, intact and ablated, in ``detail``);
- ``history.rms_path`` (the largest RMS distance between the hand of a reach from rest and
  of the same reach from the rest posture held);
- ``equilibrium.early_speed`` (each held start posture with the goal left at its hand:
  the largest hand speed in the first ``early_window`` s, over the peak speed of the reach
  from that posture);
- ``muscle.antagonist_burst`` (the least, over the held reaches, of the antagonists' rise of
  activation from peak speed on while the hand decelerates, over the largest activation of
  any muscle during the movement; the antagonists of a reach are the muscles whose torque
  turns its most-moving joint against the way it moves).

Rows other than the reach rows are measured at the default delays. A row's ``measured`` is
its worst case (a number, or [least, largest] for a range target); ``failing`` counts the
reaches (or pairs) outside the target. The reach arrays are computed once a distinct set of
delays (three equal levels cost one run).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
import os
from pathlib import Path
from typing import Any

import numpy as np

from neuroarm_ros.model.arm import Arm
from neuroarm_ros.model.config import _Reader, config_dir, load_yaml
from neuroarm_ros.model.criteria import random_goals
from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.errors import ConfigError, ModelError
from neuroarm_ros.model.metrics import _MJ_EDGE, reach_metrics, ReachMetrics, tangential_speed
from neuroarm_ros.model.reference import held_state, simulate_batch, Trajectory

__all__ = ['DELAY_LEVELS', 'FidelityConfig', 'GOAL_SETS', 'GoalSet', 'REACH_METRICS', 'Row',
           'Scorecard', 'TARGET_KINDS', 'Target', 'bow', 'load_fidelity', 'misses',
           'posture_at', 'run_battery', 'scorecard', 'shortfall']

#: The goal sets of config/fidelity.yaml, and what ``goal_set='all'`` runs.
GOAL_SETS = ('fitted', 'held-out')
#: The delay levels of the reach rows.
DELAY_LEVELS = ('zero', 'default', 'scaled')
#: The starts of the reach rows.
STARTS = ('rest', 'held', 'chained')
#: The metrics of the reach rows.
REACH_METRICS = ('final_error', 'speed_peaks', 'movement_time', 'peak_ratio')
#: How each target is compared: 'max', 'min' or 'range'.
TARGET_KINDS = {
    'final_error': 'max', 'speed_peaks': 'range', 'movement_time': 'range',
    'peak_ratio': 'range', 'asymmetry': 'min', 'upward_peak_time': 'range',
    'mt_growth': 'min', 'mt_30cm': 'range', 'mt_up_down': 'max', 'curvature': 'min',
    'gravity_ablation': 'min', 'passive_ablation': 'min', 'history': 'max',
    'early_speed': 'max', 'antagonist_burst': 'min',
}
_BATTERY_KEYS = ('duration', 'hold', 'vertical_amplitudes', 'forward_amplitudes',
                 'thesis_amplitude', 'rest_reaches', 'chains', 'chain_links', 'distance',
                 'early_window', 'delay_factor')
#: rad: how far inside the soft joint ranges a start posture of the battery stays.
POSTURE_MARGIN = 0.1
#: Fraction of the minimum-jerk duration during which its speed is above the 5 % onset.
_MJ_MIDDLE = 1.0 - 2.0 * _MJ_EDGE


# --- configuration ------------------------------------------------------------------------
@dataclass(frozen=True)
class Target:
    """What a row's measurement is held to."""

    kind: str            #: 'max', 'min' or 'range'
    low: float | None    #: the least accepted value (None: unbounded)
    high: float | None   #: the largest accepted value (None: unbounded)
    unit: str
    source: str

    def holds(self, value: float) -> bool:
        """Whether ``value`` meets the target (NaN never does)."""
        if not np.isfinite(value):
            return False
        return ((self.low is None or value >= self.low - 1e-12)
                and (self.high is None or value <= self.high + 1e-12))

    def distance(self, value: float) -> float:
        """How far ``value`` lies outside the target, in [0, 1): 0 inside, d / (d + scale).

        d is the distance to the nearest accepted value; scale the target's width (range)
        or magnitude. NaN counts as 1.
        """
        if not np.isfinite(value):
            return 1.0
        scale = max(abs(x) for x in (self.low, self.high) if x is not None) or 1.0
        if self.kind == 'range' and self.high > self.low:
            scale = self.high - self.low
        out = max(0.0, (self.low - value) if self.low is not None else 0.0,
                  (value - self.high) if self.high is not None else 0.0)
        return float(out / (out + scale))

    def text(self) -> str:
        """'<= 0.01', '>= 0.05' or '0.3..1'."""
        if self.kind == 'max':
            return f'<= {self.high:g}'
        if self.kind == 'min':
            return f'>= {self.low:g}'
        return f'{self.low:g}..{self.high:g}'


@dataclass(frozen=True)
class GoalSet:
    """One goal set of config/fidelity.yaml."""

    name: str
    seed: int
    vertical_centre: np.ndarray   #: (2,) m
    forward_centre: np.ndarray    #: (2,) m


@dataclass(frozen=True)
class FidelityConfig:
    """config/fidelity.yaml: goal sets, battery and targets."""

    sets: dict[str, GoalSet]
    duration: float
    hold: float
    vertical_amplitudes: tuple[float, ...]
    forward_amplitudes: tuple[float, ...]
    thesis_amplitude: float
    rest_reaches: int
    chains: int
    chain_links: int
    distance: tuple[float, float]
    early_window: float
    delay_factor: float
    targets: dict[str, Target]
    path: str = ''


def _count(r: _Reader, sec: dict, key: str, name: str) -> int:
    value = r.number(sec, key, name, positive=True)
    if value != int(value):
        raise ConfigError(f'{r.path}: {name}.{key} must be a whole number, got {value:g}')
    return int(value)


def _amplitudes(r: _Reader, sec: dict, key: str) -> tuple[float, ...]:
    value = r.entry(sec, key, 'battery')
    if (not isinstance(value, list) or not value
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0
                       for v in value)
            or any(b <= a for a, b in zip(value, value[1:]))):
        raise ConfigError(f'{r.path}: battery.{key} must be increasing amplitudes > 0 m, '
                          f'got {value!r}')
    return tuple(float(v) for v in value)


def _target(r: _Reader, sec: dict, key: str) -> Target:
    kind = TARGET_KINDS[key]
    item = sec[key]
    if kind == 'range':
        low, high = r.vector(sec, key, 'targets', 2)
        if high < low:
            raise ConfigError(f'{r.path}: targets.{key} must be [low, high], low <= high, '
                              f'got [{low:g}, {high:g}]')
        return Target(kind, float(low), float(high), item['unit'], item['source'])
    value = r.number(sec, key, 'targets')
    low, high = (None, value) if kind == 'max' else (value, None)
    return Target(kind, low, high, item['unit'], item['source'])


def load_fidelity(path: str | os.PathLike | None = None) -> FidelityConfig:
    """Load and validate a fidelity file (default ``config/fidelity.yaml``)."""
    path = Path(path) if path is not None else config_dir() / 'fidelity.yaml'
    r = _Reader(path, load_yaml(path))
    r.keys(r.data, ('goal_sets', 'battery', 'targets'), 'top level')
    gs = r.section('goal_sets', GOAL_SETS)
    sets = {}
    for name in GOAL_SETS:
        s = r.section(name, ('seed', 'vertical_centre', 'forward_centre'), gs, 'goal_sets.')
        where = f'goal_sets.{name}'
        seed = r.number(s, 'seed', where, nonnegative=True)
        if seed != int(seed):
            raise ConfigError(f'{path}: {where}.seed must be a whole number, got {seed:g}')
        sets[name] = GoalSet(name, int(seed), r.vector(s, 'vertical_centre', where, 2),
                             r.vector(s, 'forward_centre', where, 2))
    b = r.section('battery', _BATTERY_KEYS)
    distance = r.vector(b, 'distance', 'battery', 2)
    if not 0 < distance[0] < distance[1]:
        raise ConfigError(f'{path}: battery.distance must be [low, high] m, 0 < low < high')
    vertical = _amplitudes(r, b, 'vertical_amplitudes')
    forward = _amplitudes(r, b, 'forward_amplitudes')
    thesis = r.number(b, 'thesis_amplitude', 'battery', positive=True)
    if 0.3 not in vertical:
        raise ConfigError(f'{path}: battery.vertical_amplitudes must hold 0.3 m (the 30 cm row)')
    if thesis not in vertical or thesis not in forward:
        raise ConfigError(f'{path}: battery.thesis_amplitude {thesis:g} m must be one of '
                          'vertical_amplitudes and of forward_amplitudes')
    t = r.section('targets', tuple(TARGET_KINDS))
    return FidelityConfig(
        sets=sets,
        duration=r.number(b, 'duration', 'battery', positive=True, high=30.0),
        hold=r.number(b, 'hold', 'battery', positive=True, high=30.0),
        vertical_amplitudes=vertical,
        forward_amplitudes=forward,
        thesis_amplitude=thesis,
        rest_reaches=_count(r, b, 'rest_reaches', 'battery'),
        chains=_count(r, b, 'chains', 'battery'),
        chain_links=_count(r, b, 'chain_links', 'battery'),
        distance=(float(distance[0]), float(distance[1])),
        early_window=r.number(b, 'early_window', 'battery', positive=True),
        delay_factor=r.number(b, 'delay_factor', 'battery', positive=True, high=10.0),
        targets={key: _target(r, t, key) for key in TARGET_KINDS},
        path=str(path),
    )


# --- geometry -----------------------------------------------------------------------------
def posture_at(arm: Arm, point, margin: float = POSTURE_MARGIN, samples: int = 721
               ) -> np.ndarray:
    """Joint angles (3,) rad that put the hand on ``point`` (2,) m, inside the soft ranges.

    Every joint stays ``margin`` rad inside its soft range, the wrist as near its neutral
    angle as that allows. The wrist angle is searched on ``samples`` points of its soft
    range; for each, the shoulder and elbow follow in closed form (the elbow flexed,
    q[1] > 0). Raises :class:`ModelError` (one line) when no posture qualifies.
    """
    point = np.asarray(point, dtype=float)
    l1, l2, l3 = arm.skeleton.lengths
    lo, hi = arm.soft_range[:, 0], arm.soft_range[:, 1]
    r = float(np.hypot(*point))
    theta = np.arctan2(point[0], -point[1])      # link k points along (sin phi, -cos phi)
    q3 = np.linspace(lo[2], hi[2], samples)
    lp = np.hypot(l2 + l3 * np.cos(q3), l3 * np.sin(q3))     # forearm + hand as one link
    beta = np.arctan2(l3 * np.sin(q3), l2 + l3 * np.cos(q3))
    c = (r * r - l1 * l1 - lp * lp) / (2 * l1 * lp)
    bend = np.arccos(np.clip(c, -1.0, 1.0))
    q2 = bend - beta
    q1 = theta - np.arctan2(lp * np.sin(bend), l1 + lp * np.cos(bend))
    q = np.stack((q1, q2, q3), axis=-1)
    ok = (np.abs(c) <= 1.0) & np.all((q >= lo + margin) & (q <= hi - margin), axis=-1)
    if not ok.any():
        raise ModelError(f'no posture puts the hand on ({point[0]:.3f}, {point[1]:.3f}) m '
                         f'with every joint {margin:g} rad inside its soft range')
    i = int(np.argmin(np.where(ok, np.abs(q3 - arm.passive.neutral[2]), np.inf)))
    return q[i]


def bow(hand: np.ndarray, start: np.ndarray, goal: np.ndarray) -> tuple[str, float]:
    """Which way a path bows from its chord, and by how much (m).

    The direction is that of the largest deviation (from the chord to the path point
    farthest from it), named by its larger component: 'forward', 'backward', 'up', 'down'.
    """
    hand = np.asarray(hand, dtype=float)
    start = np.asarray(start, dtype=float)
    d = np.asarray(goal, dtype=float) - start
    s = np.clip((hand - start) @ d / max(float(d @ d), 1e-12), 0.0, 1.0)
    dev = hand - (start + s[:, None] * d)
    i = int(np.argmax(np.linalg.norm(dev, axis=-1)))
    dx, dz = dev[i]
    if abs(dx) >= abs(dz):
        name = 'forward' if dx > 0 else 'backward'
    else:
        name = 'up' if dz > 0 else 'down'
    return name, float(np.hypot(dx, dz))


def _direction(start: np.ndarray, goal: np.ndarray) -> str:
    dx, dz = np.asarray(goal) - np.asarray(start)
    if abs(dz) >= abs(dx):
        return 'up' if dz > 0 else 'down'
    return 'forward' if dx > 0 else 'backward'


def _rest_goals(arm: Arm, n: int, seed: int, distance: tuple[float, float]) -> np.ndarray:
    rng = np.random.default_rng(seed)
    home = arm.skeleton.hand(arm.rest_posture())
    goals: list[np.ndarray] = []
    while len(goals) < n:
        for g in home + rng.uniform(-distance[1], distance[1], size=(8 * n, 2)):
            if (distance[0] <= np.linalg.norm(g - home) <= distance[1]
                    and arm.reachable(g, margin=POSTURE_MARGIN) and len(goals) < n):
                goals.append(g)
    return np.array(goals)


def _chain_goals(arm: Arm, cfg: FidelityConfig, seed: int) -> np.ndarray:
    """(links + 1, chains, 2): random upper-workspace goals, 10-60 cm apart in a chain.

    Drawn in order from :func:`~neuroarm_ros.model.criteria.random_goals` of the set's seed,
    a goal too near or too far from the one before skipped.
    """
    pool = random_goals(arm, 200, seed=seed)
    lo, hi = cfg.distance
    chains = []
    at = 0
    for _ in range(cfg.chains):
        chain = [pool[at]]
        at += 1
        while len(chain) < cfg.chain_links + 1:
            if at >= len(pool):
                raise ModelError('fidelity battery: too few random goals for the chains')
            if lo <= np.linalg.norm(pool[at] - chain[-1]) <= hi:
                chain.append(pool[at])
            at += 1
        chains.append(chain)
    return np.array(chains).transpose(1, 0, 2)


@dataclass(frozen=True)
class _Reach:
    """One scored reach of the battery: where it belongs and its label."""

    goal_set: str
    group: str          # 'rest', 'held', 'chained', 'history'
    direction: str      # 'up', 'down', 'forward', 'backward'
    amplitude: float    # m, the nominal distance (the measured chord for random goals)
    kind: str = ''      # 'vertical', 'forward' (held reaches), '' otherwise
    rest_lane: int = -1  # history reaches: the lane of the same reach from rest


@dataclass
class _Battery:
    """The battery's starts and goals, all goal sets side by side."""

    rest_goals: np.ndarray                 # (R, 2)
    rest_labels: list[_Reach]
    held_starts: np.ndarray                # (H, 3) rad
    held_goals: np.ndarray                 # (H, 2)
    held_labels: list[_Reach]
    chain_goals: np.ndarray                # (links + 1, C, 2)
    chain_sets: list[str]                  # (C,) the goal set of each chain
    thesis: np.ndarray                     # indices into the held lanes


def _battery(arm: Arm, cfg: FidelityConfig, sets: tuple[str, ...]) -> _Battery:
    rest_goals, rest_labels = [], []
    starts, goals, labels, thesis = [], [], [], []
    chain_goals, chain_sets = [], []
    rest_q = arm.rest_posture()
    home = arm.skeleton.hand(rest_q)
    for name in sets:
        gs = cfg.sets[name]
        rg = _rest_goals(arm, cfg.rest_reaches, gs.seed, cfg.distance)
        for g in rg:
            rest_goals.append(g)
            rest_labels.append(_Reach(name, 'rest', _direction(home, g),
                                      float(np.linalg.norm(g - home))))
        cx, cz = gs.vertical_centre
        for amp in cfg.vertical_amplitudes:
            low, high = np.array([cx, cz - amp / 2]), np.array([cx, cz + amp / 2])
            for a, b, d in ((low, high, 'up'), (high, low, 'down')):
                if amp == cfg.thesis_amplitude:
                    thesis.append(len(labels))
                starts.append(posture_at(arm, a))
                goals.append(b)
                labels.append(_Reach(name, 'held', d, amp, 'vertical'))
        fx, fz = gs.forward_centre
        for amp in cfg.forward_amplitudes:
            if amp == cfg.thesis_amplitude:
                thesis.append(len(labels))
            starts.append(posture_at(arm, (fx - amp / 2, fz)))
            goals.append(np.array([fx + amp / 2, fz]))
            labels.append(_Reach(name, 'held', 'forward', amp, 'forward'))
        first = len(rest_labels) - len(rg)
        for k, (g, lab) in enumerate(zip(rg, rest_labels[first:])):
            starts.append(rest_q)
            goals.append(g)
            labels.append(_Reach(name, 'history', lab.direction, lab.amplitude,
                                 rest_lane=first + k))
        cg = _chain_goals(arm, cfg, gs.seed)
        chain_goals.append(cg)
        chain_sets.extend([name] * cg.shape[1])
    for g in goals:
        if not arm.reachable(g):
            raise ModelError(f'fidelity battery: goal ({g[0]:.3f}, {g[1]:.3f}) m is outside '
                             'the reachable workspace')
    return _Battery(np.array(rest_goals), rest_labels, np.array(starts), np.array(goals),
                    labels, np.concatenate(chain_goals, axis=1), chain_sets,
                    np.array(thesis, dtype=int))


# --- running ------------------------------------------------------------------------------
@dataclass
class BatteryRun:
    """The trajectories of one battery at one set of delays (arrays (n, B, ...))."""

    delays: LoopDelays
    rest: Trajectory
    held: Trajectory
    chained: list[Trajectory]          # the scored links, each (n, C, ...)
    still: Trajectory | None = None    # the held lanes with the goal left at the hand
    ablated: dict[str, Trajectory] = field(default_factory=dict)   # the thesis lanes


def _held(arm: Arm, starts: np.ndarray, goals: np.ndarray, cfg: FidelityConfig,
          solver: str, delays: LoopDelays, still: bool = False):
    """Reaches from ``starts`` held ``cfg.hold`` s; ``still``: also (reaches, goal at hand)."""
    x = held_state(arm, starts, duration=cfg.hold, solver=solver, delays=delays)
    traj = simulate_batch(arm, goals, cfg.duration, start=x, solver=solver,
                          elapsed=cfg.hold, delays=delays)
    if not still:
        return traj
    return traj, simulate_batch(arm, arm.skeleton.hand(starts), cfg.early_window, start=x,
                                solver=solver, elapsed=cfg.hold, delays=delays)


def run_battery(arm: Arm, battery: _Battery, cfg: FidelityConfig, delays: LoopDelays,
                solver: str = 'auto', ablations: bool = False) -> BatteryRun:
    """Simulate the battery at ``delays``; ``ablations``: the thesis lanes ablated too."""
    with np.errstate(all='ignore'):
        rest = simulate_batch(arm, battery.rest_goals, cfg.duration, solver=solver,
                              delays=delays)
        held, still = _held(arm, battery.held_starts, battery.held_goals, cfg, solver, delays,
                            still=True)
        traj = simulate_batch(arm, battery.chain_goals[0], cfg.duration, solver=solver,
                              delays=delays)
        chained = []
        for goals in battery.chain_goals[1:]:
            traj = simulate_batch(arm, goals, cfg.duration, start=traj, solver=solver,
                                  delays=delays)
            chained.append(traj)
        run = BatteryRun(delays, rest, held, chained, still)
        if ablations:
            i = battery.thesis
            for part in ('gravity', 'passive'):
                run.ablated[part] = _held(arm.ablated(part), battery.held_starts[i],
                                          battery.held_goals[i], cfg, solver, delays)
    return run


def _lane(traj: Trajectory, b: int) -> tuple[np.ndarray, np.ndarray]:
    return traj.t, traj.hand[:, b]


def _metrics(traj: Trajectory, b: int) -> ReachMetrics:
    t, hand = _lane(traj, b)
    if not np.all(np.isfinite(hand)):
        nan = float('nan')
        return ReachMetrics(nan, nan, nan, nan, nan, nan, nan, nan, nan, 0, nan, nan)
    return reach_metrics(t, hand, traj.goal[b])


def peak_ratio(m: ReachMetrics) -> float:
    """Peak speed x T / distance, T = MT / 0.881 (the minimum-jerk duration): 1.875 for it."""
    if not m.chord > 0 or not m.movement_time > 0:
        return float('nan')
    return float(m.peak_speed * (m.movement_time / _MJ_MIDDLE) / m.chord)


def _reach_value(m: ReachMetrics, metric: str) -> float:
    if metric == 'peak_ratio':
        return peak_ratio(m)
    return float(getattr(m, metric))


# --- the scorecard ------------------------------------------------------------------------
@dataclass(frozen=True)
class Row:
    """One claim of the scorecard on one goal set (and, for reach rows, one delay level)."""

    name: str
    claim: str
    goal_set: str
    delay: str                  #: 'zero', 'default' or 'scaled'
    measured: Any               #: float, or [least, largest] for a range target; None: n/a
    target: str                 #: the target as text: '<= 0.01', '>= 0.05', '0.3..1'
    low: float | None           #: the least accepted value (None: unbounded)
    high: float | None          #: the largest accepted value (None: unbounded)
    unit: str
    source: str
    passed: bool
    failing: int                #: reaches (or pairs) outside the target
    count: int                  #: reaches (or pairs) judged
    shortfall: float            #: how far outside the target, relative to its scale
    detail: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Scorecard:
    """The rows of one benchmark run, with what it ran."""

    rows: tuple[Row, ...]
    goal_sets: tuple[str, ...]
    delays: dict                #: level -> {'afferent', 'internal', 'efferent', 'loop'} s
    solver: str
    config: str
    runs: dict = field(default_factory=dict, repr=False, compare=False)
    battery: Any = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        """The JSON form: goal sets, delays, misses a set, rows."""
        by_set = {s: sum(not r.passed for r in self.rows if r.goal_set == s)
                  for s in self.goal_sets}
        return _plain({'goal_sets': list(self.goal_sets), 'delays': self.delays,
                       'solver': self.solver, 'config': self.config, 'misses': misses(self),
                       'misses_by_set': by_set, 'rows': [asdict(r) for r in self.rows]})


def _plain(x):
    """``x`` with numpy scalars as Python ones and NaN / inf as None (strict JSON)."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x


def misses(card: Scorecard) -> int:
    """Rows of ``card`` that fail their target: the number a coefficient fit minimises."""
    return sum(not r.passed for r in card.rows)


def shortfall(card: Scorecard) -> float:
    """Sum over the rows of how far each lies outside its target (0 when all pass).

    Each row adds its worst reach's :meth:`Target.distance` (< 1), so this is continuous
    where :func:`misses` counts, and below the number of failing rows: a fit can use it to
    break ties.
    """
    return float(sum(r.shortfall for r in card.rows))


def _finite(x) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def _row(name: str, claim: str, goal_set: str, delay: str, target: Target,
         values, detail: dict | None = None, worst: str | None = None) -> Row:
    """A row judging every value of ``values`` against ``target``."""
    v = np.asarray(values, dtype=float).reshape(-1)
    count = len(v)
    if count == 0:
        return Row(name, claim, goal_set, delay, None, target.text(), target.low, target.high,
                   target.unit, target.source, False, 0, 0, 1.0,
                   dict(detail or {}, note='nothing to judge'))
    ok = np.array([target.holds(x) for x in v])
    dist = np.array([target.distance(x) for x in v])
    finite = v[np.isfinite(v)]
    detail = dict(detail or {})
    if len(finite) < count:
        detail['unmeasurable'] = count - len(finite)     # NaN: no reach to judge; they fail
    if not len(finite):
        measured = [None, None] if target.kind == 'range' else None
    elif target.kind == 'range':
        measured = [float(finite.min()), float(finite.max())]
    else:
        pick = worst or ('max' if target.kind == 'max' else 'min')
        measured = float(finite.max() if pick == 'max' else finite.min())
    return Row(name, claim, goal_set, delay, measured, target.text(), target.low, target.high,
               target.unit, target.source, bool(ok.all()), int((~ok).sum()), count,
               float(dist.max()), detail)


_REACH_CLAIMS = {
    'final_error': 'the hand ends on the goal',
    'speed_peaks': 'one speed peak (a bell)',
    'movement_time': 'movement time (5 % of peak speed on and off) of a human reach',
    'peak_ratio': 'peak speed x T / distance near minimum jerk (1.875)',
}
_START_CLAIMS = {'rest': 'from rest', 'held': 'from postures held', 'chained': 'chained'}


def _reach_rows(arm: Arm, cfg: FidelityConfig, bat: _Battery, run: BatteryRun, level: str,
                goal_set: str) -> list[Row]:
    rows = []
    groups = {
        'rest': [(run.rest, b) for b, lab in enumerate(bat.rest_labels)
                 if lab.goal_set == goal_set],
        'held': [(run.held, b) for b, lab in enumerate(bat.held_labels)
                 if lab.goal_set == goal_set and lab.group == 'held'],
        'chained': [(tr, c) for tr in run.chained for c, s in enumerate(bat.chain_sets)
                    if s == goal_set],
    }
    for start in STARTS:
        ms = [_metrics(tr, b) for tr, b in groups[start]]
        for metric in REACH_METRICS:
            values = [_reach_value(m, metric) for m in ms]
            rows.append(_row(f'reach.{start}.{metric}',
                             f'{_REACH_CLAIMS[metric]}, {_START_CLAIMS[start]}', goal_set,
                             level, cfg.targets[metric], values,
                             {'delays': run.delays.describe(arm.dt)}))
    return rows


def _vertical_pairs(bat: _Battery, goal_set: str) -> list[tuple[float, int, int]]:
    """(amplitude, up lane, down lane) of the set's vertical reaches."""
    up = {lab.amplitude: b for b, lab in enumerate(bat.held_labels)
          if lab.goal_set == goal_set and lab.kind == 'vertical' and lab.direction == 'up'}
    down = {lab.amplitude: b for b, lab in enumerate(bat.held_labels)
            if lab.goal_set == goal_set and lab.kind == 'vertical' and lab.direction == 'down'}
    return [(a, up[a], down[a]) for a in sorted(up)]


def _burst(arm: Arm, traj: Trajectory, b: int) -> float:
    """The antagonists' rise of activation while decelerating, over the largest activation.

    The largest activation is that of any muscle during the movement. The antagonists are
    the muscles whose torque turns the most-moving joint against its motion; their rise is
    taken from their activation at peak speed. NaN for a lane that did not move or diverged.
    """
    t, hand = _lane(traj, b)
    q, a = traj.q[:, b], traj.a[:, b]
    if not (np.all(np.isfinite(hand)) and np.all(np.isfinite(a))):
        return float('nan')
    m = reach_metrics(t, hand, traj.goal[b])
    if not m.movement_time > 0:
        return float('nan')
    joint = int(np.argmax(np.abs(q[-1] - q[0])))
    sense = np.sign(q[-1, joint] - q[0, joint]) or 1.0
    antagonist = arm.muscles.G[:, joint] * sense > 0     # torque -G^T F turns it back
    moving = (t >= m.onset) & (t <= m.offset)
    decel = (t >= m.peak_time) & (t <= m.offset)
    largest = float(a[moving].max()) if moving.any() else 0.0
    if largest <= 0.0 or not decel.any() or not antagonist.any():
        return float('nan')
    at_peak = a[int(np.argmax(t >= m.peak_time)), antagonist]
    rise = float((a[decel][:, antagonist] - at_peak).max())
    return max(rise, 0.0) / largest


def _other_rows(arm: Arm, cfg: FidelityConfig, bat: _Battery, run: BatteryRun,
                goal_set: str) -> list[Row]:
    tg = cfg.targets
    rows = []
    held = run.held
    pairs = _vertical_pairs(bat, goal_set)
    mu = {b: _metrics(held, b) for _, u, d in pairs for b in (u, d)}
    diff = [mu[d].peak_time_rel - mu[u].peak_time_rel for _, u, d in pairs]
    amps = [a for a, _, _ in pairs]
    rows.append(_row('asymmetry.peak_time',
                     'relative time to peak speed down - up, at equal amplitude', goal_set,
                     'default', tg['asymmetry'], diff,
                     {'amplitudes_m': amps, 'up': [mu[u].peak_time_rel for _, u, _ in pairs],
                      'down': [mu[d].peak_time_rel for _, _, d in pairs]}))
    rows.append(_row('asymmetry.upward_peak_time', 'relative time to peak speed, upward',
                     goal_set, 'default', tg['upward_peak_time'],
                     [mu[u].peak_time_rel for _, u, _ in pairs]))
    # Amplitude scaling.
    seqs = {'up': [mu[u].movement_time for _, u, _ in pairs],
            'down': [mu[d].movement_time for _, _, d in pairs]}
    fwd = [(lab.amplitude, b) for b, lab in enumerate(bat.held_labels)
           if lab.goal_set == goal_set and lab.kind == 'forward']
    seqs['forward'] = [_metrics(held, b).movement_time for _, b in sorted(fwd)]
    growth = [float(x) for s in seqs.values() for x in np.diff(s)]
    rows.append(_row('amplitude.growth', 'movement time grows with amplitude', goal_set,
                     'default', tg['mt_growth'], growth,
                     {'movement_time_s': seqs, 'vertical_amplitudes_m': amps,
                      'forward_amplitudes_m': sorted(a for a, _ in fwd)}))
    at30 = [(mu[u].movement_time, mu[d].movement_time) for a, u, d in pairs if a == 0.3]
    rows.append(_row('amplitude.mt_30cm', 'a 30 cm reach (up and down) takes 0.5-0.9 s',
                     goal_set, 'default', tg['mt_30cm'], list(at30[0]) if at30 else []))
    rows.append(_row('amplitude.up_down', '|MT up - MT down| at equal amplitude', goal_set,
                     'default', tg['mt_up_down'],
                     [abs(mu[u].movement_time - mu[d].movement_time) for _, u, d in pairs]))

    # The paper's thesis, judged on reaches: a path that does not end on the goal shows no
    # mechanism of a reach (a swinging arm is curved too), so it is unmeasurable and fails.
    def curvature(m: ReachMetrics) -> float:
        return m.curvature if tg['final_error'].holds(m.final_error) else float('nan')

    up_curv = [curvature(_metrics(run.rest, b)) for b, lab in enumerate(bat.rest_labels)
               if lab.goal_set == goal_set and lab.direction == 'up']
    up_curv += [curvature(_metrics(held, b)) for b, lab in enumerate(bat.held_labels)
                if lab.goal_set == goal_set and lab.group == 'held' and lab.direction == 'up']
    for tr in run.chained:
        for c, s in enumerate(bat.chain_sets):
            if s == goal_set and _direction(tr.hand[0, c], tr.goal[c]) == 'up':
                up_curv.append(curvature(_metrics(tr, c)))
    rows.append(_row('thesis.curvature', 'anti-gravity (upward) reaches are curved (a reach '
                     'that does not end on the goal fails)', goal_set,
                     'default', tg['curvature'], up_curv))
    for part, key in (('gravity', 'gravity_ablation'), ('passive', 'passive_ablation')):
        abl = run.ablated.get(part)
        changes, detail = [], {}
        for k, b in enumerate(bat.thesis):
            lab = bat.held_labels[b]
            if lab.goal_set != goal_set:
                continue
            mi, ma = _metrics(held, b), _metrics(abl, k)
            bi = bow(held.hand[:, b], held.hand[0, b], held.goal[b])
            ba = bow(abl.hand[:, k], abl.hand[0, k], abl.goal[k])
            changes.append(abs(curvature(ma) - curvature(mi)))
            detail[lab.direction] = {
                'curvature_intact': _finite(mi.curvature), 'curvature_ablated':
                _finite(ma.curvature), 'bow_intact': bi[0], 'bow_intact_m': _finite(bi[1]),
                'bow_ablated': ba[0], 'bow_ablated_m': _finite(ba[1]),
                'final_error_ablated_m': _finite(ma.final_error),
                'speed_peaks_intact': mi.speed_peaks, 'speed_peaks_ablated': ma.speed_peaks}
        mean = [float(np.mean(changes))] if changes else []
        rows.append(_row(f'thesis.{part}', f'with {part} ablated the curvature changes '
                         '(mean |change| over the up, down and forward reaches from the '
                         'same held posture)', goal_set, 'default', tg[key], mean, detail))
    # History independence.
    rms = []
    for b, lab in enumerate(bat.held_labels):
        if lab.goal_set == goal_set and lab.group == 'history':
            d = np.linalg.norm(held.hand[:, b] - run.rest.hand[:, lab.rest_lane], axis=-1)
            rms.append(float(np.sqrt(np.mean(d ** 2))))
    rows.append(_row('history.rms_path', 'a reach from rest = the same reach from the rest '
                     f'posture held {cfg.hold:g} s (RMS hand distance)', goal_set, 'default',
                     tg['history'], rms))
    # Held postures are equilibria.
    early = []
    for b, lab in enumerate(bat.held_labels):
        if lab.goal_set == goal_set:
            peak = tangential_speed(*_lane(held, b)).max()
            drift = tangential_speed(*_lane(run.still, b)).max()
            early.append(float(drift / peak) if np.isfinite(drift) and peak > 0
                         else float('nan'))
    rows.append(_row('equilibrium.early_speed', 'a held posture is an equilibrium: goal left '
                     f'at the hand, hand speed in the first {cfg.early_window * 1e3:g} ms '
                     'over the peak of the reach from it', goal_set, 'default',
                     tg['early_speed'], early))
    # Muscle pattern.
    bursts = [_burst(arm, held, b) for b, lab in enumerate(bat.held_labels)
              if lab.goal_set == goal_set and lab.group == 'held']
    rows.append(_row('muscle.antagonist_burst', 'an antagonist burst brakes the movement',
                     goal_set, 'default', tg['antagonist_burst'], bursts,
                     {'median': _finite(np.median(np.asarray(bursts)[np.isfinite(bursts)]))
                      if np.isfinite(bursts).any() else None}))
    return rows


def scorecard(arm: Arm, delays: LoopDelays | None = None, goal_set: str = 'fitted',
              solver: str = 'auto', config: FidelityConfig | None = None,
              levels: tuple[str, ...] = DELAY_LEVELS) -> Scorecard:
    """Run the battery on ``arm`` and judge every claim.

    Args:
        arm: the model.
        delays: the default loop delays of the reach rows' 'default' level and of every
            other row (None: the arm's, config/network.yaml).
        goal_set: 'fitted', 'held-out' or 'all'.
        solver: one of model.reference.SOLVERS.
        config: the fidelity configuration (None: config/fidelity.yaml).
        levels: the delay levels of the reach rows (:data:`DELAY_LEVELS`); a fit that
            needs only the default delays passes ('default',) and runs one battery.
    """
    cfg = load_fidelity() if config is None else config
    if goal_set == 'all':
        sets = GOAL_SETS
    elif goal_set in GOAL_SETS:
        sets = (goal_set,)
    else:
        raise ModelError(f'unknown goal set {goal_set!r}; accepted: '
                         f'{", ".join(GOAL_SETS)}, all')
    unknown = [lv for lv in levels if lv not in DELAY_LEVELS]
    if unknown or 'default' not in levels:
        raise ModelError(f'delay levels must include default and be among '
                         f'{", ".join(DELAY_LEVELS)}, got {", ".join(levels)}')
    default = arm.delays if delays is None else delays
    every = {'zero': LoopDelays(), 'default': default,
             'scaled': default.scaled(cfg.delay_factor)}
    levels = {lv: every[lv] for lv in DELAY_LEVELS if lv in levels}
    bat = _battery(arm, cfg, sets)
    runs: dict[LoopDelays, BatteryRun] = {}
    for level in sorted(levels, key=lambda lv: lv != 'default'):
        d = levels[level]
        if d not in runs:
            runs[d] = run_battery(arm, bat, cfg, d, solver, ablations=level == 'default')
    rows = []
    for name in sets:
        for level in levels:
            rows += _reach_rows(arm, cfg, bat, runs[levels[level]], level, name)
        rows += _other_rows(arm, cfg, bat, runs[default], name)
    delay_table = {}
    for level, d in levels.items():
        aff, internal, eff = d.seconds(arm.dt)
        delay_table[level] = {'afferent': aff, 'internal': internal, 'efferent': eff,
                              'loop': d.total * arm.dt}
    return Scorecard(tuple(rows), sets, delay_table, solver, cfg.path,
                     {level: runs[d] for level, d in levels.items()}, bat)
