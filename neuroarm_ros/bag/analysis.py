# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Offline analysis of a recorded run: arrays from the bag, reaches, their metrics.

The time base is the header stamp (simulation time) of each message. A run is
split into reaches where the goal changes; each reach runs from the moment its
goal was set to the next goal (or the end of the data). The metrics come from
:mod:`neuroarm_ros.model.metrics`, the one implementation ``neuroarm reference``
uses too, on the hand samples of the reach with time measured from the goal.

Only rosbags, numpy, the pure-numpy metrics and the rclpy-free topic table
(:mod:`neuroarm_ros.interface`) are imported (no rclpy).
"""

from __future__ import annotations

from collections.abc import Callable
import math
from pathlib import Path
import struct
from typing import NamedTuple

import numpy as np

from neuroarm_ros.bag import decode
from neuroarm_ros.bag.errors import BagContentError, BagFormatError
from neuroarm_ros.bag.reader import open_bag, read_messages, read_raw, TopicMessages
from neuroarm_ros.interface import ANALYSIS_OPTIONAL, ANALYSIS_REQUIRED, TOPICS
from neuroarm_ros.model.metrics import minimum_jerk_path, reach_metrics, tangential_speed

__all__ = [
    'EPOCH_STARTS_KEY',
    'EXPECTED_TOPICS',
    'OPTIONAL_TOPICS',
    'Reach',
    'RunData',
    'accepted_goals',
    'analyze_run',
    'format_table',
    'load_run',
    'reach_arrays',
    'run_from_samples',
    'split_reaches',
]

#: Topics the analysis needs (relative names) and their types.
EXPECTED_TOPICS = {t.name: t.type for t in TOPICS if t.analysis == ANALYSIS_REQUIRED}

#: Topics it uses when present.
OPTIONAL_TOPICS = {t.name: t.type for t in TOPICS if t.analysis == ANALYSIS_OPTIONAL}

JOINTS = ('shoulder', 'elbow', 'wrist')

#: The metadata custom_data key under which the recorder marks the resets (bag ns of each
#: epoch's first hand message after the first, comma-separated; nodes/bag_recorder.py).
EPOCH_STARTS_KEY = 'epoch_starts_ns'


class RunData(NamedTuple):
    """The arrays of one recorded run (times in s of simulation time, SI units).

    Attributes:
        namespace: The arm's namespace in the bag ('' for none).
        goal_t: Goal stamps (m,); goal_bag_ns their bag times; goals (m, 2) [x, z] m.
        hand_t: Hand stamps (n,); hand_bag_ns their bag times; hand (n, 2) m.
        joint_t: Joint-state stamps (k,); q (k, 3) rad; qd (k, 3) rad/s; torque (k, 3) N m.
        joint_names: The joint order of q.
        muscle_t: Muscle-state stamps (j,); a (j, 8) activation; force (j, 8) N.
        muscle_names: The muscle order of a.
        stick_t: Marker stamps (s,); sticks (s, 4, 2) m: shoulder, elbow, wrist, hand.
        hand_epoch, joint_epoch, muscle_epoch, stick_epoch, goal_epoch: The epoch of each
            sample (the part of the run between two resets of the plant, from 0).
        epoch_bag_ns: Bag time (ns) each epoch began (the first minimal for epoch 0).
    """

    namespace: str
    goal_t: np.ndarray
    goal_bag_ns: np.ndarray
    goals: np.ndarray
    hand_t: np.ndarray
    hand_bag_ns: np.ndarray
    hand: np.ndarray
    joint_t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    torque: np.ndarray
    joint_names: tuple
    muscle_t: np.ndarray
    a: np.ndarray
    force: np.ndarray
    muscle_names: tuple
    stick_t: np.ndarray
    sticks: np.ndarray
    hand_epoch: np.ndarray | None = None
    joint_epoch: np.ndarray | None = None
    muscle_epoch: np.ndarray | None = None
    stick_epoch: np.ndarray | None = None
    goal_epoch: np.ndarray | None = None
    epoch_bag_ns: np.ndarray | None = None


class Reach(NamedTuple):
    """One reach: from the moment its goal was set to the next goal or reset (s, sim time).

    ``index`` counts from 0 across the run (shown from 1); ``epoch`` is the part of the run
    between resets it belongs to (from 0); ``last_of_epoch``: no goal followed it before
    the reset or the end.
    """

    index: int
    t_start: float
    t_end: float
    goal: np.ndarray
    epoch: int = 0
    last_of_epoch: bool = True


def _stamp(msg) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def find_namespace(topics: dict[str, str], namespace: str | None) -> str:
    """The arm namespace: given, or the only one holding a ``joint_states`` topic.

    Args:
        topics: topic -> type of the bag.
        namespace: As given by the user, or None to detect.

    Returns:
        The namespace without trailing slash ('' for the root).

    Raises:
        BagContentError: None or several candidates.
    """
    if namespace is not None:
        ns = '/' + namespace.strip('/') if namespace.strip('/') else ''
        return ns
    cands = sorted({t[:-len('/hand')] for t in topics if t.endswith('/hand')}
                   | {t[:-len('/joint_states')] for t in topics if t.endswith('/joint_states')})
    if not cands:
        return ''
    if len(cands) > 1:
        raise BagContentError(f'bag holds several arms ({", ".join(c or "/" for c in cands)}); '
                              'choose one with --namespace')
    return cands[0]


def _sticks(entry: TopicMessages | None) -> tuple[np.ndarray, np.ndarray]:
    """Stick figures from the marker topic: the ns 'arm' line strip of 4 points."""
    if entry is None:
        return np.zeros(0), np.zeros((0, 4, 2))
    ts, frames = [], []
    for msg in entry.messages:
        for marker in msg.markers:
            if marker.ns == 'arm' and marker.type == 4 and len(marker.points) >= 4:
                ts.append(_stamp(marker))
                frames.append([[p.x, p.z] for p in marker.points[:4]])
                break
    return np.array(ts, dtype=float), np.array(frames, dtype=float).reshape(len(ts), 4, 2)


def epochs_in_order(t: np.ndarray) -> np.ndarray:
    """The epoch of each sample of a plant topic in bag order: +1 where the stamp goes back.

    A reset of the plant puts simulation time back to 0, so its stamps restart; a stamp
    equal to the previous one (a tick published again) stays in the epoch.
    """
    t = np.asarray(t, dtype=float)
    epoch = np.zeros(len(t), dtype=int)
    if len(t) > 1:
        epoch[1:] = np.cumsum(t[1:] < t[:-1])
    return epoch


def epoch_starts(bag_ns: np.ndarray, epoch: np.ndarray) -> np.ndarray:
    """Bag time (ns) of the first sample of each epoch (epoch 0 from the beginning)."""
    bag_ns = np.asarray(bag_ns, dtype=np.int64)
    if not len(bag_ns):
        return np.zeros(1, dtype=np.int64)
    first = np.flatnonzero(np.r_[True, epoch[1:] != epoch[:-1]])
    starts = bag_ns[first].copy()
    starts[0] = np.iinfo(np.int64).min
    return starts


def epoch_of_bag_time(starts: np.ndarray, bag_ns) -> np.ndarray:
    """The epoch in force at each bag time, given :func:`epoch_starts`."""
    return np.searchsorted(starts, np.asarray(bag_ns, dtype=np.int64), side='right') - 1


def _order(t: np.ndarray, epoch: np.ndarray, *arrays):
    """Sort by (epoch, stamp); of samples with the same stamp (published again) keep the last."""
    idx = np.lexsort((t, epoch))
    t, epoch = t[idx], epoch[idx]
    keep = np.ones(len(t), dtype=bool)
    if len(t) > 1:
        keep[:-1] = (t[1:] != t[:-1]) | (epoch[1:] != epoch[:-1])
    return (t[keep], epoch[keep]) + tuple(a[idx][keep] for a in arrays)


def _signal_epochs(t, bag_ns, starts):
    """Epoch of each sample of a plant topic: by its own stamp drops, or by bag time.

    The plant's topics restart their stamps together, so a topic with as many drops as
    there are resets is split at its drops (a sample of another topic may be received
    first); one that disagrees (a message lost across a reset) by the bag time of each
    sample.
    """
    own = epochs_in_order(t)
    if len(own) and int(own[-1]) == len(starts) - 1:
        return own
    return epoch_of_bag_time(starts, bag_ns)


def _custom_data(path) -> dict:
    """The ``custom_data`` of a bag directory's metadata.yaml (empty if none or unreadable)."""
    import yaml
    try:
        doc = yaml.safe_load((Path(path) / 'metadata.yaml').read_text())
        custom = doc['rosbag2_bagfile_information'].get('custom_data')
    except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError):
        return {}
    return custom if isinstance(custom, dict) else {}


