<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.9 profiles for Vertebra services: this host only.
  Transports: shared memory, plus UDPv4 bound to the loopback interface
  (interfaceWhiteList 127.0.0.1). Built-in transports are disabled, so no
  traffic leaves the machine. Discovery runs over SHM and over UDP unicast to
  127.0.0.1 (initial peer), which works where loopback has no multicast.
  The domain id is not set here: vertebra::service::NodeOptions::domain_id
  (or the tools' domain flag) chooses it.
  Load with NodeOptions::profiles_file; the participant profile is
  "vertebra_loopback" (the built-in QoS of Node without a file is equivalent).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vertebra_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>vertebra_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- Initial peer 127.0.0.1 reaches the discovery ports of participant
             ids 0..maxInitialPeersRange-1 (default 4). A participant with a
             higher id that no lower one contacts is never discovered, e.g. a
             server started after eight clients: allow 32 per host. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- is_default_profile: a ROS 2 node that loads this file with
         FASTRTPS_DEFAULT_PROFILES_FILE gets these transports (README, "ROS 2"). -->
    <participant profile_name="vertebra_loopback" is_default_profile="true">
      <rtps>
        <name>vertebra</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vertebra_shm</transport_id>
          <transport_id>vertebra_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <discovery_config>
            <!-- A crashed peer is forgotten after 1.5 s (default 20 s), so a
                 server cancels a dead client's plan and frees its worker
                 within 2 s; liveliness is announced every 0.25 s (6 per lease:
                 a peer is dropped only if 6 announcements in a row are late). -->
            <leaseDuration>
              <sec>1</sec>
              <nanosec>500000000</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!--
      UDPv4 loopback only. Use it when a server process may crash and restart
      while its clients keep running: in Fast DDS 2.9.1 a restarted process that
      reuses a crashed one's shared-memory port can stay unreachable over SHM
      from peers that were already running (eProsima/Fast-DDS#4728, fixed after 2.9).
    -->
    <participant profile_name="vertebra_udp_loopback">
      <rtps>
        <name>vertebra</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vertebra_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <discovery_config>
            <!-- A crashed peer is forgotten after 1.5 s (default 20 s), so a
                 server cancels a dead client's plan and frees its worker
                 within 2 s; liveliness is announced every 0.25 s (6 per lease:
                 a peer is dropped only if 6 announcements in a row are late). -->
            <leaseDuration>
              <sec>1</sec>
              <nanosec>500000000</nanosec>
            </leaseDuration>
            <leaseAnnouncement>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
