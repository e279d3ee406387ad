# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The fidelity benchmark (model/fidelity/): battery, rows, JSON shape and the shipped pins.

The pins record what the shipped configuration measures (not the targets): most rows fail
today, and the pins say by how much. When the coefficients or the delays change, the pins
are re-measured (``neuroarm fidelity --json --set all``) and changed with them.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import yaml

from neuroarm_ros.model import ConfigError, load_arm, ModelError
from neuroarm_ros.model.config import config_dir
from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.fidelity import (
    bow, claim, CLAIMS, DELAY_LEVELS, GOAL_SETS, load_fidelity, misses, posture_at,
    REACH_METRICS, scorecard, shortfall, Target, target_kinds)
from neuroarm_ros.model.metrics import MJ_MIDDLE, profile_rms, reach_metrics
from neuroarm_ros.model.reference import held_state, simulate

__all__: list[str] = []

ARM = load_arm()
CFG = load_fidelity()
#: A small battery for the delayed runs (numpy path): one reach a kind, 0.3 s each.
SMALL = dataclasses.replace(CFG, duration=0.3, hold=0.2, vertical_amplitudes=(0.3,),
                            forward_amplitudes=(0.3,), rest_reaches=1, chains=1,
                            chain_links=1)

#: What the shipped config (fit round 5) measures at its default delays (afferent 15,
#: internal 5, efferent 10 ms): (measured, failing, count); `neuroarm fidelity --set all --json`.
PINS = {
    ('fitted', 'reach.rest.final_error'): (0.002185, 0, 6),
    ('fitted', 'reach.rest.speed_peaks'): ([1.0, 1.0], 0, 6),
    ('fitted', 'reach.rest.movement_time'): ([1.065, 2.105], 6, 6),
    ('fitted', 'reach.rest.peak_ratio'): ([2.196, 4.337], 6, 6),
    ('fitted', 'reach.held.final_error'): (0.002041, 0, 13),
    ('fitted', 'reach.held.speed_peaks'): ([1.0, 2.0], 10, 13),
    ('fitted', 'reach.held.movement_time'): ([1.87, 2.25], 13, 13),
    ('fitted', 'reach.held.peak_ratio'): ([2.695, 4.803], 13, 13),
    ('fitted', 'reach.chained.final_error'): (0.000919, 0, 12),
    ('fitted', 'reach.chained.speed_peaks'): ([1.0, 2.0], 6, 12),
    ('fitted', 'reach.chained.movement_time'): ([0.835, 2.055], 9, 12),
    ('fitted', 'reach.chained.peak_ratio'): ([2.074, 4.701], 10, 12),
    ('fitted', 'asymmetry.peak_time'): (-0.004607, 5, 5),
    ('fitted', 'asymmetry.upward_peak_time'): ([0.2333, 0.3171], 5, 5),
    ('fitted', 'amplitude.growth'): (-0.17, 3, 10),
    ('fitted', 'amplitude.mt_30cm'): ([1.87, 1.89], 2, 2),
    ('fitted', 'amplitude.up_down'): (0.075, 0, 5),
    ('fitted', 'thesis.curvature'): (0.07668, 0, 13),
    ('fitted', 'thesis.gravity'): (0.07562, 0, 1),
    ('fitted', 'thesis.passive'): (0.04875, 0, 1),
    ('fitted', 'history.rms_path'): (1.13e-16, 0, 6),
    ('fitted', 'equilibrium.early_speed'): (0.09015, 8, 19),
    ('fitted', 'muscle.antagonist_burst'): (0.0, 8, 13),
    ('fitted', 'reach.rest.profile_rms'): (0.4973, 4, 6),
    ('fitted', 'reach.held.profile_rms'): (0.5235, 11, 13),
    ('fitted', 'reach.chained.profile_rms'): (0.4672, 9, 12),
    ('fitted', 'amplitude.peak_speed_growth'): (0.954, 0, 10),
    ('fitted', 'thesis.rest_curvature'): (0.2122, 0, 2),
    ('fitted', 'thesis.rest_gravity'): (0.01873, 1, 1),
    ('fitted', 'thesis.rest_passive'): (0.01029, 1, 1),
    ('held-out', 'reach.rest.final_error'): (0.002441, 0, 6),
    ('held-out', 'reach.rest.speed_peaks'): ([1.0, 1.0], 0, 6),
    ('held-out', 'reach.rest.movement_time'): ([1.05, 1.8], 6, 6),
    ('held-out', 'reach.rest.peak_ratio'): ([2.248, 4.271], 6, 6),
    ('held-out', 'reach.held.final_error'): (0.002638, 0, 13),
    ('held-out', 'reach.held.speed_peaks'): ([1.0, 2.0], 10, 13),
    ('held-out', 'reach.held.movement_time'): ([0.95, 2.235], 12, 13),
    ('held-out', 'reach.held.peak_ratio'): ([2.329, 4.704], 13, 13),
    ('held-out', 'reach.chained.final_error'): (0.002741, 0, 12),
    ('held-out', 'reach.chained.speed_peaks'): ([1.0, 2.0], 7, 12),
    ('held-out', 'reach.chained.movement_time'): ([0.88, 2.215], 8, 12),
    ('held-out', 'reach.chained.peak_ratio'): ([2.09, 4.845], 10, 12),
    ('held-out', 'asymmetry.peak_time'): (-0.01907, 4, 5),
    ('held-out', 'asymmetry.upward_peak_time'): ([0.2169, 0.3037], 5, 5),
    ('held-out', 'amplitude.growth'): (-1.01, 4, 10),
    ('held-out', 'amplitude.mt_30cm'): ([1.91, 1.915], 2, 2),
    ('held-out', 'amplitude.up_down'): (1.125, 1, 5),
    ('held-out', 'thesis.curvature'): (0.09374, 0, 13),
    ('held-out', 'thesis.gravity'): (0.08462, 0, 1),
    ('held-out', 'thesis.passive'): (0.04052, 0, 1),
    ('held-out', 'history.rms_path'): (1.11e-16, 0, 6),
    ('held-out', 'equilibrium.early_speed'): (0.08807, 8, 19),
    ('held-out', 'muscle.antagonist_burst'): (0.0, 8, 13),
    ('held-out', 'reach.rest.profile_rms'): (0.4036, 3, 6),
    ('held-out', 'reach.held.profile_rms'): (0.5094, 12, 13),
    ('held-out', 'reach.chained.profile_rms'): (0.4659, 8, 12),
    ('held-out', 'amplitude.peak_speed_growth'): (0.9458, 0, 10),
    ('held-out', 'thesis.rest_curvature'): (0.1837, 0, 2),
    ('held-out', 'thesis.rest_gravity'): (0.01714, 1, 1),
    ('held-out', 'thesis.rest_passive'): (0.009734, 1, 1),
}
#: Absolute tolerance of a pin, by the measurement's last name part.
TOLERANCE = {
    'final_error': 5e-4, 'speed_peaks': 0.0, 'movement_time': 0.011, 'peak_ratio': 0.03,
    'peak_time': 0.01, 'upward_peak_time': 0.01, 'growth': 0.011, 'mt_30cm': 0.011,
    'up_down': 0.011, 'curvature': 0.003, 'gravity': 0.003, 'passive': 0.003,
    'rms_path': 0.002, 'early_speed': 0.005, 'antagonist_burst': 0.01, 'profile_rms': 0.01,
    'peak_speed_growth': 0.02, 'rest_curvature': 0.003, 'rest_gravity': 0.003,
    'rest_passive': 0.003,
}
ROW_FIELDS = {'name', 'claim', 'goal_set', 'delay', 'measured', 'target', 'low', 'high',
              'unit', 'source', 'passed', 'failing', 'count', 'shortfall', 'detail'}