def _marked_starts(custom: dict) -> np.ndarray | None:
    """The epochs' start times the recorder marked in the bag (None: not marked)."""
    text = (custom or {}).get(EPOCH_STARTS_KEY)
    if not text:
        return None
    try:
        marks = sorted(int(v) for v in str(text).split(','))
    except ValueError:
        return None
    return np.array([np.iinfo(np.int64).min, *marks], dtype=np.int64)


def load_run(path: str | Path, namespace: str | None = None, *,
             sticks: bool = True) -> RunData:
    """Read the arrays of a recorded run from a bag.

    Only the topics the analysis uses are read, the signals decoded at once
    (:mod:`neuroarm_ros.bag.decode`). The run is split into epochs where the plant was
    reset (its stamps restart); each epoch's samples are sorted by stamp.

    Args:
        path: The bag.
        namespace: The arm's namespace; default: detected.
        sticks: Read the stick figures (``arm_markers``, for ``--plot``) too.

    Returns:
        The run's arrays, sorted by epoch and stamp.

    Raises:
        BagError: Unreadable bag (see :func:`neuroarm_ros.bag.reader.open_bag`).
        BagContentError: Expected topics missing or of another type.
    """
    with open_bag(path) as reader:           # opened once: opening parses all its QoS
        types = {c.topic: c.msgtype for c in reader.connections}
        marked = _marked_starts(_custom_data(path))
        ns = find_namespace(types, namespace)
        names = {rel: f'{ns}/{rel}' for rel in (*EXPECTED_TOPICS, *OPTIONAL_TOPICS)}
        missing = [names[r] for r in EXPECTED_TOPICS if names[r] not in types]
        if missing:
            raise BagContentError(f'bag {path} lacks the topics {", ".join(missing)} '
                                  f'(has: {", ".join(sorted(types)) or "none"})')
        for rel, want in {**EXPECTED_TOPICS, **OPTIONAL_TOPICS}.items():
            got = types.get(names[rel])
            if got is not None and got != want:
                raise BagContentError(f'topic {names[rel]} has type {got}, expected {want}')
        raw_topics = [names[r] for r in ('goal', 'hand', 'joint_states', 'muscle_states')]
        raw = read_raw(path, raw_topics, reader)
    empty = [names[r] for r in ('hand', 'joint_states', 'muscle_states')
             if not raw[names[r]].data]
    if empty:
        raise BagContentError(f'bag {path} holds no messages on {", ".join(empty)}')
    try:
        return _run_from_raw(path, ns, names, raw, sticks and names['arm_markers'] in types,
                             marked)
    except (ValueError, KeyError, IndexError, struct.error) as exc:
        raise BagFormatError(f'bag {path} holds undecodable data: {exc}') from None


