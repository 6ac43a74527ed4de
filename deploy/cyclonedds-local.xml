<?xml version="1.0" encoding="UTF-8"?>
<!--
  truav: Cyclone DDS 0.10 configuration for one isolated machine (the default).

  - Loopback only, no multicast: nothing leaves the host and no other machine's DDS traffic is
    seen. Discovery is unicast SPDP to 127.0.0.1 on the ports of participant indices
    0..MaxAutoParticipantIndex.
  - Cyclone uses one participant index per process and domain: 64 indices leave room for the
    learner, 32+ actors, the launcher and several monitors on one host.
  - Loopback's MTU is 64 KiB, so messages are allowed up to ~64 KB and fragments of 60000 B: a
    trajectory segment of 200 steps (~29 KB of doubles) travels in one datagram, a policy weights sample
    (~100 KB) in two fragments instead of ~75 of the default 1344 B.
  - Runs are separated by the domain id (ports) and the run tag (topic names); see common/dds.

  Used when CYCLONEDDS_URI is unset (truav::dds::UseDefaultConfigIfUnset); to override, export
  CYCLONEDDS_URI=file:///path/to/other.xml. Cyclone logs configuration errors on stderr and
  refuses to create the domain, so a typo here makes every truav process fail at start.
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65000B</MaxMessageSize>
      <MaxRexmitMessageSize>65000B</MaxRexmitMessageSize>
      <FragmentSize>60000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- A killed process is noticed after this long (default 10 s). -->
      <LeaseDuration>5s</LeaseDuration>
    </Discovery>
    <Internal>
      <!-- Request large socket buffers (granted up to net.core.rmem_max / wmem_max) so bursts of
           segments from many actors are not dropped by the kernel; never fail if not granted. -->
      <SocketReceiveBufferSize min="default" max="4MB"/>
      <SocketSendBufferSize min="default" max="2MB"/>
      <Watermarks>
        <!-- Unacknowledged data a writer may hold before it blocks: ~20 weights samples or
             ~100 segments. -->
        <WhcHigh>2MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