def _variant(body: str, network: str | None = None):
    """The arm of config/variants/body_<body>.yaml and network_<network or body>.yaml."""
    variants = config_dir() / 'variants'
    return load_arm(variants / f'body_{body}.yaml',
                    variants / f'network_{network or body}.yaml')


@pytest.fixture(scope='module')
def shipped():
    """The scorecard of the shipped configuration on both goal sets."""
    return scorecard(ARM, goal_set='all')


def test_shipped_scorecard_is_pinned(shipped):
    rows = {(r.goal_set, r.name): r for r in shipped.rows if r.delay == 'default'}
    assert set(rows) == set(PINS)
    for key, (measured, failing, count) in PINS.items():
        row = rows[key]
        tol = TOLERANCE[key[1].rsplit('.', 1)[1]]
        assert row.measured == pytest.approx(measured, abs=tol), key
        assert (row.failing, row.count) == (failing, count), key
        assert row.passed == (failing == 0), key
    # Of 120 rows (30 + 15 x 2 delay levels a set): fitted 41, held-out 42.
    assert misses(shipped) == 83
    assert shipped.to_dict()['misses_by_set'] == {'fitted': 41, 'held-out': 42}


#: docs/MODEL.md "Fit round 5": the shipped set through the objective of
#: config/fits/round5.yaml, (shortfall, rows missed) on the fitted and the held-out sets.
ROUND5_SHIPPED = {'fitted': (20.719, 30), 'held-out': (21.678, 31)}
ROUND5_DEPARTURE = 20.634