def _run_from_raw(path, ns: str, names: dict, raw: dict, sticks: bool,
                  marked: np.ndarray | None = None) -> RunData:
    hand = raw[names['hand']]
    hand_t, hand_xy = decode.points(hand.data)
    hand_bag = np.array(hand.bag_ns, dtype=np.int64)
    if marked is not None:              # the recorder's marks: where it saw each reset
        hand_epoch = _signal_epochs(hand_t, hand_bag, marked)
        starts = marked
    else:
        hand_epoch = epochs_in_order(hand_t)
        starts = epoch_starts(hand_bag, hand_epoch)
    hand_t, hand_epoch, hand_xy, hand_bag = _order(hand_t, hand_epoch, hand_xy, hand_bag)

    goal = raw[names['goal']]
    goal_t, goals = decode.points(goal.data)
    goal_bag = np.array(goal.bag_ns, dtype=np.int64)
    order = np.argsort(goal_bag, kind='stable')     # goals in the order they were set
    goal_t, goals, goal_bag = goal_t[order], goals[order], goal_bag[order]

    js = raw[names['joint_states']]
    joint_t, joint_names, (q, qd, torque) = decode.joint_states(
        js.data, ('position', 'velocity', 'effort'), JOINTS)
    joint_epoch = _signal_epochs(joint_t, js.bag_ns, starts)
    joint_t, joint_epoch, q, qd, torque = _order(joint_t, joint_epoch, q, qd, torque)
    ms = raw[names['muscle_states']]
    muscle_t, muscle_names, (act, force) = decode.joint_states(ms.data, ('position', 'effort'))
    muscle_epoch = _signal_epochs(muscle_t, ms.bag_ns, starts)
    muscle_t, muscle_epoch, act, force = _order(muscle_t, muscle_epoch, act, force)
    stick_t, stick_xy = np.zeros(0), np.zeros((0, 4, 2))
    stick_epoch = np.zeros(0, dtype=int)
    if sticks:
        entry = read_messages(path, [names['arm_markers']]).get(names['arm_markers'])
        stick_t, stick_xy = _sticks(entry)
        stick_bag = _marker_bag_ns(entry)
        stick_epoch = _signal_epochs(stick_t, stick_bag, starts)
        stick_t, stick_epoch, stick_xy = _order(stick_t, stick_epoch, stick_xy)
    return RunData(ns, goal_t, goal_bag, goals, hand_t, hand_bag, hand_xy, joint_t, q, qd,
                   torque, joint_names, muscle_t, act, force, muscle_names, stick_t, stick_xy,
                   hand_epoch, joint_epoch, muscle_epoch, stick_epoch,
                   epoch_of_bag_time(starts, goal_bag), starts)


