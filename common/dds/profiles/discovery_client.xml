<?xml version="1.0" encoding="UTF-8" ?>
<!--
  discovery_client.xml: swarmsearch QoS over UDPv4 with Fast DDS Discovery Server
  (Fast DDS 2.9): no multicast needed. Every participant is a discovery CLIENT of one
  server, started with

    fastdds discovery -i 0 -l SERVER_IP -p 11811          (Debian package fastdds-tools)

  and the swarm processes with

    FASTRTPS_DEFAULT_PROFILES_FILE=/path/to/discovery_client.xml swarm-world ...

  EDIT the server address and port below (SWARM_DISCOVERY_SERVER marks them; the tests
  substitute them with sed). Fast DDS 2.9 does not expand environment variables in
  XML files. The RemoteServer prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 is the one
  `fastdds discovery -i 0` uses (byte 2 = the server id).

  Alternative without editing: use udp.xml and set ROS_DISCOVERY_SERVER=SERVER_IP:PORT
  (";"-separated list, position = server id); Fast DDS 2.9 then turns every SIMPLE
  participant into a CLIENT of those servers.

  The file defines every profile name of swarm_qos.xml with the same QoS (Fast DDS
  loads it instead of swarm_qos.xml), UDPv4 only, shared memory and data sharing off.
  With a discovery server the domain id still selects the user-traffic ports, but
  the server mediates all domains: use one server (port) per concurrent mission.
  See docs/DEPLOYMENT.md.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_udpv4</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>65500</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarm_participant">
      <rtps>
        <!-- As swarm_qos.xml: remote participants and endpoints per participant bounded. -->
        <allocation>
          <total_participants><initial>8</initial><maximum>320</maximum><increment>8</increment></total_participants>
          <total_readers><initial>8</initial><maximum>64</maximum><increment>8</increment></total_readers>
          <total_writers><initial>8</initial><maximum>320</maximum><increment>8</increment></total_writers>
        </allocation>
        <userTransports><transport_id>swarm_udpv4</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address><!-- SWARM_DISCOVERY_SERVER address -->
                      <port>11811</port><!-- SWARM_DISCOVERY_SERVER port -->
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- How often a client pings the server until it answers. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>6</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>1</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="swarm_step_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="swarm_step_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <matchedPublishersAllocation><initial>4</initial><maximum>320</maximum><increment>4</increment></matchedPublishersAllocation>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="swarm_state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="swarm_state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <matchedPublishersAllocation><initial>4</initial><maximum>320</maximum><increment>4</increment></matchedPublishersAllocation>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="swarm_truth_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="swarm_truth_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <matchedPublishersAllocation><initial>1</initial><maximum>8</maximum><increment>1</increment></matchedPublishersAllocation>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