def test_round5_spec_scores_the_shipped_set_as_documented(shipped):
    """The shipped set through config/fits/round5.yaml's objective: MODEL.md's figures.

    The spec's arm at the shipped values is the shipped arm, so the shipped scorecard is
    what ``neuroarm fit config/fits/round5.yaml --evaluate`` scores; its 47 pinned rows a set
    give the shortfall (to 1e-3), misses and departure docs/MODEL.md states. A spec whose
    objective drifts from the one the shipped set was fitted on (a row added to or lost from
    its pin, a delay level, a held value, a free coefficient's paper value) fails here.
    """
    from neuroarm_ros.research.fit import objective_of
    from neuroarm_ros.research.spec import load_spec
    spec = load_spec(config_dir() / 'fits' / 'round5.yaml', 'fit')
    values = {f.name: spec.base.value(f.name) for f in spec.free}
    arm = spec.base.arm_with({**spec.fixed, **values})
    assert arm.network == ARM.network and repr(arm.body) == repr(ARM.body)
    assert spec.objective.levels == DELAY_LEVELS and spec.objective.goal_set == 'fitted'
    assert spec.held_out == 'held-out' and spec.departure_weight == 0.0
    model = (config_dir().parent / 'docs' / 'MODEL.md').read_text()
    for goal_set, (want, missed) in ROUND5_SHIPPED.items():
        card = dataclasses.replace(shipped, rows=tuple(
            r for r in shipped.rows if r.goal_set == goal_set), goal_sets=(goal_set,))
        pinned = spec.objective.counted(card)
        assert len(pinned.rows) == 47, goal_set
        assert objective_of(card, spec.objective) == pytest.approx(want, abs=1e-3), goal_set
        assert misses(pinned) == missed, goal_set
    assert spec.departure(values) == pytest.approx(ROUND5_DEPARTURE, abs=1e-3)
    (fit, fit_missed), (held, held_missed) = ROUND5_SHIPPED.values()
    assert (f'shortfall {fit:.3f}, {fit_missed} rows missed on the fitted set, {held:.3f} and '
            f'{held_missed} on the held-out set, departure {ROUND5_DEPARTURE:.3f}'
            in ' '.join(model.split()))


def test_efference_copy_candidate_scorecard_is_pinned(shipped):
    """config/variants/*_predicted.yaml (docs/MODEL.md "The efference copy") beats round 5.

    It misses 38 / 40 where the shipped set misses 41 / 42: from held postures every reach
    has one speed peak (zero and 30 ms) and a held posture is an equilibrium; it is slower.
    """
    arm = _variant('predicted')
    assert arm.network.feedback == 'predicted'
    card = scorecard(arm, goal_set='all')
    assert card.to_dict()['misses_by_set'] == {'fitted': 38, 'held-out': 40}
    rows = {(r.goal_set, r.name, r.delay): r for r in card.rows}
    ship = {(r.goal_set, r.name, r.delay): r for r in shipped.rows}
    for goal_set in GOAL_SETS:
        for key in ((goal_set, 'reach.held.speed_peaks', 'zero'),
                    (goal_set, 'reach.held.speed_peaks', 'default'),
                    (goal_set, 'equilibrium.early_speed', 'default')):
            assert rows[key].passed and not ship[key].passed, key
        mt = rows[(goal_set, 'amplitude.mt_30cm', 'default')]
        assert not mt.passed and min(mt.measured) > 1.9          # s: no faster than round 5


def test_go_signal_candidate_scorecard_is_pinned(shipped):
    """config/variants/*_go_damped.yaml (docs/MODEL.md "Reaching at human speed", f).

    It misses 36 / 38 where the shipped set misses 41 / 42 and passes every thesis row, the
    rest rows round 5 fails too; but its reaches from rest have two speed peaks (round 5:
    one), and its 30 cm reaches' first lobe ends in 0.32-0.36 s, under the 0.5 s target.
    """
    arm = _variant('go_damped')
    assert arm.network.go_time > 0 and arm.network.damping > 0
    card = scorecard(arm, goal_set='all')
    assert card.to_dict()['misses_by_set'] == {'fitted': 36, 'held-out': 38}
    rows = {(r.goal_set, r.name, r.delay): r for r in card.rows}
    ship = {(r.goal_set, r.name, r.delay): r for r in shipped.rows}
    for goal_set in GOAL_SETS:
        for name in ('thesis.curvature', 'thesis.gravity', 'thesis.passive',
                     'thesis.rest_curvature', 'thesis.rest_gravity', 'thesis.rest_passive'):
            assert rows[(goal_set, name, 'default')].passed, (goal_set, name)
        for name in ('thesis.rest_gravity', 'thesis.rest_passive'):
            assert not ship[(goal_set, name, 'default')].passed, (goal_set, name)
        key = (goal_set, 'reach.rest.speed_peaks', 'default')
        assert not rows[key].passed and ship[key].passed
        mt = rows[(goal_set, 'amplitude.mt_30cm', 'default')]
        assert not mt.passed and max(mt.measured) < 0.4          # s: the first lobe only


