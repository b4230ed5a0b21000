can:
  interface: vcan0
  base_id: 0x300
  extended_ids: false
bridge:
  heartbeat_hz: 10