def run_from_samples(hand_t, hand_bag_ns, hand, goal_t, goal_bag_ns, goals,
                     namespace: str = '') -> RunData:
    """A :class:`RunData` of hand and goal samples alone (no joints, muscles or sticks).

    What ``neuroarm run`` took with its own subscription when it recorded no bag; the
    epochs and the order are made as :func:`load_run` makes them (``*_bag_ns``: the
    arrival times, in the order the samples came).
    """
    hand_t = np.asarray(hand_t, dtype=float)
    hand_bag = np.asarray(hand_bag_ns, dtype=np.int64)
    hand_xy = np.asarray(hand, dtype=float).reshape(-1, 2)
    hand_epoch = epochs_in_order(hand_t)
    starts = epoch_starts(hand_bag, hand_epoch)
    hand_t, hand_epoch, hand_xy, hand_bag = _order(hand_t, hand_epoch, hand_xy, hand_bag)
    goal_t = np.asarray(goal_t, dtype=float)
    goal_bag = np.asarray(goal_bag_ns, dtype=np.int64)
    goals = np.asarray(goals, dtype=float).reshape(-1, 2)
    order = np.argsort(goal_bag, kind='stable')
    goal_t, goals, goal_bag = goal_t[order], goals[order], goal_bag[order]
    none = np.zeros(0)
    no_int = np.zeros(0, dtype=int)
    return RunData(namespace, goal_t, goal_bag, goals, hand_t, hand_bag, hand_xy, none,
                   np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)), JOINTS, none,
                   np.zeros((0, 0)), np.zeros((0, 0)), (), none, np.zeros((0, 4, 2)),
                   hand_epoch, no_int, no_int, no_int, epoch_of_bag_time(starts, goal_bag),
                   starts)


