# irpos-service and irpos-can-bridge, host networking (DDS discovery and the CAN interfaces are
# the host's; the dashboard listens on the host's 127.0.0.1). From the repository root:
#   docker compose -f docker/compose.yaml up -d          (or docker-compose; podman: DEVELOPERS.md)
# Simulator by default. A camera: uncomment `devices:`/`group_add:` below and start with
#   IRPOS_CONFIG=irpos-camera.yaml docker compose -f docker/compose.yaml up -d
# Configuration and calibration come read-only from docker/config/ (mounted at /etc/irpos).
# Variables: IRPOS_IMAGE (default irpos:latest), IRPOS_CONFIG_DIR (default docker/config; a
# copy of it elsewhere for a site's own files), IRPOS_CONFIG (file in it, default irpos.yaml),
# IRPOS_BRIDGE_CONFIG (default irpos-can-bridge.yaml), IRPOS_DASHBOARD_PORT (default 8080).

services:
  irpos-service:
    image: ${IRPOS_IMAGE:-irpos:latest}
    build:
      context: ..
      dockerfile: docker/Dockerfile
    network_mode: host
    restart: unless-stopped
    volumes:
      - ${IRPOS_CONFIG_DIR:-./config}:/etc/irpos:ro
    command: ["-c", "/etc/irpos/${IRPOS_CONFIG:-irpos.yaml}",
              "--dashboard-port", "${IRPOS_DASHBOARD_PORT:-8080}"]
    # A V4L2 camera (with IRPOS_CONFIG=irpos-camera.yaml, which reads /dev/video0); `video` is
    # the group owning the device on the host.
    # devices:
    #   - /dev/video0:/dev/video0
    # group_add:
    #   - video
    healthcheck:
      # The dashboard's status endpoint answers once the service runs (curl is in the image).
      test: ["CMD", "curl", "-fsS", "-o", "/dev/null",
             "http://127.0.0.1:${IRPOS_DASHBOARD_PORT:-8080}/api/status"]
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 5s

  irpos-can-bridge:
    image: ${IRPOS_IMAGE:-irpos:latest}
    network_mode: host
    restart: unless-stopped
    depends_on:
      - irpos-service
    volumes:
      - ${IRPOS_CONFIG_DIR:-./config}:/etc/irpos:ro
    entrypoint: ["irpos-can-bridge"]
    command: ["-c", "/etc/irpos/${IRPOS_BRIDGE_CONFIG:-irpos-can-bridge.yaml}"]
