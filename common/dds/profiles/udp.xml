<?xml version="1.0" encoding="UTF-8" ?>
<!--
  udp.xml: swarmsearch QoS over UDPv4 only (Fast DDS 2.9). For processes that do not
  share one kernel's /dev/shm: containers, network namespaces, several hosts.

    FASTRTPS_DEFAULT_PROFILES_FILE=/path/to/udp.xml swarm-world ...   (and every agent)

  Fast DDS then loads this file instead of swarm_qos.xml, so it defines every profile
  name of swarm_qos.xml with the same QoS (keep them in step: the ctest
  netns.profiles checks the names), plus:
    - one user transport, UDPv4; the builtin transports (UDPv4 + shared memory) off;
    - data sharing OFF on every writer and reader;
    - discovery: SIMPLE (multicast 239.255.0.1, port 7400 + 250 * domain).
  Every process of a mission must use a UDP-only profile: a participant that offers
  shared memory to one that cannot reach the segment matches but loses samples.

  Interface allow-list: uncomment <interfaceWhiteList> below and list the local
  addresses Fast DDS may use (each process uses those of its own host that appear in
  the list; 127.0.0.1 must be listed to talk on loopback). Without it every interface
  is used and the locators of all of them are announced.
  See docs/DEPLOYMENT.md.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_udpv4</transport_id>
        <type>UDPv4</type>
        <!-- Largest samples (the maps) are fragmented at this size. -->
        <maxMessageSize>65500</maxMessageSize>
        <!-- SWARM_INTERFACE_ALLOW_LIST
        <interfaceWhiteList>
          <address>10.10.0.1</address>
          <address>10.10.0.2</address>
        </interfaceWhiteList>
        -->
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
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <!-- A killed process is noticed after the lease (default 20 s). -->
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