def test_slow_direction_candidate_scorecard_is_pinned():
    """config/variants/*_go_slow.yaml (docs/MODEL.md "Reaching at human speed", g).

    The GO-signal candidate with a share eta of the hand metric in the goal term, fitted:
    eta 0.06, and it misses 38 / 40 where (f) misses 36 / 38; on the held-out set the
    gravity-ablated reaches from rest no longer land, and the 30 cm reaches still end their
    first lobe of speed under 0.4 s.
    """
    arm = _variant('go_slow')
    assert 0.0 < arm.network.kappa_hand_share < 0.1 and arm.network.go_time > 0
    card = scorecard(arm, goal_set='all')
    assert card.to_dict()['misses_by_set'] == {'fitted': 38, 'held-out': 40}
    rows = {(r.goal_set, r.name, r.delay): r for r in card.rows}
    assert rows[('fitted', 'thesis.rest_gravity', 'default')].passed
    gone = rows[('held-out', 'thesis.rest_gravity', 'default')]
    assert not gone.passed and gone.measured is None
    for goal_set in GOAL_SETS:
        mt = rows[(goal_set, 'amplitude.mt_30cm', 'default')]
        assert not mt.passed and max(mt.measured) < 0.4          # s: the first lobe only


def test_strong_slow_direction_candidate_scorecard_is_pinned():
    """config/variants/*_go_slow_strong.yaml (docs/MODEL.md "Reaching at human speed", g).

    The share held at 0.2 or more: one speed peak in every reach from rest, a held posture
    an equilibrium (early speed under 2 % of the peak), but 30 cm reaches of 1.35-1.54 s.
    """
    arm = _variant('go_slow_strong')
    assert arm.network.kappa_hand_share > 0.2
    card = scorecard(arm, goal_set='all')
    assert card.to_dict()['misses_by_set'] == {'fitted': 40, 'held-out': 42}
    rows = {(r.goal_set, r.name, r.delay): r for r in card.rows}
    for goal_set in GOAL_SETS:
        for name in ('equilibrium.early_speed', 'reach.rest.speed_peaks', 'thesis.curvature'):
            assert rows[(goal_set, name, 'default')].passed, (goal_set, name)
        mt = rows[(goal_set, 'amplitude.mt_30cm', 'default')]
        assert not mt.passed and min(mt.measured) > 1.3          # s: one slow bell


def test_muscle_viscosity_candidate_scorecard_is_pinned():
    """config/variants/body_go_viscous.yaml on (f) (docs/MODEL.md "Reaching at human speed", h).

    The force-velocity slope of Eq. 5 five times the paper's (v-bar 0.6 m/s), a damping outside
    the delayed loop: (f)'s extra speed peaks stay, and it misses 42 / 41 where (f) misses
    36 / 38.
    """
    arm = _variant('go_viscous', network='go_damped')
    assert arm.body.max_velocity == pytest.approx(0.6) and arm.network.go_time > 0
    card = scorecard(arm, goal_set='all')
    assert card.to_dict()['misses_by_set'] == {'fitted': 42, 'held-out': 41}
    rows = {(r.goal_set, r.name, r.delay): r for r in card.rows}
    for goal_set in GOAL_SETS:
        peaks = rows[(goal_set, 'reach.held.speed_peaks', 'default')]
        assert not peaks.passed and max(peaks.measured) >= 4


