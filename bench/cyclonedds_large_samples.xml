<!-- bench/cyclonedds_large_samples.xml: dds_loopback.hpp's loopback-only configuration (127.0.0.1,
     no multicast, localhost the only peer) tuned for point clouds of megabytes, for
     ros2_loopback_bench (docs/performance.md, "ROS 2 over loopback"). Cyclone's defaults cut a
     3.7 MB VGA PointCloud2 into ~2 800 fragments of 1 344 bytes, let a writer have only 500 kB
     unacknowledged, and take the kernel's 208 kB receive buffer; here: 64 kB datagrams (no IP
     fragmentation on loopback, whose MTU is 64 kB), 32 MB unacknowledged, 4 MB socket buffers
     (net.core.rmem_max / wmem_max must allow it). Use it as CYCLONEDDS_URI=file://... or a ros2
     stage's cyclonedds_config. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="4MB"/>
      <Watermarks><WhcHigh>32MB</WhcHigh></Watermarks>
    </Internal>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
