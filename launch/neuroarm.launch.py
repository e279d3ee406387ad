# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Launch the arm graph with ``ros2 launch neuroarm_ros neuroarm.launch.py`` (full ROS install).

Arguments: ``mode`` (realtime | lockstep), ``namespace``, ``params`` (a ros__parameters
YAML; default the installed config/nodes.yaml), ``record`` (true | false: the bag recorder).
Without a ROS install use ``neuroarm run``, which starts the same nodes.
"""

from __future__ import annotations

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

__all__ = ['generate_launch_description']

NODES = ('posture_network', 'motoneuron_network', 'goal_publisher', 'plant')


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
    ]
    for name in NODES:
        actions.append(Node(package='neuroarm_ros', executable=name, name=name,
                            namespace=namespace, parameters=[params, mode],
                            output='screen'))
    actions.append(Node(package='neuroarm_ros', executable='bag_recorder', name='bag_recorder',
                        namespace=namespace, output='screen',
                        condition=IfCondition(LaunchConfiguration('record'))))
    return LaunchDescription(actions)
