# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""docs/INTERFACE.md and the code against neuroarm_ros/interface.py, the one declaration.

Topics, QoS, services and parameters of the nodes; the recorder's topics, the bag analysis'
topics, ``neuroarm run``'s nodes and overrides, the console scripts.
"""

from __future__ import annotations

import importlib
import json
from pathlib import Path
import re
import subprocess
import sys

import pytest
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

from neuroarm_ros import interface
from neuroarm_ros.model import load_arm
from neuroarm_ros.nodes.bag_recorder import GRAPH_TOPICS

ROOT = Path(__file__).resolve().parents[1]
INTERFACE = ROOT / 'docs' / 'INTERFACE.md'
CLASSES = tuple(getattr(importlib.import_module(n.module), n.cls)
                for n in interface.GRAPH_NODES)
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


def _kind_text(kind: interface.QosKind) -> str:
    return (f'{"reliable" if kind.reliable else "best effort"}, '
            f'{"transient local" if kind.latched else "volatile"}, depth {kind.depth}')


def _from_text(publishers: tuple[str, ...]) -> str:
    return 'every node' if set(publishers) == set(interface.NODE_NAMES) else \
        ', '.join(sorted(publishers))


def test_topic_table_is_interface_py():
    """Row by row, in order: name, type, publishing nodes and QoS of interface.TOPICS."""
    rows = _table('## Topics')
    assert [row[0] for row in rows] == [t.name for t in interface.TOPICS]
    for row, topic in zip(rows, interface.TOPICS):
        name, kind, source, qos, _ = row
        assert kind == topic.type, name
        assert source == _from_text(topic.publishers), name
        assert qos == _kind_text(interface.qos_kind(topic.qos)), name
    text = ' '.join(INTERFACE.read_text().split())
    needs, uses = re.search(r'`neuroarm analyze` needs (.*?), and uses (.*?) when', text).groups()
    by_use = {use: {t.name for t in interface.TOPICS if t.analysis == use}
              for use in (interface.ANALYSIS_REQUIRED, interface.ANALYSIS_OPTIONAL)}
    assert set(re.findall(r'`(\w+)`', needs)) == by_use[interface.ANALYSIS_REQUIRED]
    assert set(re.findall(r'`(\w+)`', uses)) == by_use[interface.ANALYSIS_OPTIONAL]
    assert 'All topics are recorded' in text and all(t.recorded for t in interface.TOPICS)


def test_nodes_publish_what_interface_py_declares(nodes):
    """Every publisher of the four nodes is a table topic of its type, QoS and publishers."""
    from neuroarm_ros.nodes.qos import PROFILES
    published: dict[str, set[str]] = {}
    for name, node in nodes.items():
        for pub in node.publishers:
            if pub.topic_name in INFRASTRUCTURE_TOPICS:
                continue
            rel = pub.topic_name.lstrip('/')
            topic = interface.topic(rel)
            kind = pub.msg_type.__module__.split('.')[0] + '/msg/' + pub.msg_type.__name__
            assert kind == topic.type, rel
            assert pub.qos_profile == PROFILES[topic.qos], rel
            assert _qos_text(pub.qos_profile) == _kind_text(interface.qos_kind(topic.qos))
            published.setdefault(rel, set()).add(name)
    assert published == {t.name: set(t.publishers) for t in interface.TOPICS}


def test_topic_table_is_the_recorders(nodes):
    rows = _table('## Topics')
    assert {row[0]: row[1] for row in rows} == {t: k for t, (k, _) in GRAPH_TOPICS.items()}
    assert GRAPH_TOPICS['goal'][1] == 'latched' and GRAPH_TOPICS['clock'][1] == 'best_effort'
    assert {k for _, k in GRAPH_TOPICS.values()} == {'latched', 'best_effort', 'reliable'}


def test_analysis_and_synthetic_bags_read_the_table():
    from neuroarm_ros.bag import analysis, synthetic
    assert analysis.EXPECTED_TOPICS == {
        'goal': 'geometry_msgs/msg/PointStamped', 'hand': 'geometry_msgs/msg/PointStamped',
        'joint_states': 'sensor_msgs/msg/JointState',
        'muscle_states': 'sensor_msgs/msg/JointState'}
    assert set(analysis.OPTIONAL_TOPICS) == {
        'arm_markers', 'posture_state', 'torque_command', 'motor_command', 'motoneuron_state'}
    every = {t.name: t.type for t in interface.TOPICS}
    assert {**analysis.EXPECTED_TOPICS, **analysis.OPTIONAL_TOPICS}.items() <= every.items()
    assert synthetic._TYPES == {t: k for t, (k, _) in GRAPH_TOPICS.items()}


@pytest.mark.parametrize('module', ['neuroarm_ros.interface', 'neuroarm_ros.bag.analysis',
                                    'neuroarm_ros.bag.synthetic'])
def test_imports_no_rclpy(module):
    """The table, the analysis and the synthetic bags load without rclpy and the nodes."""
    code = (f'import sys, {module}; bad = [m for m in sys.modules if m.split(".")[0] == '
            '"rclpy" or m.startswith("neuroarm_ros.nodes")]; assert not bad, bad')
    proc = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_console_scripts_are_the_node_table():
    """setup.py (which cannot import the package) names every node's module as its script."""
    text = (ROOT / 'setup.py').read_text()
    scripts = dict(re.findall(r"'(\w+) = (neuroarm_ros\.[\w.]+):main'", text))
    for node in (*interface.GRAPH_NODES, interface.RECORDER_NODE):
        assert scripts.get(node.name) == node.module, node.name
    assert set(scripts) - {'neuroarm'} == {*interface.NODE_NAMES, interface.RECORDER}


