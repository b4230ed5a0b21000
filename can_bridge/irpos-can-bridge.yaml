# irpos-can-bridge configuration: every key with its default. Flags override the file
# (irpos-can-bridge --help); every value is checked before anything opens (exit code 2).

can:
  interface: can0        # SocketCAN interface (vcan0 for a virtual bus)
  base_id: 0x300         # identifier of the position frame; +1 orientation, +2 quality, +3 status
  extended_ids: false    # 29-bit identifiers (base_id + 3 must then fit 29 bits, else 11)
  tx_pending_fixes: 4    # fixes kept while the TX queue is full (ENOBUFS); the oldest is dropped

bridge:
  max_rate_hz: 0         # at most this many fixes per second on CAN (newest wins); 0: every fix
  stale_timeout_ms: 100  # no fix for longer, or the publisher lost: status frames say STALE
                         # (100..10000; also the DDS deadline and liveliness lease requested)
  heartbeat_hz: 10       # status frame rate (1..100), sent with or without fixes

dds:                     # as irpos-service's dds section
  domain_id: 0           # DDS domain (ROS_DOMAIN_ID), 0..232
  namespace: irpos       # topics rt/[<vehicle>/]<namespace>/fix and .../can_status
  vehicle:               # vehicle name; empty: none
  udp_only: false        # UDPv4 only, no shared memory
  xml_profiles:          # Fast DDS XML profiles file; empty: built-in QoS
  # DDS Security (docs/security.md). A key set here wins over its ROS_SECURITY_* variable;
  # left out (as here), the variable decides.
  # security:
  #   enable: true                   # ROS_SECURITY_ENABLE; default false
  #   keystore: /srv/irpos/keystore  # ROS_SECURITY_KEYSTORE
  #   enclave: /irpos/v1/bridge      # ROS_SECURITY_ENCLAVE; default /irpos/[<vehicle>/]bridge
  #   strategy: Enforce              # ROS_SECURITY_STRATEGY: Enforce or Permissive (default)

log_level: info          # trace, debug, info, warn, error