def test_stiff_strong_share_candidate_scorecard_is_pinned():
    """config/variants/*_go_strong_stiff.yaml (docs/MODEL.md "Reaching at human speed").

    (g) held to a share of 0.4 or more with a stiff W and the velocity term, fitted: one speed
    peak in every reach, from rest, held postures and chained, on both sets, and a held
    posture an equilibrium; but 30 cm reaches of 1.1-1.25 s and straight paths
    (thesis.curvature fails). It misses 36 / 38, as (f).
    """
    arm = _variant('go_strong_stiff')
    assert arm.network.kappa_hand_share > 0.4 and arm.network.damping > 3.0
    card = scorecard(arm, goal_set='all')
    assert card.to_dict()['misses_by_set'] == {'fitted': 36, 'held-out': 38}
    rows = {(r.goal_set, r.name, r.delay): r for r in card.rows}
    for goal_set in GOAL_SETS:
        for name in ('reach.rest.speed_peaks', 'reach.held.speed_peaks',
                     'reach.chained.speed_peaks', 'equilibrium.early_speed'):
            assert rows[(goal_set, name, 'default')].passed, (goal_set, name)
        assert not rows[(goal_set, 'thesis.curvature', 'default')].passed
        mt = rows[(goal_set, 'amplitude.mt_30cm', 'default')]
        assert not mt.passed and min(mt.measured) > 1.0          # s: one slow bell


def test_curved_strong_share_candidate_scorecard_is_pinned():
    """config/variants/*_go_strong_curved.yaml (docs/MODEL.md "Reaching at human speed").

    The stiff strong-share fit with the share held in [0.3, 0.6]: one speed peak in every
    reach on both sets and a held posture an equilibrium, as the stiff fit, and upward paths
    curved on the fitted set (thesis.curvature, which the stiff fit fails); but 30 cm reaches
    slower still (1.3-1.45 s). It misses 34 / 36.
    """
    arm = _variant('go_strong_curved')
    assert 0.3 <= arm.network.kappa_hand_share <= 0.6
    card = scorecard(arm, goal_set='all')
    assert card.to_dict()['misses_by_set'] == {'fitted': 34, 'held-out': 36}
    rows = {(r.goal_set, r.name, r.delay): r for r in card.rows}
    for goal_set in GOAL_SETS:
        for name in ('reach.rest.speed_peaks', 'reach.held.speed_peaks',
                     'reach.chained.speed_peaks', 'equilibrium.early_speed',
                     'thesis.gravity', 'thesis.rest_curvature'):
            assert rows[(goal_set, name, 'default')].passed, (goal_set, name)
        assert not rows[(goal_set, 'thesis.passive', 'default')].passed
        mt = rows[(goal_set, 'amplitude.mt_30cm', 'default')]
        assert not mt.passed and min(mt.measured) > 1.3          # s: one slower bell
    assert rows[('fitted', 'thesis.curvature', 'default')].passed
    assert not rows[('held-out', 'thesis.curvature', 'default')].passed


def test_every_claim_has_a_row_on_each_set_and_delay_level(shipped):
    names = {r.name for r in shipped.rows}
    for start in ('rest', 'held', 'chained'):
        for metric in REACH_METRICS:
            name = f'reach.{start}.{metric}'
            for goal_set in GOAL_SETS:
                levels = [r.delay for r in shipped.rows
                          if r.name == name and r.goal_set == goal_set]
                assert levels == list(DELAY_LEVELS), name
    assert {'asymmetry.peak_time', 'asymmetry.upward_peak_time', 'amplitude.growth',
            'amplitude.mt_30cm', 'amplitude.up_down', 'thesis.curvature', 'thesis.gravity',
            'thesis.passive', 'history.rms_path', 'equilibrium.early_speed',
            'muscle.antagonist_burst', 'amplitude.peak_speed_growth', 'thesis.rest_curvature',
            'thesis.rest_gravity', 'thesis.rest_passive'} <= names
    assert names == set(CLAIMS)
    # With the shipped delays the levels differ (the delays act on the reach rows) ...
    by = {}
    for r in shipped.rows:
        by.setdefault((r.goal_set, r.name), []).append(r.measured)
    assert any(len({json.dumps(m) for m in ms}) > 1 for ms in by.values())
    # ... and with zero delays the three levels are one run: equal rows.
    plain = scorecard(ARM, delays=LoopDelays(), goal_set='held-out', config=SMALL)
    by = {}
    for r in plain.rows:
        by.setdefault(r.name, []).append(r.measured)
    assert all(len({json.dumps(m) for m in ms}) == 1 for ms in by.values())


