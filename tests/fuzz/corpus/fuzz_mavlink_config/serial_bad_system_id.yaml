transport:
  type: serial
  serial: {device: /dev/ttyUSB0, baud: 57600}
mavlink:
  system_id: 300
