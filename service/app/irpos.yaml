# irpos-service configuration. Every key is optional; the values below are the defaults.
# Unknown keys are an error (a typo must not be silently ignored). CLI flags override the file.
# Frames: world = lab frame, tripod = origin at the tripod centre at LED height, x along the front
# arm into the flight area, y left seen from the tripod, z up (irpos/vision/geometry.hpp).

# Frame source (irpos-service --help lists the same):
#   sim:<scenario>   built-in simulator at its frame rate (distance_sweep, figure_eight,
#                    distractors, roll, occlusion, ...; hall, handover, look_alike bring their
#                    own site map of several LED sets, flight volume and roll/pitch bounds)
#   dir:<folder>     replay folder (docs/replay-format.md) at its recorded pace; unreadable
#                    frames are skipped
#   file:<video>     video file, converted to mono, at its frame rate
#   v4l2:/dev/videoN camera, manual exposure and gain; reopened with backoff (0.1 .. 5 s) if it
#                    disappears
#   gst:<pipeline>   GStreamer pipeline ending in appsink (network and CSI cameras), converted
#                    to mono; reopened with backoff like v4l2
source: sim:figure_eight

# What a source that is not live (sim:, dir:, file:) does when the vision thread is late:
# false: it waits, every frame is processed (a replay gives the recorded fixes); true: it runs at
# its own pace and late frames are dropped, as for a camera (v4l2: always drops: latest wins).
drop_late_frames: false

# A camera (v4l2:, gst:) that gives no frame for this long is lost and reopened with backoff, as
# one that disappears: a network camera that stops sending without closing the stream. Seconds
# (0.1..3600; 0: wait for ever).
camera_stall_timeout_s: 5

# Camera calibration (OpenCV FileStorage YAML or ROS camera_info YAML). Empty: a dir: source's
# calibration.yaml, else the reference camera (752x480, fx = fy = 345 px).
calibration: ""

# Site map: several LED sets over one flight area, each with its id, pose and LED geometry
# (format: service/app/include/irpos/app/site_map.hpp, README "Site map"). Empty: the one tripod
# of vision.tripod / vision.leds below.
site: ""

sim:
  loop: true          # restart the scenario at its end, so the service runs until stopped

v4l2:
  exposure_us: 100    # manual exposure, microseconds (1..1000000): short, so only the LEDs show
  gain: 0             # manual analogue gain, device units (>= 0; the driver clamps)

dds:
  domain_id: 0                # DDS domain (ROS_DOMAIN_ID), 0..232
  namespace: irpos            # first topic name component (letters, digits, '_')
  vehicle: ""                 # second topic name component; empty: none
  frame_id: irpos_tripod      # header.frame_id of the published poses
  udp_only: false             # UDPv4 transport only (no shared memory)
  xml_profiles: ""            # Fast DDS XML profiles file; empty: built-in QoS
  # DDS Security (docs/security.md). A key set here wins over its ROS_SECURITY_* variable;
  # left out (as here), the variable decides.
  # security:
  #   enable: true                   # ROS_SECURITY_ENABLE; default false
  #   keystore: /srv/irpos/keystore  # ROS_SECURITY_KEYSTORE
  #   enclave: /irpos/v1/service     # ROS_SECURITY_ENCLAVE; default /irpos/[<vehicle>/]service
  #   strategy: Enforce              # ROS_SECURITY_STRATEGY: Enforce or Permissive (default)

status_period_s: 1.0          # period of the status topic, seconds (0.1..60)

vision:
  tripod:                     # tripod pose in the world frame
    translation_m: [0, 0, 0]  # tripod origin (LED height), metres
    yaw_deg: 0                # rotation R = Rz(yaw) Ry(pitch) Rx(roll), degrees
    pitch_deg: 0
    roll_deg: 0
  leds:                       # LED positions, tripod frame, metres
    right_m: [0, -0.5, 0]
    front_m: [0.5, 0, 0]
    left_m: [0, 0.5, 0]
  volume_min_m: [0.2, -20, -1.2]  # flight volume lower corner, world frame, metres
  volume_max_m: [20, 20, 1.8]     # upper corner (default: 3 m room, LEDs 1.2 m above the floor)
  max_speed_mps: 8.0          # a fix faster than this from the last one is implausible, m/s
  tracking: true              # search near the last fix first (off: full search every frame)
  led_height_above_floor_m: 1.2  # LED plane above a reflecting floor, metres (0: no floor)
  loss_timeout_s: 0.1         # a loss longer than this ends the track (motion bound stops growing), s
  confirm_frames: 2           # a new track is published after this many consistent frames (1..3)
  max_abs_roll_deg: 90        # camera roll about its optical axis, bound, degrees (<= 180)
  max_abs_pitch_deg: 90       # camera optical axis above/below the horizon, bound, degrees (<= 90)
  max_elongation: 4.0         # LED blobs are rounder than this (long panes, mullion strips are not)
  max_ranked_triples: 0       # every rival resected down to this rank (0: off, <= 128; README)
  max_neighbour_rivals: 128   # triples sharing two blobs with a chosen one, resected as rivals
                              # whatever their rank (0: off, <= 1527; docs/vision.md)
  max_spread_chi2: 13.8       # spread check of the three blobs' sizes, chi^2 bound (0: off)
  same_pose_m: 0.1            # two triples' poses closer than this + fraction * range are one pose
  same_pose_range_fraction: 0.05
  evidence_margin: 10         # a rival pose this close in evidence to the best: AMBIGUOUS (10: any)
  ambiguity_memory_s: 1.0     # after an AMBIGUOUS frame no fix for this long, s (0: off, <= 10)
  stray_map_entries: 0        # learned map of static IR sources, entries (0: off, e.g. 32; <= 4096)