def test_scorecard_json_shape(shipped):
    data = json.loads(json.dumps(shipped.to_dict(), allow_nan=False))
    assert set(data) == {'goal_sets', 'delays', 'solver', 'config', 'misses',
                         'misses_by_set', 'rows'}
    assert data['goal_sets'] == list(GOAL_SETS)
    assert set(data['delays']) == set(DELAY_LEVELS)
    assert set(data['delays']['scaled']) == {'afferent', 'internal', 'efferent', 'loop'}
    assert data['misses'] == sum(not r['passed'] for r in data['rows'])
    assert sum(data['misses_by_set'].values()) == data['misses']
    for row in data['rows']:
        assert set(row) == ROW_FIELDS
        assert row['goal_set'] in GOAL_SETS and row['delay'] in DELAY_LEVELS
        assert row['source'] and row['unit'] and row['claim']
        assert 0.0 <= row['shortfall'] < 1.0
        assert row['passed'] == (row['shortfall'] == 0.0)
    thesis = next(r for r in data['rows'] if r['name'] == 'thesis.gravity')
    assert set(thesis['detail']) == {'up', 'down', 'forward'}
    assert thesis['detail']['up']['bow_intact'] in ('forward', 'backward', 'up', 'down')
    assert 0.0 < shortfall(shipped) < misses(shipped)


def test_rows_measure_what_they_claim(shipped):
    # The 30 cm upward reach of the fitted set, again by hand: posture, hold, reach.
    cfg, bat = CFG, shipped.battery
    gs = cfg.sets['fitted']
    start = np.array([gs.vertical_centre[0], gs.vertical_centre[1] - 0.15])
    goal = start + (0.0, 0.30)
    x = held_state(ARM, posture_at(ARM, start), duration=cfg.hold)
    traj = simulate(ARM, goal, cfg.duration, start=x, elapsed=cfg.hold)
    m = reach_metrics(traj.t, traj.hand, goal)
    row = next(r for r in shipped.rows if r.name == 'asymmetry.peak_time'
               and r.goal_set == 'fitted')
    i = row.detail['amplitudes_m'].index(0.3)
    assert row.detail['up'][i] == pytest.approx(m.peak_time_rel, abs=1e-9)
    mt = next(r for r in shipped.rows if r.name == 'amplitude.mt_30cm'
              and r.goal_set == 'fitted')
    assert mt.measured[0] <= m.movement_time + 1e-9 <= mt.measured[1] + 2e-9
    assert len(bat.held_labels) == 2 * 19                     # 13 held + 6 history a set


def test_delay_levels_run_zero_default_and_scaled():
    delays = LoopDelays(1, 1, 1)
    card = scorecard(ARM, delays=delays, goal_set='held-out', config=SMALL)
    assert card.delays['zero']['loop'] == 0.0
    assert card.delays['default']['loop'] == pytest.approx(3 * ARM.dt)
    assert card.delays['scaled']['loop'] == pytest.approx(
        delays.scaled(CFG.delay_factor).total * ARM.dt)
    assert card.runs['scaled'].delays == delays.scaled(CFG.delay_factor)
    plain = scorecard(ARM, goal_set='held-out', config=SMALL)
    zero = {r.name: r.measured for r in card.rows if r.delay == 'zero'}
    assert zero == {r.name: r.measured for r in plain.rows if r.delay == 'zero'}
    moved = card.runs['default'].held.hand - card.runs['zero'].held.hand
    assert np.abs(moved).max() > 1e-4                          # the delays act
    # A fit runs the default level only: the same rows, one battery.
    only = scorecard(ARM, delays=delays, goal_set='held-out', config=SMALL,
                     levels=('default',))
    assert set(only.delays) == {'default'} and {r.delay for r in only.rows} == {'default'}
    assert [r.measured for r in only.rows] == [r.measured for r in card.rows
                                               if r.delay == 'default']
    with pytest.raises(ModelError, match='delay levels must include default'):
        scorecard(ARM, config=SMALL, levels=('zero',))


def test_posture_at_puts_the_hand_on_the_point_inside_the_ranges():
    for point in ((0.50, -0.30), (0.50, 0.30), (0.43, 0.05), (0.72, 0.05)):
        q = posture_at(ARM, point)
        np.testing.assert_allclose(ARM.skeleton.hand(q), point, atol=1e-12)
        assert np.all(q >= ARM.soft_range[:, 0] + 0.1 - 1e-12)
        assert np.all(q <= ARM.soft_range[:, 1] - 0.1 + 1e-12)
    with pytest.raises(ModelError, match='no posture puts the hand on'):
        posture_at(ARM, (0.30, 0.0))


def test_bow_names_the_side_of_the_chord():
    s = np.linspace(0.0, 1.0, 51)
    path = np.stack((0.5 + 0.04 * np.sin(np.pi * s), -0.15 + 0.3 * s), axis=-1)
    assert bow(path, path[0], path[-1]) == ('forward', pytest.approx(0.04))
    path[:, 0] = 0.5 - (path[:, 0] - 0.5)
    assert bow(path, path[0], path[-1])[0] == 'backward'


