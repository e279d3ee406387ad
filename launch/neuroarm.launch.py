# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Launch the arm graph with ``ros2 launch neuroarm_ros neuroarm.launch.py`` (full ROS install).

Arguments: ``mode`` (realtime | lockstep), ``namespace``, ``params`` (a ros__parameters
YAML; default the installed config/nodes.yaml), ``record`` (true | false: the bag recorder),
``network`` (localhost | subnet, the boundary of :mod:`neuroarm_ros.network`; default
localhost: loopback and shared memory only) and ``peers`` (comma-separated static peers,
subnet only). Without a ROS install use ``neuroarm run``, which starts the same nodes.
"""

from __future__ import annotations

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import (DeclareLaunchArgument, OpaqueFunction, SetEnvironmentVariable,
                            UnsetEnvironmentVariable)
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PythonExpression
from launch_ros.actions import Node

from neuroarm_ros import interface
from neuroarm_ros import network as net

__all__ = ['generate_launch_description']

#: The graph's nodes in start order, from the one declaration of the interface.
NODES = interface.NODE_NAMES


def _network_environment(context) -> list:
    """The environment of the chosen network mode, for every process launched after it."""
    mode = context.launch_configurations.get('network', 'localhost')
    peers = context.launch_configurations.get('peers', '')
    setting = net.Network(mode, net.parse_peers(peers) if peers else ())
    result = net.environment(setting)
    actions = []
    for key, value in result.changes.items():
        actions.append(UnsetEnvironmentVariable(key) if value is None
                       else SetEnvironmentVariable(key, value))
    for note in result.notes:
        print(f'neuroarm.launch.py: note: {note}')
    return actions


def generate_launch_description() -> LaunchDescription:
    """The four nodes of the graph and the recorder, one process each."""
    share = get_package_share_directory('neuroarm_ros')
    params = LaunchConfiguration('params')
    namespace = LaunchConfiguration('namespace')
    mode = {'mode': LaunchConfiguration('mode')}
    actions = [
        DeclareLaunchArgument('mode', default_value='realtime',
                              description='timing mode: realtime or lockstep'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the graph'),
        DeclareLaunchArgument('params',
                              default_value=os.path.join(share, 'config', 'nodes.yaml'),
                              description='ros__parameters YAML of the nodes'),
        DeclareLaunchArgument('record', default_value='true',
                              description='start the bag recorder'),
        DeclareLaunchArgument('network', default_value='localhost',
                              choices=list(net.MODES),
                              description='localhost: nothing from another host gets in; '
                              'subnet: reachable on the local network (SECURITY.md)'),
        DeclareLaunchArgument('peers', default_value='',
                              description='static peers ADDR,... (network:=subnet)'),
        OpaqueFunction(function=_network_environment),
    ]
    # the plant waits for the recorder as well, as with neuroarm run: no tick is lost to it
    waits = {'start_subscribers': PythonExpression(
        ['3 if "', LaunchConfiguration('record'), '".lower() == "true" else 2'])}
    for name in NODES:
        extra = [waits] if name == 'plant' else []
        actions.append(Node(package='neuroarm_ros', executable=name, name=name,
                            namespace=namespace, parameters=[params, mode, *extra],
                            output='screen'))
    recorder = interface.RECORDER
    actions.append(Node(package='neuroarm_ros', executable=recorder, name=recorder,
                        namespace=namespace, output='screen',
                        condition=IfCondition(LaunchConfiguration('record'))))
    return LaunchDescription(actions)
