transport:
  type: dronecan
  dronecan: {interface: vcan0, node_id: 100, target_node: 10, serial_id: 0}
dds: {domain_id: 7, vehicle: v1}