def _marker_bag_ns(entry: TopicMessages) -> np.ndarray:
    """Bag times of the marker messages that hold a stick figure (as :func:`_sticks`)."""
    out = []
    for bag_ns, msg in zip(entry.bag_ns, entry.messages):
        if any(m.ns == 'arm' and m.type == 4 and len(m.points) >= 4 for m in msg.markers):
            out.append(bag_ns)
    return np.array(out, dtype=np.int64)


def accepted_goals(run: RunData, accepts: Callable[[np.ndarray], bool]) -> RunData:
    """The run without the goals the posture network refused.

    The posture network refuses a goal outside the arm's workspace (:meth:`Arm.check_goal
    <neuroarm_ros.model.arm.Arm.check_goal>`) and keeps the goal in force: such a goal,
    published and recorded all the same (a click outside the workspace, ``inspect goal``),
    starts no reach. ``accepts``: the arm's test, :meth:`Arm.reachable
    <neuroarm_ros.model.arm.Arm.reachable>`.
    """
    if not len(run.goals):
        return run
    keep = np.array([bool(accepts(g)) for g in run.goals], dtype=bool)
    if keep.all():
        return run
    return run._replace(goal_t=run.goal_t[keep], goal_bag_ns=run.goal_bag_ns[keep],
                        goals=run.goals[keep], goal_epoch=run.goal_epoch[keep])


def split_reaches(run: RunData) -> list[Reach]:
    """Split a run at goal changes and at resets (epochs).

    A reach starts at the stamp of the goal message that set its goal. A stamp outside
    its epoch's hand time span (zero, wall-clock time from another tool, a stamp of the
    epoch before) is replaced by the stamp of the first hand sample recorded after the
    goal. Repeated identical goals do not start a new reach. After a reset the goal in
    force goes on: the new epoch's first reach is to it, from the epoch's start.

    Args:
        run: From :func:`load_run`.

    Returns:
        The reaches in order, numbered from 0 across epochs (empty if no goal was set).
    """
    if not len(run.hand_t):
        return []
    reaches: list[Reach] = []
    in_force = None
    for epoch in range(int(run.hand_epoch[-1]) + 1):
        sel = run.hand_epoch == epoch
        if not sel.any():
            continue
        t_ep, bag_ep = run.hand_t[sel], run.hand_bag_ns[sel]
        t_first, t_last = float(t_ep[0]), float(t_ep[-1])
        starts: list[tuple[float, np.ndarray]] = []
        if in_force is not None:
            starts.append((t_first, in_force))
        for t, bag_ns, goal in zip(run.goal_t[run.goal_epoch == epoch],
                                   run.goal_bag_ns[run.goal_epoch == epoch],
                                   run.goals[run.goal_epoch == epoch]):
            if starts and np.array_equal(goal, starts[-1][1]):
                continue
            if not np.all(np.isfinite(goal)):
                continue
            if not (t_first - 1.0 <= t <= t_last):
                after = np.searchsorted(bag_ep, bag_ns)
                t = float(t_ep[min(after, len(t_ep) - 1)])
            t = max(float(t), t_first)
            if starts and t <= starts[-1][0]:
                starts[-1] = (t, goal)      # replaced before it took effect
            else:
                starts.append((t, goal))
        for i, (t0, goal) in enumerate(starts):
            t1 = starts[i + 1][0] if i + 1 < len(starts) else t_last
            reaches.append(Reach(len(reaches), t0, t1, goal, epoch, i + 1 == len(starts)))
        if starts:
            in_force = starts[-1][1]
    return reaches


def _window(t: np.ndarray, epoch: np.ndarray, reach: Reach, last: bool) -> np.ndarray:
    """Samples of a reach: its epoch's, t0 <= t < t1 (an epoch's last reach includes t1)."""
    last = last or reach.last_of_epoch
    upper = (t <= reach.t_end + 1e-9) if last else (t < reach.t_end - 1e-9)
    return (epoch == reach.epoch) & (t >= reach.t_start - 1e-9) & upper