record:                       # recording into a replay folder (docs/replay-format.md), an MCAP file
  dir: ""                     # folder (created; a recording there is replaced); empty: off
  mcap: ""                    # MCAP file for Foxglove/Lichtblick (fixes, poses, status, JPEG frames;
                              # replaced if it exists; its folder must exist); empty: off
  queue_frames: 64            # frames waiting for the disk at most (1..10000); when the disk is
                              # slower, frames are dropped (counted, logged), the service never
                              # waits; a write error (disk full) stops the recording, not the service

dashboard:                    # browser dashboard embedded in irpos-service (dashboard/README.md)
  enabled: true               # false (or --no-dashboard): no HTTP server
  address: 127.0.0.1          # IP address to bind; anything beyond loopback is an explicit choice
  port: 8080                  # TCP port (0: ephemeral; the log says "dashboard: listening on ...")
  token: ""                   # access token (letters, digits, . _ ~ -); empty: none. Then every
                              # request needs ?token=, Authorization: Bearer or the cookie
  tls_cert: ""                # HTTPS/WSS: PEM certificate file (irpos-keystore create-tls-cert);
  tls_key: ""                 # and its PEM key; both empty: plain HTTP. Bad file/expired: exit 2
  tls_redirect_http: true     # with TLS: a plain http:// request gets 308 to https://, else 400
  allowed_hosts: []           # host names for the browser besides localhost, 127.0.0.1, ::1 and
                              # `address` (bound to 0.0.0.0/::: any IP); other Host or Origin: 403
  max_clients: 16             # TCP connections at once (1..1000); more get 503
  web_root: ""                # folder of the page; empty: installed share/irpos/dashboard/web,
                              # else the source tree's dashboard/web
  max_fps: 15                 # MJPEG frames per second per client at most (0.1..120); ?fps= lowers it
  jpeg_quality: 80            # JPEG quality of the stream (1..100)

attitude:                     # the vehicle's attitude from its flight controller's IMU (README
                              # "Vehicle attitude"): a ROS 2 sensor_msgs/Imu topic, e.g. MAVROS
  enable: false               # subscribe (off: the roll/pitch bounds above are the only prior)
  topic: ""                   # absolute ROS 2 topic, e.g. /mavros/imu/data; empty:
                              # /[<vehicle>/]<namespace>/imu (DDS rt/irpos/imu by default)
  camera_from_body_rpy_deg: [0, 0, 0]  # camera mounting in the body frame (REP 103: x forward,
                              # y left, z up), [roll, pitch, yaw] degrees, R = Rz Ry Rx; [0,0,0]:
                              # looking forward along body x, image rows level; pitch 30: 30 deg down
  sigma_deg: 2.0              # 1-sigma attitude, degrees (0..45), when a message's
                              # orientation_covariance is all zero (unknown)

vehicle:                      # the vehicle the camera is on (README "Vehicle body and odometry"):
                              # irpos/body, irpos/odom, /tf and PX4's topic carry its body pose
  body_frame_id: base_link    # the body frame (REP 103: x forward, y left, z up), tf child frame
  body_from_camera:           # the camera's mounting; rotation: rpy_deg or quaternion, not both
                              # (neither: looking forward along body x, image rows level)
    # rpy_deg: [0, 30, 0]     # [roll, pitch, yaw] degrees, R = Rz Ry Rx of the forward-looking
                              # camera, as attitude.camera_from_body_rpy_deg; pitch 30: 30 deg down
    # quaternion: [-0.5, 0.5, -0.5, 0.5]  # or body_from_camera itself, [x, y, z, w] (this one:
                              # the forward-looking camera)
    offset_m: [0, 0, 0]       # the camera's optical centre in the body frame, metres (|v| <= 10)

odometry:                     # ROS 2 odometry of the body (nav_msgs/Odometry, tf2)
  enable: true                # irpos/odom for every valid fix (twist in the body frame)
  tf: false                   # /tf: <dds.frame_id> -> <vehicle.body_frame_id> for every valid fix
  jerk_psd_m2ps5: 10.0        # velocity filter's jerk noise density (0..10000]; larger follows
                              # manoeuvres faster, smaller smooths more (docs/accuracy.md)
  velocity_valid_sigma_mps: 0.5  # velocity valid only while its largest 1-sigma is at most
                              # this, m/s (0..100]; else odom, PX4 and MAVLink say "unknown"

px4:                          # PX4 over DDS (uXRCE-DDS): EKF2 external vision
  enable: false               # px4_msgs/VehicleOdometry on [<namespace>/]fmu/in/vehicle_visual_odometry
  namespace: ""               # PX4 multi-vehicle namespace, e.g. px4_1; empty: none
  pose_frame: frd             # frd (world-fixed, arbitrary heading) or ned (world y is true north)

photometry:                   # the installation's learned LED photometry (README "Learned
                              # photometry on disk")
  state_file: ""              # JSON file kept across restarts, e.g. /var/lib/irpos/photometry.json;
                              # empty: learned again on every start
  save_period_s: 60           # at most one write per this many seconds while learning (1..86400)
