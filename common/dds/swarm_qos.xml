<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of the swarmsearch DDS system (DESIGN.md sec. 3), Fast DDS 2.9 XML profiles.

  The executables load this file at start-up unless FASTRTPS_DEFAULT_PROFILES_FILE is
  set; then Fast DDS loads that file instead and it must define every profile below
  (copy this file and edit it). SWARM_QOS_FILE names another copy of this file.

  swarm_step_*   the lock-step path (sensor, share, relay, command, telemetry):
                 RELIABLE, VOLATILE, deep KEEP_LAST (never blocks a writer; the
                 protocol has at most one sample per agent and step in flight), short
                 heartbeat so a lost fragment is repaired in ~50 ms, not 3 s.
  swarm_state_*  mission and status: RELIABLE, TRANSIENT_LOCAL, so agents started
                 late (or restarted) get the mission and the world gets their READY.
  swarm_truth_*  ground truth for observers: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 16
                 (a reader that matches while the first steps are written still gets
                 them; the option wait-observers of swarm-world waits for N readers before step 0).

  Bounds (docs/DDS.md, "Bad input"): every reader has PREALLOCATED history memory and
  resource limits. Its payloads are the type's payload size, which swarmsearch sets from
  the mission (common/dds/wire_check.hpp, max_cdr_size): a larger sample is dropped
  before it is reassembled, and a reader holds at most max_samples of them, so no writer
  can make a reader allocate more than max_samples x that size. allocated_samples 1: only
  one payload is allocated up front. Writers write only this process's own samples and
  keep DYNAMIC_REUSABLE memory.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="swarm_participant">
      <rtps>
        <!-- Remote participants this one keeps (discovery data, proxies) and endpoints per
             remote participant: a flood of fake participants or endpoints stops here
             (docs/DDS.md, "Bounds"). 128 agents + their in-lease replacements + world,
             observers and other missions on the domain; a world has N + 4 writers. -->
        <allocation>
          <total_participants><initial>8</initial><maximum>320</maximum><increment>8</increment></total_participants>
          <total_readers><initial>8</initial><maximum>64</maximum><increment>8</increment></total_readers>
          <total_writers><initial>8</initial><maximum>320</maximum><increment>8</increment></total_writers>
        </allocation>
        <builtin>
          <discovery_config>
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
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <!-- At most this many remote writers matched (N <= 128 agents, a replacement of each
           within its lease, slack): more are refused, not allocated. -->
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
      </qos>
      <!-- At most this many remote writers matched (N <= 128 agents, a replacement of each
           within its lease, slack): more are refused, not allocated. -->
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
      </qos>
      <!-- The world's one writer (and a restarted world's). -->
      <matchedPublishersAllocation><initial>1</initial><maximum>8</maximum><increment>1</increment></matchedPublishersAllocation>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
