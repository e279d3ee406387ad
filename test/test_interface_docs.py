# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""docs/INTERFACE.md against the code: topics, QoS, services and parameters of the nodes."""

from __future__ import annotations

import json
from pathlib import Path
import re

import pytest
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

from neuroarm_ros.model import load_arm
from neuroarm_ros.nodes.bag_recorder import GRAPH_TOPICS
from neuroarm_ros.nodes.goal_publisher import GoalPublisher
from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork
from neuroarm_ros.nodes.plant import Plant
from neuroarm_ros.nodes.posture_network import PostureNetwork

ROOT = Path(__file__).resolve().parents[1]
INTERFACE = ROOT / 'docs' / 'INTERFACE.md'
CLASSES = (Plant, PostureNetwork, MotoneuronNetwork, GoalPublisher)
#: What rclpy gives every node, not part of the graph's interface.
INFRASTRUCTURE_TOPICS = {'/rosout', '/parameter_events'}
INFRASTRUCTURE_PARAMS = {'use_sim_time', 'start_type_description_service'}


def _table(heading: str) -> list[list[str]]:
    """The rows of the first table after ``## heading``, cells stripped of backticks."""
    text = INTERFACE.read_text()
    start = text.index(f'\n{heading}\n')
    rows = []
    for line in text[start:].splitlines()[1:]:
        if line.startswith('|'):
            cells = [c.strip().strip('`') for c in line.strip('|').split('|')]
            if not set(''.join(cells)) <= set('-: '):
                rows.append(cells)
        elif rows:
            break
    return rows[1:]     # without the header


def _qos_text(qos) -> str:
    reliability = {ReliabilityPolicy.RELIABLE: 'reliable',
                   ReliabilityPolicy.BEST_EFFORT: 'best effort'}[qos.reliability]
    durability = {DurabilityPolicy.VOLATILE: 'volatile',
                  DurabilityPolicy.TRANSIENT_LOCAL: 'transient local'}[qos.durability]
    return f'{reliability}, {durability}, depth {qos.depth}'


@pytest.fixture(scope='module')
def arm():
    return load_arm()


@pytest.fixture
def nodes(ros_context, arm):
    made = [cls(arm, context=ros_context) for cls in CLASSES]
    yield {cls.NAME: node for cls, node in zip(CLASSES, made)}
    for node in made:
        node.destroy_node()


def test_topic_table_is_what_the_nodes_publish(nodes):
    published: dict[str, dict] = {}
    for name, node in nodes.items():
        for pub in node.publishers:
            if pub.topic_name in INFRASTRUCTURE_TOPICS:
                continue
            kind = pub.msg_type.__module__.split('.')[0] + '/msg/' + pub.msg_type.__name__
            entry = published.setdefault(pub.topic_name.lstrip('/'), {
                'type': kind, 'qos': _qos_text(pub.qos_profile), 'from': set()})
            assert entry['type'] == kind and entry['qos'] == _qos_text(pub.qos_profile)
            entry['from'].add(name)
    rows = _table('## Topics')
    documented = {row[0]: row for row in rows}
    assert len(documented) == len(rows), 'a topic is listed twice'
    assert set(documented) == set(published)
    for topic, (_, kind, source, qos, _) in documented.items():
        assert kind == published[topic]['type'], topic
        assert qos == published[topic]['qos'], topic
        expected = 'every node' if published[topic]['from'] == set(nodes) else \
            ', '.join(sorted(published[topic]['from']))
        assert source == expected, topic


def test_topic_table_is_the_recorders(nodes):
    rows = _table('## Topics')
    assert {row[0]: row[1] for row in rows} == {t: k for t, (k, _) in GRAPH_TOPICS.items()}


def test_services_of_the_plant(nodes):
    names = {s.srv_name.lstrip('/') for s in nodes['plant'].services}
    text = INTERFACE.read_text()
    for service, kind in (('reset', 'std_srvs/srv/Trigger'), ('pause', 'std_srvs/srv/SetBool')):
        assert service in names
        assert f'`{service}` ({kind}' in text


def test_parameter_table_is_what_the_nodes_declare(nodes):
    rows = _table('## Parameters')
    documented: dict[str, dict[str, str]] = {}
    for node, names, default, *_ in rows:
        for name in re.findall(r'[a-z_]+', names):
            documented.setdefault(node, {})[name] = default
    common = documented.pop('all')
    for name, node in nodes.items():
        declared = {k: v.value for k, v in node._parameters.items()
                    if k not in INFRASTRUCTURE_PARAMS}
        want = {**common, **documented.get(name, {})}
        assert set(declared) == set(want), name
        for key, value in declared.items():
            text = want[key].strip("'")
            if isinstance(value, bool):
                assert text == str(value).lower(), (name, key)
            elif isinstance(value, (int, float)):
                assert float(text) == value, (name, key)
            elif isinstance(value, str):
                assert text == value, (name, key)
            else:
                assert text == json.dumps(list(value)), (name, key)


def test_foxglove_layout_uses_topics_that_exist():
    from neuroarm_ros.view.foxglove_server import HAND_SPEED_TOPIC
    layout = json.loads((ROOT / 'docs' / 'foxglove_layout.json').read_text())
    used = set(re.findall(r'"(/[a-z_/]+)[."]', json.dumps(layout['configById'])))
    known = {'/' + t for t in GRAPH_TOPICS} | {HAND_SPEED_TOPIC}
    assert {'/arm_markers', '/joint_states', '/muscle_states', '/diagnostics',
            HAND_SPEED_TOPIC} <= used
    assert used - {'/goal_pose', '/clicked_point'} <= known
    assert set(layout['configById']) >= {'3D!arm', 'Plot!q', 'Plot!speed', 'Plot!activations'}
