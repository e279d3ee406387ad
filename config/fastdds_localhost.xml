<?xml version="1.0" encoding="UTF-8"?>
<!--
  Copyright 2026 The neuroarm_ros authors
  SPDX-License-Identifier: Apache-2.0

  Fast DDS profile of `neuroarm ... (network localhost)`: nothing from another host gets in.
  Loaded by Fast DDS 2.14 (the PyPI wheel) from FASTRTPS_DEFAULT_PROFILES_FILE, with
  ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT so that rmw_fastrtps adds no transport of its
  own (with LOCALHOST it appends an unrestricted UDPv4 transport, whose sockets bind to
  0.0.0.0 and to every interface address). neuroarm_ros.network sets both.

  Transports: UDPv4 bound to the loopback interface only (interfaceWhiteList 127.0.0.1:
  every input and output socket, discovery included, binds 127.0.0.1) and shared memory;
  useBuiltinTransports false, so no default UDPv4 transport on all interfaces.
  Discovery: one metatraffic unicast locator on 127.0.0.1 (which also stops Fast DDS from
  adding the multicast locator 239.255.0.1, whose socket would bind 0.0.0.0) and 127.0.0.1
  as the initial peer, tried for participant ids 0..31 (maxInitialPeersRange, as rmw_fastrtps
  uses for LOCALHOST): up to 32 ROS processes a domain on this machine.
  Measured with `ss -ulpn`: test/test_network_boundary.py.
  A new participant announces itself 10 times 20 ms apart (Fast DDS's default: 5 times
  100 ms apart), then every 250 ms: the nodes of a run, made within some 100 ms of each
  other, find each other in tens of milliseconds, not in a few hundred.
  Writers: a reliable writer asks its readers to acknowledge what they have not yet by a
  heartbeat every 100 ms (Fast DDS's default: 3 s). The plant's start gate waits for its
  subscribers to acknowledge tick 0, and a node at its end for its last messages to be
  acknowledged (nodes.common.flush): each waits for the next heartbeat, on loopback and
  shared memory where an acknowledgement takes under a millisecond. With 3 s a node's last
  messages kept it waiting up to 2 s (its limit). Heartbeats go only while something is
  unacknowledged, which at 200 Hz is always: 50 ms took an arm 2-3 % of a core more
  (`neuroarm bench graph`, realtime, two interleaved pairs) for some 25 ms less at the
  start gate and at the flush. The plant's joint_states writer alone asks every 50 ms
  (rmw_fastrtps gives a writer the profile named as its topic, in the root namespace): the
  start gate waits for its acknowledgement of tick 0.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>neuroarm_loopback_udpv4</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>neuroarm_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="neuroarm_localhost" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>neuroarm_loopback_udpv4</transport_id>
          <transport_id>neuroarm_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <initialAnnouncements>
              <count>10</count>
              <period>
                <sec>0</sec>
                <nanosec>20000000</nanosec>
              </period>
            </initialAnnouncements>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="neuroarm_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="/joint_states">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
