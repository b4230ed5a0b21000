# irpos-service in the container (docker/compose.yaml): the built-in simulator. Only what differs
# from the defaults is here; every key with its meaning: service/app/irpos.yaml.
# Mounted read-only at /etc/irpos/irpos.yaml. For a camera: irpos-camera.yaml.
source: sim:figure_eight

dds:
  domain_id: 0
  # No shared memory: the container has its own /dev/shm, so a DDS reader on the host (or in
  # another container) would be offered shared-memory locators it cannot open and get nothing.
  udp_only: true
