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

  Crashed peers: a process killed with SIGKILL leaves its shared-memory
  ports (/dev/shm/fastrtps_port<P>, with an unlocked lock file <P>_el) and
  its message segment (fastrtps_<16 hex digits>, segment_size below) behind.
  A later process that takes the same participant id makes Fast DDS 2.9
  replace the port's segment without telling the live peers that still
  write into the old one (eProsima/Fast-DDS#4728, fixed after 2.9): over
  SHM they reach the newcomer 2-4 s late or never. This profile keeps SHM;
  vertebra::service::Node (every Vertebra server, client and tool) does not
  let Fast DDS choose the id: it takes the lowest id whose ports are free,
  closed normally, or left by a crash that no live process still maps (from
  the flock() state of the _el files and /proc/<pid>/maps), and removes the
  crashed processes' message segments once nobody maps them
  (include/vertebra/service/node.h, ScanShmParticipantIds). A non-Vertebra
  process that loads this profile (a ROS 2 node) gets Fast DDS's own id
  choice; use "vertebra_udp_loopback" there if its peers may crash.
  Measured: 20 clients killed mid-request in a row, a new client answered
  after each within 0.37-1.33 s, median 0.55 s (13 runs; robustness_test.cpp,
  KillNine...); with Fast DDS's choice the rounds that reuse a crashed
  client's id took 1.8-3.8 s.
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
      UDPv4 loopback only: no shared-memory files at all. For peers that do
      not choose their participant id as vertebra::service::Node does (e.g. a
      ROS 2 node) when processes may crash and restart: in Fast DDS 2.9.1 a
      process that reuses a crashed one's shared-memory port can stay
      unreachable over SHM from peers that were already running
      (eProsima/Fast-DDS#4728, fixed after 2.9).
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
