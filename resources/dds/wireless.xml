<?xml version="1.0" encoding="UTF-8" ?>
<!-- APSCR's Cyclone DDS configuration for the robot's wireless link: one named interface,
     unicast discovery with the other side's address, multicast off, socket buffers sized for
     the camera frames (76 kB each, 10-30 a second). The same file serves the robot and the
     station; each names its own interface and the other's address in the environment:

       APSCR_DDS_INTERFACE   this machine's interface on the link (e.g. wlan0, wlp2s0)
       APSCR_DDS_PEER        the other side's address (the station's on the robot, the
                             robot's on the station)

     For more stations, add a <Peer address="..."/> line per station on the robot. Check the
     result before a shift with `apscr network --dds-config wireless.xml` (robot_link/README.md,
     "A real network"). The kernel must allow the receive buffer: sysctl net.core.rmem_max
     of at least 4194304 (Cyclone refuses to start otherwise and says so). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${APSCR_DDS_INTERFACE}" multicast="false" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- A frame goes in a few large datagrams rather than many small ones. -->
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${APSCR_DDS_PEER}" />
      </Peers>
    </Discovery>
    <Internal>
      <!-- Room for a second of both cameras' frames while the receiver is busy (the kernel must
           allow it: net.core.rmem_max; APSCR_DDS_RECEIVE_BUFFER sets another, e.g. 8MB). -->
      <SocketReceiveBufferSize min="${APSCR_DDS_RECEIVE_BUFFER:-4MB}" />
    </Internal>
  </Domain>
</CycloneDDS>