def test_targets_compare_as_their_kind():
    at_most = Target('max', None, 0.01, 'm', 'test')
    assert at_most.holds(0.01) and not at_most.holds(0.011) and not at_most.holds(np.nan)
    assert at_most.distance(0.005) == 0.0 and 0.0 < at_most.distance(0.02) < 1.0
    band = Target('range', 0.5, 0.9, 's', 'test')
    assert band.holds(0.7) and not band.holds(0.45) and band.text() == '0.5..0.9'
    assert band.distance(1.3) > band.distance(1.0) > 0.0


def _seed(d: dict) -> None:
    d['goal_sets']['fitted']['seed']['value'] = 1.5


def _amplitudes(d: dict) -> None:
    d['battery']['vertical_amplitudes']['value'] = [0.3, 0.1]


def _range(d: dict) -> None:
    d['targets']['movement_time']['value'] = 'fast'


def _source(d: dict) -> None:
    d['targets']['history']['source'] = ''


def _missing(d: dict) -> None:
    del d['targets']['early_speed']


@pytest.mark.parametrize('edit, message', [
    (_seed, 'seed must be a whole number'),
    (_amplitudes, 'increasing amplitudes'),
    (_range, 'must be a list of 2 numbers'),
    (_source, "needs a non-empty 'source'"),
    (_missing, 'missing key targets.early_speed'),
])
def test_bad_fidelity_config_is_one_line(tmp_path, edit, message):
    data = yaml.safe_load((config_dir() / 'fidelity.yaml').read_text())
    edit(data)
    path = tmp_path / 'fidelity.yaml'
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=message) as info:
        load_fidelity(path)
    assert '\n' not in str(info.value)


def test_unknown_goal_set_is_refused():
    with pytest.raises(ModelError, match="unknown goal set 'sideways'"):
        scorecard(ARM, goal_set='sideways')


def test_every_target_key_is_one_a_claim_uses():
    data = yaml.safe_load((config_dir() / 'fidelity.yaml').read_text())
    kinds = target_kinds()
    assert set(data['targets']) == set(kinds) == {c.target for c in CLAIMS.values()}
    assert {CFG.targets[key].kind for key in kinds} <= {'max', 'min', 'range'}
    assert all(CFG.targets[c.target].kind == c.kind for c in CLAIMS.values())


def test_a_claim_registers_once_and_keeps_its_targets_kind():
    with pytest.raises(ValueError, match="claim 'thesis.gravity' registered twice"):
        claim('thesis.gravity', 'again', 'gravity_ablation', 'min')(lambda ctx: None)
    with pytest.raises(ValueError, match="target 'history' is compared as max"):
        claim('history.other', 'other', 'history', 'min')(lambda ctx: None)
    assert 'history.other' not in CLAIMS


def test_fidelity_md_names_every_claim_and_its_target():
    text = (config_dir().parent / 'docs' / 'FIDELITY.md').read_text()
    table = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.replace('\\|', '').split('|')]
        if len(cells) == 5 and cells[1].startswith('`') and cells[3].startswith('`'):
            table[cells[1].strip('`')] = cells[3].strip('`')
    expected = {}
    for c in CLAIMS.values():
        name = c.name
        if c.per_level:
            name = 'reach.<start>.' + name.rsplit('.', 1)[1]
        expected[name] = c.target
    assert table == expected


def _beta_profile_measures(n: float, p: float, t: np.ndarray) -> tuple[float, float, float]:
    """(peak ratio, relative peak time, profile RMS) of the bell t^(n p) (1 - t)^(n (1 - p))."""
    v = t ** (n * p) * (1 - t) ** (n * (1 - p))
    ip = int(np.argmax(v))
    above = v > 0.05 * v.max()
    i0, i1 = int(np.argmax(above)), ip + int(np.nonzero(~above[ip:])[0][0])
    mt = t[i1] - t[i0]
    ratio = v.max() * (mt / MJ_MIDDLE) / np.trapezoid(v, t)
    return ratio, (t[ip] - t[i0]) / mt, profile_rms(t, v, t[i0], t[i1])