def test_node_table_names_the_node_classes():
    for info, cls in zip(interface.GRAPH_NODES, CLASSES):
        assert cls.NAME == info.name
    from neuroarm_ros.nodes.bag_recorder import BagRecorder
    assert interface.RECORDER_NODE.cls == BagRecorder.__name__
    assert interface.NODE_NAMES[-1] == 'plant', 'the plant starts last'


def test_run_arguments_spell_the_table_overrides():
    """node_arguments spells run_overrides (which --in-process passes as Parameters)."""
    from neuroarm_ros.cli.run_plan import node_arguments, NODES, overrides, RECORDER, RunPlan
    assert NODES == interface.NODE_NAMES and RECORDER == interface.RECORDER
    plan = RunPlan('lockstep', '/arm2', None, (0.45, 0.2), None, 2.5, True, True, 'b1',
                   'warn', view=True)
    assert node_arguments(plan, 'plant') == [
        '--ros-args', '-r', '__ns:=/arm2', '-p', 'mode:=lockstep', '-p', 'duration:=2.5',
        '-p', 'start_subscribers:=5']
    assert node_arguments(plan, 'goal_publisher')[-2:] == ['-p', 'goal:=[0.45, 0.2]']
    assert node_arguments(plan, RECORDER)[-2:] == ['-p', 'bag:=b1']
    assert overrides(plan, 'plant') == {'mode': 'lockstep', 'duration': 2.5,
                                        'start_subscribers': 5}
    # the networks and the run's own monitor, without a recorder or a view
    assert node_arguments(plan._replace(record=False, view=False), 'plant')[-2:] == [
        '-p', 'start_subscribers:=3']
    assert interface.run_overrides('plant', mode='realtime', record=True) == {
        'mode': 'realtime', 'start_subscribers': 4}
    assert interface.run_overrides('plant', mode='realtime', monitor=False) == {
        'mode': 'realtime'}
    assert interface.run_overrides('posture_network', mode='realtime', record=True,
                                   duration=1.0) == {'mode': 'realtime'}


def test_a_params_file_counts_the_subscribers_besides_the_runs_own(tmp_path):
    """A --params file's plant.start_subscribers (networks and probes) gets the run's added."""
    from neuroarm_ros.cli.run_plan import overrides, RunPlan
    params = tmp_path / 'p.yaml'
    params.write_text('plant:\n  ros__parameters:\n    start_subscribers: 3\n')
    plan = RunPlan('lockstep', '/', str(params), (0.45, 0.2), None, None, False, True, 'b1',
                   'warn')
    assert overrides(plan, 'plant')['start_subscribers'] == 5     # 3, the recorder, the monitor
    assert overrides(plan._replace(record=False), 'plant')['start_subscribers'] == 4


