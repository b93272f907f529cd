<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of every topic of the VIL runtime, loaded by each process at start.
  Each topic has a data_writer and a data_reader profile named after the topic;
  a process refuses to start if a profile it needs is missing.
  All topics are RELIABLE: the stack runs on one host or a vehicle LAN, and
  lockstep runs must lose nothing. Deadlines are the nominal period plus
  margin; they are wall-clock bounds, meaningful in real-time mode.
  The "recorder" reader profile (KEEP_ALL, VOLATILE, no deadline) matches
  every writer, so a recording keeps every sample; "recorder/<topic>"
  profiles (TRANSIENT_LOCAL) take precedence for the topics whose writers keep
  history, so a recorder that joins late still gets it.
  Every writer sends an RTPS heartbeat every 100 ms (control/command every
  20 ms) instead of Fast DDS's default 3 s, so that a lost sample is
  repaired before the next one replaces it in a KEEP_LAST history: neither a
  reader nor the recording loses it (drill dds_loss_30).
  No writer piggybacks a heartbeat on its samples: every reader would answer
  each sample with an ACKNACK, one more message (and thread wake-up) per
  sample; the periodic heartbeats above still repair
  losses. A 60 s lockstep run used 5-16 % less CPU without them (three pairs).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Transports, chosen per process by runtime.transport (or - -transport):
         default: Fast DDS's built-in shared memory and UDPv4 (one host or a LAN);
         shm: shared memory only (every process on one host; nothing leaves it);
         udp: UDPv4 only (processes on several computers, or in network namespaces). -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vil_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>vil_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="participant">
      <rtps>
        <name>vil</name>
      </rtps>
    </participant>
    <participant profile_name="participant/shm">
      <rtps>
        <name>vil</name>
        <userTransports><transport_id>vil_shm</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <participant profile_name="participant/udp">
      <rtps>
        <name>vil</name>
        <userTransports><transport_id>vil_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <!-- clock/tick: lockstep tick: late joiners must still see the start-up tick 0.
         The depth keeps every tick for a process that skips ticks (the
         recorder works on one in a hundred) and falls behind in receiving them. -->
    <data_writer profile_name="clock/tick">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>128</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="clock/tick">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>128</depth></historyQos></topic>
    </data_reader>
    <!-- clock/ack: one ack per process per tick; depth covers every process of a run.
         TRANSIENT_LOCAL for the start-up handshake: a process acknowledges tick 0
         once its writers have matched their readers, but a reader may match the
         writer only later, and DDS promises a VOLATILE reader nothing written
         before that (like clock/tick's tick 0). -->
    <data_writer profile_name="clock/ack">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="clock/ack">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_reader>
    <!-- localization: dGPS pose at 10 Hz; a 250 ms deadline flags a stalled twin -->
    <data_writer profile_name="localization">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="localization">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    </data_reader>
    <!-- world/vehicles: surrounding vehicles at 10 Hz; only the newest matters -->
    <data_writer profile_name="world/vehicles">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="world/vehicles">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
    </data_reader>
    <!-- map/route: the route's geometry, once; kept for a reader that joins later -->
    <data_writer profile_name="map/route">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="map/route">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
    <!-- spat: SPaT at 10 Hz -->
    <data_writer profile_name="spat">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="spat">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
    </data_reader>
    <!-- spat/actual: DSRC feed; a 1 s deadline is the stale-feed bound -->
    <data_writer profile_name="spat/actual">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="spat/actual">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    </data_reader>
    <!-- plan/trajectory: 1 Hz plan; a late joiner gets the current plan -->
    <data_writer profile_name="plan/trajectory">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <deadline><period><sec>2</sec><nanosec>500000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="plan/trajectory">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <deadline><period><sec>2</sec><nanosec>500000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
    <!-- plan/lane_decision: published on change and with every plan -->
    <data_writer profile_name="plan/lane_decision">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="plan/lane_decision">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
    <!-- control/command: 20 Hz MPC output; deadline and liveliness feed the fail-safe -->
    <data_writer profile_name="control/command">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>150000000</nanosec></period></deadline>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>125000000</nanosec></announcement_period></liveliness>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
        <!-- A lost command is repaired within one heartbeat period: well inside the
             actuator unit's 0.2 s command timeout (drill dds_loss_30). The default, 3 s, is not. -->
        <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="control/command">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>150000000</nanosec></period></deadline>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    </data_reader>
    <!-- vehicle/state: 100 Hz sensor state from CAN -->
    <data_writer profile_name="vehicle/state">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="vehicle/state">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
    </data_reader>
    <!-- energy/measurement: 10 Hz energy; every sample counts for the totals -->
    <data_writer profile_name="energy/measurement">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="energy/measurement">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_reader>
    <!-- actuator/status: state machine status; a late joiner sees the current state -->
    <data_writer profile_name="actuator/status">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <deadline><period><sec>1</sec><nanosec>500000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="actuator/status">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <deadline><period><sec>1</sec><nanosec>500000000</nanosec></period></deadline>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
    <!-- health/heartbeat: 1 Hz per process; depth covers every process of a run -->
    <data_writer profile_name="health/heartbeat">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>3</sec><nanosec>0</nanosec></period></deadline>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>750000000</nanosec></announcement_period></liveliness>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="health/heartbeat">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <deadline><period><sec>3</sec><nanosec>0</nanosec></period></deadline>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_reader>
    <!-- fault/injection: drill requests; rare, none may be lost -->
    <data_writer profile_name="fault/injection">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="fault/injection">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    </data_reader>
    <!-- operator/request: engage, disengage, reset; rare, none may be lost -->
    <data_writer profile_name="operator/request">
        <qos>
          <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="operator/request">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_reader>
    <data_reader profile_name="recorder">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_reader>
    <data_reader profile_name="recorder/clock/ack">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_reader>
    <data_reader profile_name="recorder/clock/tick">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_reader>
    <data_reader profile_name="recorder/plan/trajectory">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_reader>
    <data_reader profile_name="recorder/plan/lane_decision">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_reader>
    <data_reader profile_name="recorder/actuator/status">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
        </qos>
        <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
