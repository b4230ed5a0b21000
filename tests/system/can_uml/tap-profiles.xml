<?xml version="1.0" encoding="UTF-8"?>
<!-- The TAP link of tests/system/can_uml/soak_tap.sh only: UDPv4 on the soak's private
     network namespace, 10.213.0.1 (tap0, the host side: irpos-service) and 10.213.0.2 (vec0
     inside user-mode-linux: irpos-can-bridge). Each participant keeps the one whitelisted address
     that is its own (Fast DDS ignores whitelisted addresses no local interface has), so DDS goes
     over the TAP device and nowhere else, loopback included; no shared memory (two kernels);
     unicast discovery to both ends, since nothing here relies on multicast. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor><transport_id>udp_tap</transport_id><type>UDPv4</type>
    <interfaceWhiteList><address>10.213.0.1</address><address>10.213.0.2</address></interfaceWhiteList>
  </transport_descriptor></transport_descriptors>
  <participant profile_name="irpos_soak_tap" is_default_profile="true"><rtps>
    <userTransports><transport_id>udp_tap</transport_id></userTransports>
    <useBuiltinTransports>false</useBuiltinTransports>
    <builtin><initialPeersList>
      <locator><udpv4><address>10.213.0.1</address></udpv4></locator>
      <locator><udpv4><address>10.213.0.2</address></udpv4></locator>
    </initialPeersList></builtin>
  </rtps></participant>
</profiles></dds>
