# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Loading and validation of ``config/body.yaml`` and ``config/network.yaml``.

Every number in those files is a mapping ``{value, unit, source}``; this module
checks the keys, shapes and ranges and returns frozen records of plain floats
and arrays. Each error is one :class:`ConfigError` line naming the key.

A variant (``config/variants/*.yaml``) is an overlay: a file whose top-level ``base`` names
the file it is laid over (relative to the overlay's directory), holding only what it
changes, in the base's layout. The merge rule (:func:`load_layered`): an entry the overlay
names (a ``{value, unit, source}`` mapping) replaces the base's whole; any other mapping
is merged key by key; a key the base does not have is refused. A base may itself be an
overlay.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.errors import ConfigError, ModelError

__all__ = [
    'BodyConfig', 'FEEDBACKS', 'JointConfig', 'MuscleConfig', 'NetworkConfig', 'Reader',
    'Scenario', 'SegmentConfig', 'config_dir', 'load_body', 'load_layered', 'load_network',
    'load_scenarios', 'load_yaml', 'safe_load',
]

JOINTS = ('shoulder', 'elbow', 'wrist')
SEGMENTS = ('upper_arm', 'forearm', 'hand')
PACKAGE = 'neuroarm_ros'


def config_dir() -> Path:
    """Return the directory holding the shipped configuration files.

    Looks in ``$NEUROARM_CONFIG_DIR``, then the source tree beside the package
    (editable installs and checkouts), then ``share/neuroarm_ros/config`` of an
    ament (colcon) install.
    """
    env = os.environ.get('NEUROARM_CONFIG_DIR')
    if env:
        return Path(env)
    here = Path(__file__).resolve().parents[2] / 'config'
    if (here / 'body.yaml').is_file():
        return here
    try:
        from ament_index_python.packages import get_package_share_directory
        share = Path(get_package_share_directory(PACKAGE)) / 'config'
        if (share / 'body.yaml').is_file():
            return share
    except Exception:  # noqa: BLE001 - ament index absent or package not registered
        pass
    import sys
    share = Path(sys.prefix) / 'share' / PACKAGE / 'config'
    if (share / 'body.yaml').is_file():
        return share
    raise ConfigError(f'cannot find the configuration directory of {PACKAGE} '
                      '(set NEUROARM_CONFIG_DIR)')


#: The YAML loader: libyaml's (a tenth of the pure-Python loader's time: each node process
#: reads the body, network and node configs at its start) where PyYAML was built with it.
_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)


def safe_load(text):
    """Parse YAML as ``yaml.safe_load`` does, by libyaml where it is available.

    Raises:
        yaml.YAMLError: not valid YAML (``problem_mark`` says where, as the pure loader's).
    """
    return yaml.load(text, Loader=_LOADER)  # noqa: S506 - a safe loader


#: The mappings :func:`load_yaml` parsed, by the text of their file: a process reads each
#: config file every time but parses a text once, and the node processes forked from one
#: that loaded the arm (``neuroarm run``'s zygote) parse nothing (libyaml's constructor is
#: Python: 30-40 ms for body.yaml and network.yaml, in each of six processes).
_PARSED: dict[str, dict] = {}


def load_yaml(path: str | os.PathLike) -> dict:
    """Read a YAML mapping (a new copy each call); one-line :class:`ConfigError` on any failure."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f'{path}: cannot read: {exc.strerror}') from None
    data = _PARSED.get(text)
    if data is None:
        try:
            data = safe_load(text)
        except yaml.YAMLError as exc:
            mark = getattr(exc, 'problem_mark', None)
            where = f' at line {mark.line + 1}' if mark is not None else ''
            raise ConfigError(f'{path}: not valid YAML{where}') from None
        if not isinstance(data, dict):
            raise ConfigError(f'{path}: expected a mapping at the top level')
        _PARSED[text] = data
    return copy.deepcopy(data)


def _is_entry(node: Any) -> bool:
    return isinstance(node, dict) and 'value' in node


def _overlay(base: Any, over: Any, path: Path, name: str) -> Any:
    """``over`` laid over ``base`` (the merge rule of :func:`load_layered`)."""
    if _is_entry(base) or not isinstance(base, dict):
        if not _is_entry(over):
            raise ConfigError(f'{path}: {name} must be {{value, unit, source}} as in its base')
        return over
    if not isinstance(over, dict) or _is_entry(over):
        raise ConfigError(f'{path}: {name} must be a mapping as in its base')
    merged = dict(base)
    for key, value in over.items():
        full = f'{name}.{key}' if name else str(key)
        if key not in base:
            raise ConfigError(f'{path}: unknown key {full} (its base has no such key)')
        merged[key] = _overlay(base[key], value, path, full)
    return merged


def load_layered(path: str | os.PathLike, _seen: tuple[Path, ...] = ()) -> dict:
    """Read a config file; an overlay (top-level ``base``) laid over its base.

    Merge rule: an entry ``{value, unit, source}`` of the overlay replaces the base's entry
    whole; other mappings merge key by key; a key absent from the base is refused (one
    :class:`ConfigError` line naming the overlay and the key). ``base`` is a path relative
    to the overlay's directory; chains of overlays are followed, loops refused.
    """
    path = Path(path)
    data = load_yaml(path)
    if 'base' not in data:
        return data
    base = data.pop('base')
    if not isinstance(base, str) or not base.strip():
        raise ConfigError(f'{path}: base must name the file the overlay is laid over')
    base_path = (path.parent / base).resolve()
    if base_path in _seen or base_path == path.resolve():
        raise ConfigError(f'{path}: the chain of bases loops at {base}')
    under = load_layered(base_path, _seen + (path.resolve(),))
    return _overlay(under, data, path, '')


class Reader:
    """Walks a parsed YAML mapping, checking keys and values as it goes.

    Every check raises a one-line :class:`ConfigError` naming ``path`` and the key.
    """

    def __init__(self, path: Path, data: dict):
        self.path = path
        self.data = data

    def section(self, key: str, wanted: tuple[str, ...], where: dict | None = None,
                prefix: str = '') -> dict:
        """The mapping at ``key`` of ``where`` (default the top), holding exactly ``wanted``."""
        where = self.data if where is None else where
        name = f'{prefix}{key}'
        if key not in where:
            raise ConfigError(f'{self.path}: missing key {name!r}')
        sec = where[key]
        if not isinstance(sec, dict):
            raise ConfigError(f'{self.path}: {name!r} must be a mapping')
        self.keys(sec, wanted, name)
        return sec

    def keys(self, mapping: dict, wanted: tuple[str, ...], name: str) -> None:
        """Check that ``mapping`` (called ``name``) holds exactly the keys ``wanted``."""
        unknown = [k for k in mapping if k not in wanted]
        if unknown:
            raise ConfigError(f'{self.path}: unknown key {name}.{unknown[0]!s} '
                              f'(accepted: {", ".join(wanted)})')
        missing = [k for k in wanted if k not in mapping]
        if missing:
            raise ConfigError(f'{self.path}: missing key {name}.{missing[0]}')

    def entry(self, mapping: dict, key: str, name: str) -> Any:
        """The value of the ``{value, unit, source}`` entry at ``key``."""
        item = mapping[key]
        full = f'{name}.{key}'
        if not isinstance(item, dict) or 'value' not in item:
            raise ConfigError(f'{self.path}: {full} must be {{value, unit, source}}')
        extra = [k for k in item if k not in ('value', 'unit', 'source')]
        if extra:
            raise ConfigError(f'{self.path}: unknown key {full}.{extra[0]} '
                              '(accepted: value, unit, source)')
        for k in ('unit', 'source'):
            if not isinstance(item.get(k), str) or not item[k].strip():
                raise ConfigError(f'{self.path}: {full} needs a non-empty {k!r}')
        return item['value']

    def number(self, mapping: dict, key: str, name: str, *, positive: bool = False,
               nonnegative: bool = False, low: float | None = None,
               high: float | None = None) -> float:
        """The entry at ``key`` as a finite float, within the bounds given."""
        value = self.entry(mapping, key, name)
        full = f'{name}.{key}'
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f'{self.path}: {full} must be a number, got {value!r}')
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(f'{self.path}: {full} must be finite, got {value}')
        if positive and value <= 0:
            raise ConfigError(f'{self.path}: {full} must be > 0, got {value:g}')
        if nonnegative and value < 0:
            raise ConfigError(f'{self.path}: {full} must be >= 0, got {value:g}')
        if low is not None and value < low or high is not None and value > high:
            raise ConfigError(f'{self.path}: {full} must be in [{low}, {high}], got {value:g}')
        return value

    def vector(self, mapping: dict, key: str, name: str, length: int) -> np.ndarray:
        """The entry at ``key`` as ``length`` finite floats."""
        value = self.entry(mapping, key, name)
        full = f'{name}.{key}'
        if (not isinstance(value, list) or len(value) != length
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                           for v in value)):
            raise ConfigError(f'{self.path}: {full} must be a list of {length} numbers, '
                              f'got {value!r}')
        arr = np.array(value, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise ConfigError(f'{self.path}: {full} must be finite, got {value!r}')
        return arr

    def choice(self, mapping: dict, key: str, name: str, options: tuple[str, ...]) -> str:
        """The entry at ``key``, one of ``options``."""
        value = self.entry(mapping, key, name)
        if value not in options:
            raise ConfigError(f'{self.path}: {name}.{key} must be one of '
                              f'{", ".join(options)}, got {value!r}')
        return value


@dataclass(frozen=True)
class SegmentConfig:
    """One rigid link: SI values derived from Winter's fractions."""

    name: str
    length: float      #: m
    mass: float        #: kg
    com: float         #: m from the proximal joint
    inertia: float     #: kg m^2 about the CoM


@dataclass(frozen=True)
class JointConfig:
    """Passive joint coefficients of Eq. 2-3 (Table 1)."""

    name: str
    k: tuple[float, float, float, float, float, float]
    c: float


@dataclass(frozen=True)
class MuscleConfig:
    """One muscle: moment-arm row of G, maximum force, optimal length."""

    name: str
    moment_arm: np.ndarray  #: (3,) m, a row of G = dL/dq
    max_force: float        #: N
    optimal_length: float   #: m


@dataclass(frozen=True)
class BodyConfig:
    """The musculo-skeletal body."""

    segments: tuple[SegmentConfig, ...]
    joints: tuple[JointConfig, ...]
    muscles: tuple[MuscleConfig, ...]
    gravity: float
    max_velocity: float
    activation_time_constant: float
    path: str = ''


@dataclass(frozen=True)
class NetworkConfig:
    """Coefficients of the posture and motoneuron networks."""

    mu: float
    delta: float
    delta_exponent: float
    kappa: float
    kappa_exponent: float
    kappa_max: float
    position_unit: float
    w_up: float
    w_down: float
    lam: float
    damping: float
    #: When delta's t starts (docs/MODEL.md "The delta clock"): 'goal' (each goal, as kappa)
    #: or 'sequence' (the first goal of a movement sequence).
    delta_clock: str
    mu_prime: float
    xi: float
    kappa_prime: float
    #: The muscle-torque feedback, one of :data:`FEEDBACKS` (docs/MODEL.md "Feedback").
    feedback: str
    dt: float
    #: Loop delays, s (docs/MODEL.md "Loop delays"): plant -> networks, posture ->
    #: motoneuron, motoneuron -> muscles. Whole multiples of dt.
    afferent_delay: float = 0.0
    internal_delay: float = 0.0
    efferent_delay: float = 0.0
    path: str = ''
    #: Co-contraction through I_v (docs/MODEL.md "Co-contraction"): the mean inner state c
    #: the stiffness term draws the motoneurons to, and its weight kappa_c (0: the paper).
    cocontraction: float = 0.0
    kappa_c: float = 0.0
    #: The metric of the goal term's descent (docs/MODEL.md "The goal term in hand
    #: space"): 'joint' (Eq. 10 as printed, J^T r) or 'hand' (J^T (J J^T)^-1 r tr(J J^T)/2).
    kappa_metric: str = 'joint'
    #: The GO signal gating Eq. 10* (docs/MODEL.md "Reaching at human speed", candidate
    #: f): du/dt = G(t) f(u), G(t) = t^n / (go_time^n + t^n), t s since the goal was set,
    #: n = go_exponent; go_time 0: G = 1, Eq. 10* as printed.
    go_time: float = 0.0
    go_exponent: float = 2.0
    #: The hand metric's share eta in the goal term's metric (docs/MODEL.md "Reaching at
    #: human speed", candidate g): r -> (1 - eta) r + eta (J J^T)^-1 r tr(J J^T)/2, a goal
    #: term stiffer along J's smaller singular direction; 0: Eq. 10 as printed. Acts with
    #: kappa_metric 'joint' only ('hand' is eta = 1).
    kappa_hand_share: float = 0.0


def load_body(path: str | os.PathLike | None = None, data: dict | None = None) -> BodyConfig:
    """Load and validate a body file (default ``config/body.yaml``).

    ``data``: the parsed mapping to validate instead of reading ``path`` (a sweep's or a
    fit's changed copy of a file; ``path`` then only names it in errors).
    """
    path = Path(path) if path is not None else config_dir() / 'body.yaml'
    r = Reader(path, load_layered(path) if data is None else data)
    r.keys(r.data, ('body', 'segments', 'joints', 'muscle_model', 'muscles'), 'top level')
    body = r.section('body', ('height', 'mass', 'gravity'))
    height = r.number(body, 'height', 'body', positive=True)
    mass = r.number(body, 'mass', 'body', positive=True)
    gravity = r.number(body, 'gravity', 'body', nonnegative=True)

    segs = r.section('segments', SEGMENTS)
    segments = []
    for name in SEGMENTS:
        sec = r.section(name, ('length', 'mass', 'com', 'gyration'), segs, 'segments.')
        where = f'segments.{name}'
        length = r.number(sec, 'length', where, positive=True) * height
        seg_mass = r.number(sec, 'mass', where, positive=True) * mass
        com = r.number(sec, 'com', where, low=0.0, high=1.0) * length
        gyr = r.number(sec, 'gyration', where, positive=True) * length
        segments.append(SegmentConfig(name, length, seg_mass, com, seg_mass * gyr ** 2))

    jsec = r.section('joints', JOINTS)
    joints = []
    for name in JOINTS:
        sec = r.section(name, ('k1', 'k2', 'k3', 'k4', 'k5', 'k6', 'c'), jsec, 'joints.')
        where = f'joints.{name}'
        k1 = r.number(sec, 'k1', where, positive=True)
        k2 = r.number(sec, 'k2', where, positive=True)
        k3 = r.number(sec, 'k3', where)
        k4 = r.number(sec, 'k4', where, positive=True)
        k5 = r.number(sec, 'k5', where, positive=True)
        k6 = r.number(sec, 'k6', where)
        if k6 <= k3:
            raise ConfigError(f'{path}: {where}.k6 must exceed k3 (the soft range), '
                              f'got k3={k3:g}, k6={k6:g}')
        c = r.number(sec, 'c', where, nonnegative=True)
        joints.append(JointConfig(name, (k1, k2, k3, k4, k5, k6), c))

    model = r.section('muscle_model', ('max_velocity', 'activation_time_constant'))
    vmax = r.number(model, 'max_velocity', 'muscle_model', positive=True)
    tau = r.number(model, 'activation_time_constant', 'muscle_model', positive=True)

    msec = r.data.get('muscles')
    if not isinstance(msec, dict) or len(msec) != 8:
        count = len(msec) if isinstance(msec, dict) else 0
        raise ConfigError(f'{path}: muscles must map 8 muscle names to their parameters, '
                          f'got {count}')
    muscles = []
    for name in msec:
        sec = r.section(name, ('moment_arm', 'max_force', 'optimal_length'), msec, 'muscles.')
        where = f'muscles.{name}'
        arm = r.vector(sec, 'moment_arm', where, 3)
        if not np.any(arm):
            raise ConfigError(f'{path}: {where}.moment_arm crosses no joint (all zero)')
        muscles.append(MuscleConfig(
            str(name), arm, r.number(sec, 'max_force', where, positive=True),
            r.number(sec, 'optimal_length', where, positive=True)))
    return BodyConfig(tuple(segments), tuple(joints), tuple(muscles), gravity, vmax, tau,
                      str(path))


#: The readings of the muscle torque the networks compare N with (docs/MODEL.md "Feedback"):
#: the measured -G^T F, the paper's -G^T Fbar y, or the measured torque plus the efference
#: copy of the command's change since (the motoneurons only; "The efference copy").
FEEDBACKS = ('measured', 'commanded', 'predicted')

#: The optional keys of the motoneuron section: the co-contraction term of I_v
#: (docs/MODEL.md "Co-contraction"); absent means 0, the paper's Eq. 12.
COCONTRACTION_KEYS = ('cocontraction', 'kappa_c')

#: The metrics of the goal term's descent (docs/MODEL.md "The goal term in hand space"):
#: 'joint', Eq. 10 as printed; 'hand', the residual weighted by (J J^T)^-1. Optional key
#: posture.kappa_metric, absent: 'joint'.
KAPPA_METRICS = ('joint', 'hand')

#: The optional keys of the GO signal (absent: off, Eq. 10* as printed).
GO_KEYS = ('go_time', 'go_exponent')

#: The optional keys of the goal term's blended metric (absent: 0, Eq. 10 as printed).
BLEND_KEYS = ('kappa_hand_share',)

#: The readings of delta's clock (docs/MODEL.md "The delta clock").
DELTA_CLOCKS = ('goal', 'sequence')


def load_network(path: str | os.PathLike | None = None,
                 data: dict | None = None) -> NetworkConfig:
    """Load and validate a network file (default ``config/network.yaml``).

    ``data``: the parsed mapping to validate instead of reading ``path`` (as
    :func:`load_body`).
    """
    path = Path(path) if path is not None else config_dir() / 'network.yaml'
    r = Reader(path, load_layered(path) if data is None else data)
    r.keys(r.data, ('posture', 'motoneuron', 'feedback', 'integration', 'delays'), 'top level')
    p = r.section('posture', ('mu', 'delta', 'delta_exponent', 'kappa', 'kappa_exponent',
                              'kappa_max', 'position_unit', 'w_up', 'w_down', 'lambda',
                              'damping', 'delta_clock')
                  + (('kappa_metric',) if 'kappa_metric' in (r.data.get('posture') or {})
                     else ())
                  + tuple(k for k in GO_KEYS + BLEND_KEYS
                          if k in (r.data.get('posture') or {})))
    # The co-contraction term is optional (absent: off, Eq. 12 as printed).
    m = r.section('motoneuron', ('mu_prime', 'xi', 'kappa_prime')
                  + tuple(k for k in COCONTRACTION_KEYS
                          if k in (r.data.get('motoneuron') or {})))
    f = r.section('feedback', ('torque',))
    i = r.section('integration', ('dt',))
    d = r.section('delays', ('afferent', 'internal', 'efferent'))
    dt = r.number(i, 'dt', 'integration', positive=True, high=0.05)
    delays = {name: r.number(d, name, 'delays', low=0.0, high=0.5)
              for name in ('afferent', 'internal', 'efferent')}
    try:
        LoopDelays.from_seconds(dt, **delays)
    except ModelError as exc:
        raise ConfigError(f'{path}: delays: {exc}') from None
    return NetworkConfig(
        mu=r.number(p, 'mu', 'posture', positive=True),
        delta=r.number(p, 'delta', 'posture', nonnegative=True),
        delta_exponent=r.number(p, 'delta_exponent', 'posture', low=-10.0, high=10.0),
        kappa=r.number(p, 'kappa', 'posture', nonnegative=True),
        kappa_exponent=r.number(p, 'kappa_exponent', 'posture', low=-10.0, high=10.0),
        kappa_max=r.number(p, 'kappa_max', 'posture', positive=True),
        position_unit=r.number(p, 'position_unit', 'posture', positive=True),
        w_up=r.number(p, 'w_up', 'posture', positive=True),
        w_down=r.number(p, 'w_down', 'posture', positive=True),
        lam=r.number(p, 'lambda', 'posture', nonnegative=True),
        damping=r.number(p, 'damping', 'posture', nonnegative=True),
        delta_clock=r.choice(p, 'delta_clock', 'posture', DELTA_CLOCKS),
        mu_prime=r.number(m, 'mu_prime', 'motoneuron', positive=True),
        xi=r.number(m, 'xi', 'motoneuron', nonnegative=True),
        kappa_prime=r.number(m, 'kappa_prime', 'motoneuron', nonnegative=True),
        feedback=r.choice(f, 'torque', 'feedback', FEEDBACKS),
        dt=dt,
        afferent_delay=delays['afferent'],
        internal_delay=delays['internal'],
        efferent_delay=delays['efferent'],
        path=str(path),
        **{k: r.number(m, k, 'motoneuron', nonnegative=True) for k in COCONTRACTION_KEYS
           if k in m},
        **({'kappa_metric': r.choice(p, 'kappa_metric', 'posture', KAPPA_METRICS)}
           if 'kappa_metric' in p else {}),
        **({'go_time': r.number(p, 'go_time', 'posture', nonnegative=True, high=10.0)}
           if 'go_time' in p else {}),
        **({'go_exponent': r.number(p, 'go_exponent', 'posture', low=1.0, high=10.0)}
           if 'go_exponent' in p else {}),
        **({'kappa_hand_share': r.number(p, 'kappa_hand_share', 'posture', low=0.0,
                                         high=1.0)}
           if 'kappa_hand_share' in p else {}),
    )


@dataclass(frozen=True)
class Scenario:
    """A reach: goal (2,) m, start, duration s.

    ``start`` is None (the arm at rest), joint angles (3,) rad (the arm held there), or the
    name of another scenario (the state that scenario's reach ends in: reaches chained as
    the goal publisher chains them).
    """

    name: str
    description: str
    goal: np.ndarray
    start: np.ndarray | str | None
    duration: float


def load_scenarios(path: str | os.PathLike | None = None) -> dict[str, Scenario]:
    """Load ``config/scenarios.yaml``: scenario name -> :class:`Scenario`."""
    path = Path(path) if path is not None else config_dir() / 'scenarios.yaml'
    r = Reader(path, load_yaml(path))
    r.keys(r.data, ('scenarios',), 'top level')
    sec = r.data['scenarios']
    if not isinstance(sec, dict) or not sec:
        raise ConfigError(f'{path}: scenarios must map names to scenarios')
    out = {}
    for name in sec:
        s = r.section(name, ('description', 'goal', 'start', 'duration'), sec, 'scenarios.')
        where = f'scenarios.{name}'
        if not isinstance(s['description'], str):
            raise ConfigError(f'{path}: {where}.description must be text')
        goal = r.vector(s, 'goal', where, 2)
        start_value = r.entry(s, 'start', where)
        if start_value == 'rest':
            start = None
        elif isinstance(start_value, str):
            if start_value not in sec or start_value == name:
                raise ConfigError(f'{path}: {where}.start must be rest, three angles or '
                                  f'another scenario, got {start_value!r}')
            start = start_value
        else:
            start = r.vector(s, 'start', where, 3)
        duration = r.number(s, 'duration', where, positive=True)
        out[str(name)] = Scenario(str(name), s['description'], goal, start, duration)
    for scenario in out.values():
        seen = {scenario.name}
        link = scenario.start
        while isinstance(link, str):
            if link in seen:
                raise ConfigError(f'{path}: scenarios.{scenario.name}.start: the chain of '
                                  'starts loops')
            seen.add(link)
            link = out[link].start
    return out