def test_readme_names_only_graph_topics():
    """README.md has no topic table; the topics its commands name are graph topics."""
    text = (ROOT / 'README.md').read_text()
    named = set(re.findall(r'inspect (?:echo|hz|info) /?(\w+)', text))
    named |= set(re.findall(r"probe\(\w+, '/?(\w+)'", text))
    assert named, 'the README names no topic any more: drop or adapt this test'
    assert named <= {t.name for t in interface.TOPICS}
    assert '| topic |' not in text, 'a topic table in the README: hold it to interface.py'


def test_services_of_the_plant(nodes):
    names = {s.srv_name.lstrip('/') for s in nodes['plant'].services}
    text = INTERFACE.read_text()
    for service, kind in (('reset', 'std_srvs/srv/Trigger'), ('pause', 'std_srvs/srv/SetBool')):
        assert service in names
        assert f'`{service}` ({kind}' in text


def _assert_documented(text: str, value, where) -> None:
    """``text``, a default of a parameter table, spells ``value``."""
    text = text.strip("'")
    if isinstance(value, bool):
        assert text == str(value).lower(), where
    elif isinstance(value, (int, float)):
        assert float(text) == value, where
    elif isinstance(value, str):
        assert text == value, where
    else:
        assert text == json.dumps(list(value)), where


def test_parameter_table_is_what_the_nodes_declare(nodes):
    rows = _table('## Parameters')
    documented: dict[str, dict[str, str]] = {}
    for node, names, default, *_ in rows:
        for name in re.findall(r'[a-z_]+', names):
            documented.setdefault(node, {})[name] = default
    common = documented.pop('all')
    assert set(documented) <= set(interface.NODE_NAMES), 'a parameter of an unknown node'
    for name, node in nodes.items():
        declared = {k: v.value for k, v in node._parameters.items()
                    if k not in INFRASTRUCTURE_PARAMS}
        want = {**common, **documented.get(name, {})}
        assert set(declared) == set(want), name
        for key, value in declared.items():
            _assert_documented(want[key], value, (name, key))


def test_recorder_parameter_table_is_what_it_declares(ros_context, tmp_path):
    """The recorder's table: its ParamSpecs in order, each default as declared (nodes.yaml)."""
    from rclpy.parameter import Parameter

    from neuroarm_ros.nodes.bag_recorder import BagRecorder
    from neuroarm_ros.nodes.params import node_defaults
    rows = _table('### The recorder')
    assert [row[0] for row in rows] == [spec.name for spec in BagRecorder.PARAMS]
    defaults = node_defaults(interface.RECORDER)
    # a bag of its own (the default is a new directory below the working directory)
    node = BagRecorder(context=ros_context,
                       parameter_overrides=[Parameter('bag', value=str(tmp_path / 'b'))])
    try:
        declared = {k: v.value for k, v in node._parameters.items()
                    if k not in INFRASTRUCTURE_PARAMS}
        assert set(declared) == {row[0] for row in rows}
        for name, default, *_ in rows:
            _assert_documented(default, defaults[name], name)
            if name != 'bag':
                _assert_documented(default, declared[name], name)
    finally:
        node.close()
        node.destroy_node()


def test_foxglove_layout_uses_topics_that_exist():
    from neuroarm_ros.view.foxglove_server import HAND_SPEED_TOPIC
    layout = json.loads((ROOT / 'docs' / 'foxglove_layout.json').read_text())
    used = set(re.findall(r'"(/[a-z_/]+)[."]', json.dumps(layout['configById'])))
    known = {'/' + t.name for t in interface.TOPICS} | {HAND_SPEED_TOPIC}
    assert {'/arm_markers', '/joint_states', '/muscle_states', '/diagnostics',
            HAND_SPEED_TOPIC} <= used
    assert used - {'/goal_pose', '/clicked_point'} <= known
    assert set(layout['configById']) >= {'3D!arm', 'Plot!q', 'Plot!speed', 'Plot!activations'}
