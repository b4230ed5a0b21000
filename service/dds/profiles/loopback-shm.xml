<?xml version="1.0" encoding="UTF-8"?>
<!-- One host, lowest latency: Fast DDS's built-in transports (shared memory for data between
     processes on this host, UDPv4 for discovery), unicast discovery to 127.0.0.1 (lo has no
     multicast here). Readers on other hosts or in containers without a shared /dev/shm still
     get the data over UDP. Used by irpos-latency-bench (transport shm). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="irpos_loopback_shm" is_default_profile="true"><rtps>
    <builtin><initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>
    </initialPeersList></builtin>
  </rtps></participant>
</profiles></dds>
