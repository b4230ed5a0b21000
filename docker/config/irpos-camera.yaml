# irpos-service in the container with a V4L2 camera (docker/compose.yaml: uncomment `devices:`
# and run with IRPOS_CONFIG=irpos-camera.yaml). Every key: service/app/irpos.yaml.
source: v4l2:/dev/video0
calibration: /etc/irpos/calibration/camera.yaml

v4l2:
  exposure_us: 100    # short, so only the LEDs show
  gain: 0

dds:
  domain_id: 0
  udp_only: true      # see irpos.yaml
