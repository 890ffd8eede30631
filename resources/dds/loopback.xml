<?xml version="1.0" encoding="UTF-8" ?>
<!-- APSCR's default Cyclone DDS configuration: loopback only, no multicast, unicast
     discovery on 127.0.0.1. Every APSCR program uses it unless CYCLONEDDS_URI or
     --dds-config names another. Nothing leaves this machine. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- enough for the robot, several stations, tools and the tests of one ctest run -->
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