def reach_arrays(run: RunData, reach: Reach, last: bool) -> dict:
    """The samples of one reach, time measured from the goal (s).

    Args:
        run: The run.
        reach: One of :func:`split_reaches`.
        last: True for the run's last reach (its end sample is included).

    Returns:
        Mapping: t, hand, joint_t, q, muscle_t, a, stick_t, sticks.
    """
    h = _window(run.hand_t, run.hand_epoch, reach, last)
    j = _window(run.joint_t, run.joint_epoch, reach, last)
    m = _window(run.muscle_t, run.muscle_epoch, reach, last)
    s = _window(run.stick_t, run.stick_epoch, reach, last)
    return {
        't': run.hand_t[h] - reach.t_start, 'hand': run.hand[h],
        'joint_t': run.joint_t[j] - reach.t_start, 'q': run.q[j],
        'muscle_t': run.muscle_t[m] - reach.t_start, 'a': run.a[m],
        'stick_t': run.stick_t[s] - reach.t_start, 'sticks': run.sticks[s],
    }


def _clean(x):
    if isinstance(x, (float, np.floating)):
        return None if not math.isfinite(float(x)) else float(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.ndarray):
        return [_clean(v) for v in x.tolist()]
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    return x


def analyze_run(run: RunData) -> dict:
    """Metrics of every reach of a run.

    Args:
        run: From :func:`load_run`.

    Returns:
        A JSON-ready mapping with ``namespace``, ``duration`` (s), ``reaches`` (one
        mapping a reach: index (from 0; shown from 1), epoch (from 0: the part of the run
        between two resets of the plant), t_start, t_end, samples, start, goal, final_error,
        movement_time, peak_speed, peak_time, peak_time_rel, curvature,
        min_jerk_deviation, onset, offset, speed_peaks, path_length, chord,
        min_jerk (start, goal, t0, t1: the minimum-jerk reference path),
        joint_ranges {joint: [min, max]} rad, activation_peaks {muscle: {value, time}})
        ``skipped`` (reaches with fewer than 3 hand samples) and ``epochs`` (how many);
        ``duration`` is the simulation time of all epochs. Times of a reach are measured
        from its goal; NaN becomes null.
    """
    reaches = split_reaches(run)
    out, skipped = [], []
    for reach in reaches:
        arr = reach_arrays(run, reach, reach.index == len(reaches) - 1)
        if len(arr['t']) < 3:
            skipped.append({'index': reach.index, 'epoch': reach.epoch, 'goal': reach.goal,
                            't_start': reach.t_start, 'samples': len(arr['t'])})
            continue
        m = reach_metrics(arr['t'], arr['hand'], reach.goal)
        rec = {'index': reach.index, 'epoch': reach.epoch, 't_start': reach.t_start,
               't_end': reach.t_end, 'samples': len(arr['t']), 'start': arr['hand'][0],
               'goal': reach.goal}
        rec.update(m._asdict())
        rec['min_jerk'] = {'start': arr['hand'][0], 'goal': reach.goal,
                           't0': m.onset, 't1': m.offset}
        q = arr['q']
        rec['joint_ranges'] = {name: ([float(np.nanmin(q[:, i])), float(np.nanmax(q[:, i]))]
                                      if len(q) else [None, None])
                               for i, name in enumerate(run.joint_names)}
        a = arr['a']
        peaks = {}
        for i, name in enumerate(run.muscle_names):
            if len(a) and np.any(np.isfinite(a[:, i])):
                k = int(np.nanargmax(a[:, i]))
                peaks[name] = {'value': float(a[k, i]), 'time': float(arr['muscle_t'][k])}
            else:
                peaks[name] = {'value': None, 'time': None}
        rec['activation_peaks'] = peaks
        out.append(rec)
    span = 0.0
    for epoch in np.unique(run.hand_epoch):
        t = run.hand_t[run.hand_epoch == epoch]
        span += float(t[-1] - t[0])
    return _clean({'namespace': run.namespace or '/', 'duration': span,
                   'epochs': int(run.hand_epoch[-1]) + 1 if len(run.hand_t) else 0,
                   'joint_names': list(run.joint_names),
                   'muscle_names': list(run.muscle_names),
                   'reaches': out, 'skipped': skipped})


