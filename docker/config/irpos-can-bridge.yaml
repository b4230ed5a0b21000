# irpos-can-bridge in the container (docker/compose.yaml). Only what differs from the defaults;
# every key with its meaning: can_bridge/irpos-can-bridge.yaml. Host networking gives the
# container the host's CAN interfaces (`ip link add dev vcan0 type vcan` for a virtual bus).
can:
  interface: can0

dds:
  domain_id: 0        # the service's domain
  udp_only: true      # see irpos.yaml
