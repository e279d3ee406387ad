# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""An unknown parameter name is refused with one line naming the known ones, exit 2."""

from __future__ import annotations

import pytest
from rclpy.parameter import Parameter

from neuroarm_ros.cli.main import main
from neuroarm_ros.nodes.common import StartupError

__all__: list[str] = []


@pytest.mark.parametrize('text, where, who', [
    ('plant:\n  ros__parameters:\n    no_such_param: 1\n', "section 'plant'",
     'plant has: body_config, catch_up_window, command_timeout, duration'),
    ('/**:\n  ros__parameters:\n    no_such_param: 1\n', "section '/**'",
     'no node of the graph has it'),
    ('bag_recorder:\n  ros__parameters:\n    no_such_param: 1\n', "section 'bag_recorder'",
     'bag_recorder has: all_topics, bag, body_config, compression'),
])
def test_run_refuses_an_unknown_name_before_starting(tmp_path, capsys, text, where, who):
    params = tmp_path / 'p.yaml'
    params.write_text(text)
    assert main(['run', '--params', str(params), '--no-record']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert f"unknown parameter 'no_such_param' in {where}; {who}" in err[0]


def test_known_names_pass(tmp_path):
    from neuroarm_ros.cli.run_plan import check_params_file
    params = tmp_path / 'p.yaml'
    params.write_text('plant:\n  ros__parameters:\n    duration: 2.0\n'
                      'bag_recorder:\n  ros__parameters:\n    storage: mcap\n'
                      '    mode: lockstep\n')
    assert check_params_file(str(params)) == {}


def test_a_node_refuses_an_unknown_override(ros_context):
    """Started alone (ros2 run, a launch file), the node itself refuses the name."""
    from neuroarm_ros.nodes.motoneuron_network import MotoneuronNetwork
    with pytest.raises(StartupError, match=r"unknown parameter 'no_such_param'; "
                       r'motoneuron_network has: body_config, mode, network_config'):
        MotoneuronNetwork(None, context=ros_context,
                          parameter_overrides=[Parameter('no_such_param', value=1)])
