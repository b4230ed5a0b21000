# irpos-mavlink configuration: every key with its default. Flags override the file
# (irpos-mavlink --help); every value is checked before anything opens (exit code 2).

mavlink:
  system_id: 1             # ours: the vehicle's system id (the flight controller's, usually 1)
  component_id: 197        # MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY
  message: odometry        # odometry (ODOMETRY #331) or vision_position_estimate (#102, older stacks)
  max_rate_hz: 50          # positions per second at most, newest wins (PX4 wants 30..50); 0: every fix
  stale_timeout_ms: 200    # no estimate for longer (or the publisher gone): positions stop,
                           # HEARTBEAT says MAV_STATE_CRITICAL (100..10000)
  heartbeat_hz: 1          # HEARTBEAT rate (0.2..10), sent with or without estimates
  timesync_hz: 1           # our TIMESYNC requests per second (0.1..50), 0: none; theirs are always answered
  timesync_max_rtt_ms: 50  # slower TIMESYNC round trips are not used
  time_base: local         # timestamps in our clock (local: PX4 maps them with its own TIMESYNC)
                           # or in the FC's (flight_controller: mapped by our TIMESYNC to it)
  gps_origin:              # SET_GPS_GLOBAL_ORIGIN every 5 s, for modes that need a global position
    enable: false
    latitude_deg: 0        # WGS84
    longitude_deg: 0
    altitude_m: 0          # above mean sea level

transport:
  type: udp                # udp, serial or dronecan (MAVLink in uavcan.tunnel.Targetted on CAN)
  udp:
    bind: 0.0.0.0:14540    # local address:port we listen on (port 0: any)
    remote:                # host:port every frame goes to (e.g. 127.0.0.1:14580); empty: only
                           # answer whoever sends to `bind`
  serial:
    device: /dev/ttyAMA0   # e.g. /dev/serial/by-id/usb-... (the name survives a replug)
    baud: 921600           # 57600, 115200, 460800, 921600, ...
  dronecan:                # ArduPilot >= 4.5: CAN_D1_UC_SER_EN 1, CAN_D1_UC_S1_NOD = node_id,
                           # CAN_D1_UC_S1_IDX = serial_id, CAN_D1_UC_S1_PRO 2 (MAVLink2)
    interface: can0        # SocketCAN interface (shared with irpos-can-bridge's DBC frames)
    node_id: 100           # our DroneCAN node id, 1..125 (126, 127: maintenance tools), unique
    target_node: 10        # the flight controller's node id (ArduPilot's default CAN_D1_UC_NODE 10)
    serial_id: 0           # the tunnel's index on the flight controller, 0..15
  reopen_min_ms: 100       # the device gone: first reopen after this, doubling
  reopen_max_ms: 2000      # up to this

dds:                       # as irpos-service's dds section
  domain_id: 0             # DDS domain (ROS_DOMAIN_ID), 0..232
  namespace: irpos         # reads rt/[<vehicle>/]<namespace>/body
  vehicle:                 # vehicle name; empty: none
  udp_only: false          # UDPv4 only, no shared memory
  xml_profiles:            # Fast DDS XML profiles file; empty: built-in QoS
  # security:              # DDS Security (docs/security.md), as irpos-can-bridge's
  #   enable: true
  #   keystore: /srv/irpos/keystore
  #   enclave: /irpos/v1/mavlink      # default /irpos/[<vehicle>/]mavlink

log_level: info            # trace, debug, info, warn, error