def min_jerk_for(arr: dict, rec: dict) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk positions and speed of a reach at its hand sample times."""
    mj = rec['min_jerk']
    if mj['t0'] is None or mj['t1'] is None:
        path = np.repeat(np.asarray(mj['start'], dtype=float)[None], len(arr['t']), axis=0)
    else:
        path = minimum_jerk_path(arr['t'], np.asarray(mj['start']), np.asarray(mj['goal']),
                                 mj['t0'], mj['t1'])
    return path, tangential_speed(arr['t'], path)


#: What the columns of :func:`format_table` mean (docs/MODEL.md "Metrics").
TABLE_LEGEND = ('err: hand to goal at the end; MT: movement time (speed above 5 % of its '
                'peak); vpk: peak speed;\ntpk/MT: time to peak speed over MT; curv: largest '
                'distance from the straight start-goal line over\nits length; MJdev: largest '
                'distance from the minimum-jerk hand; peaks: speed peaks (1: one bell)')


def format_table(result: dict) -> str:
    """A text table of :func:`analyze_run`'s reaches (mm, ms, deg) for the terminal."""
    def f(v, scale=1.0, fmt='{:.1f}'):
        return '-' if v is None else fmt.format(v * scale)

    head = (f'{"#":>2} {"goal x,z [m]":>14} {"start x,z [m]":>14} {"err[mm]":>8} '
            f'{"MT[s]":>6} {"vpk[m/s]":>8} {"tpk/MT":>6} {"curv":>6} {"MJdev[mm]":>9} '
            f'{"peaks":>5}')
    n = len(result['reaches'])
    epochs = result.get('epochs', 1)
    resets = (f' in {epochs} epochs (the plant was reset {epochs - 1} '
              f'time{"" if epochs == 2 else "s"})' if epochs > 1 else '')
    lines = [f'run {result["namespace"]}: {n} reach{"" if n == 1 else "es"} over '
             f'{result["duration"]:.3f} s of simulation time{resets}', head, '-' * len(head)]
    epoch = 0
    for r in result['reaches']:
        if epochs > 1 and (r['epoch'] != epoch or r is result['reaches'][0]):
            epoch = r['epoch']
            lines.append(f'-- epoch {epoch + 1}' + (' (after a reset)' if epoch else ''))
        g, s = r['goal'], r['start']
        lines.append(
            f'{r["index"] + 1:>2} {g[0]:>6.3f},{g[1]:>7.3f} {s[0]:>6.3f},{s[1]:>7.3f} '
            f'{f(r["final_error"], 1e3):>8} {f(r["movement_time"], 1, "{:.3f}"):>6} '
            f'{f(r["peak_speed"], 1, "{:.3f}"):>8} {f(r["peak_time_rel"], 1, "{:.2f}"):>6} '
            f'{f(r["curvature"], 1, "{:.3f}"):>6} {f(r["min_jerk_deviation"], 1e3):>9} '
            f'{r["speed_peaks"]:>5}')
    for r in result['reaches']:
        rng = ', '.join(f'{n} {math.degrees(lo):.0f}..{math.degrees(hi):.0f}'
                        for n, (lo, hi) in r['joint_ranges'].items() if lo is not None)
        top = sorted(((v['value'], n) for n, v in r['activation_peaks'].items()
                      if v['value'] is not None), reverse=True)[:3]
        act = ', '.join(f'{n} {v:.2f}' for v, n in top)
        lines.append(f'{r["index"] + 1:>2} joint ranges [deg]: {rng}; peak activations: {act}')
    for s in result['skipped']:
        lines.append(f'{s["index"] + 1:>2} skipped: only {s["samples"]} hand samples')
    lines.append(TABLE_LEGEND)
    return '\n'.join(lines)
