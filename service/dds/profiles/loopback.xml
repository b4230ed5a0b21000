<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback only: UDPv4 on 127.0.0.1, no shared memory, unicast discovery to 127.0.0.1
     (lo has no multicast here). For irpos-service --xml-profiles on a host (or CI) where only
     loopback carries DDS traffic; used by tests/system and irpos-latency-bench. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor><transport_id>udp_lo</transport_id><type>UDPv4</type>
    <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
  </transport_descriptor></transport_descriptors>
  <participant profile_name="irpos_loopback" is_default_profile="true"><rtps>
    <userTransports><transport_id>udp_lo</transport_id></userTransports>
    <useBuiltinTransports>false</useBuiltinTransports>
    <builtin><initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator>
    </initialPeersList></builtin>
  </rtps></participant>
</profiles></dds>