def _bisect(f, lo: float, hi: float, goal: float) -> float:
    below = f(lo) < goal
    for _ in range(30):
        mid = (lo + hi) / 2
        if (f(mid) < goal) == below:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def test_profile_rms_target_is_derived_from_the_human_ranges():
    """config/fidelity.yaml profile_rms: a bell at one edge of the published ranges.

    The bells t^a (1 - t)^b, with a + b setting the peak ratio and a / (a + b) the time of
    the peak: each sits at one edge (relative time to peak 0.40 or 0.55, peak ratio 1.65
    or 2.10), the other measure at minimum jerk (0.5, 1.875). The target is the largest
    RMS, rounded to 0.01.
    """
    t = np.linspace(0.0, 1.0, 8001)
    rms = []
    for ratio, rel in ((1.65, 0.5), (2.10, 0.5), (1.875, 0.40), (1.875, 0.55)):
        n, p = 4.0, 0.5
        for _ in range(8):
            n = _bisect(lambda x: _beta_profile_measures(x, p, t)[0], 1.2, 30.0, ratio)
            p = _bisect(lambda x: _beta_profile_measures(n, x, t)[1], 0.2, 0.8, rel)
        got = _beta_profile_measures(n, p, t)
        assert got[:2] == pytest.approx((ratio, rel), abs=2e-3)
        rms.append(got[2])
    assert rms[2] == max(rms)                  # the early peak of upward reaches binds
    assert CFG.targets['profile_rms'].high == pytest.approx(max(rms), abs=0.005)
    # Minimum jerk itself measures 0, and the row would fail a profile peaking at 0.35.
    assert _beta_profile_measures(4.0, 0.5, t)[2] < 1e-3
    assert _beta_profile_measures(4.0, 0.3, t)[2] > CFG.targets['profile_rms'].high


def test_peak_speed_growth_is_the_log_slope_between_amplitudes(shipped):
    row = next(r for r in shipped.rows if r.name == 'amplitude.peak_speed_growth'
               and r.goal_set == 'fitted')
    vert = np.log(row.detail['vertical_amplitudes_m'])
    fwd = np.log(row.detail['forward_amplitudes_m'])
    speeds = row.detail['peak_speed_m_s']
    slopes = np.concatenate([np.diff(np.log(speeds[k])) / np.diff(a)
                             for k, a in (('up', vert), ('down', vert), ('forward', fwd))])
    assert row.count == len(slopes) == 10
    assert row.measured == pytest.approx(slopes.min(), abs=1e-12)
    # The 30 cm upward reach, by hand, is one of the peak speeds.
    held = shipped.runs['default'].held
    _, u, _ = next(p for p in _pairs(shipped, 'fitted') if p[0] == 0.3)
    m = reach_metrics(held.t, held.hand[:, u], held.goal[u])
    i = row.detail['vertical_amplitudes_m'].index(0.3)
    assert speeds['up'][i] == pytest.approx(m.peak_speed, abs=1e-12)


def _pairs(card, goal_set):
    up, down = {}, {}
    for b, lab in enumerate(card.battery.held_labels):
        if lab.goal_set == goal_set and lab.group == 'held' and lab.kind == 'vertical':
            (up if lab.direction == 'up' else down)[lab.amplitude] = b
    return [(a, up[a], down[a]) for a in sorted(up)]


def test_rest_thesis_rows_ablate_from_the_intact_rest_posture(shipped):
    """thesis.rest_*: intact from rest; ablated from the intact rest posture held (Fig. 3)."""
    goals = CFG.sets['held-out'].rest_thesis_goals
    home = ARM.skeleton.hand(ARM.rest_posture())
    assert len(goals) and np.all(goals[:, 1] > home[1] + 0.3)      # above the hanging hand
    goal = goals[0]
    intact = simulate(ARM, goal, CFG.duration)
    ablated = ARM.ablated('gravity')
    x = held_state(ablated, ARM.rest_posture(), duration=CFG.hold)
    abl = simulate(ablated, goal, CFG.duration, start=x, elapsed=CFG.hold)
    # It starts where the intact arm rests, within the drift of the hold's free last second
    # (measured 10.4 mm).
    np.testing.assert_allclose(abl.hand[0], home, atol=0.015)
    mi = reach_metrics(intact.t, intact.hand, goal)
    ma = reach_metrics(abl.t, abl.hand, goal)
    row = next(r for r in shipped.rows if r.name == 'thesis.rest_gravity'
               and r.goal_set == 'held-out')
    assert row.detail['goal_0']['curvature_intact'] == pytest.approx(mi.curvature, abs=1e-9)
    assert row.detail['goal_0']['curvature_ablated'] == pytest.approx(ma.curvature, abs=1e-9)
    changes = [abs(d['curvature_ablated'] - d['curvature_intact'])
               for d in row.detail.values()]
    assert row.measured == pytest.approx(np.mean(changes), abs=1e-12)
    curved = next(r for r in shipped.rows if r.name == 'thesis.rest_curvature'
                  and r.goal_set == 'held-out')
    assert curved.count == len(goals) and curved.measured <= mi.curvature + 1e-12
