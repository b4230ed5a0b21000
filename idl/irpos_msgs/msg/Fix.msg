# One camera frame's result from irpos: a position fix or the reason there is none.
# Matches Fix.idl beside this file field for field (the DDS side is built from that IDL).

# Values of status (equal to irpos::vision::FixStatus).
uint8 STATUS_OK=0              # valid fix
uint8 STATUS_NO_LEDS=1         # no bright peak: nothing that could be an LED
uint8 STATUS_SATURATED=2       # the frame is mostly saturated
uint8 STATUS_NO_TRIPLET=3      # bright blobs, but no LED-like triple
uint8 STATUS_AMBIGUOUS=4       # two different triples fit about equally well
uint8 STATUS_NO_SOLUTION=5     # the resection did not converge
uint8 STATUS_IMPLAUSIBLE=6     # a pose, but outside the volume, too fast or a poor fit
uint8 STATUS_BAD_INPUT=7       # the frame itself is unusable
uint8 STATUS_TOO_MANY_BLOBS=8  # so many bright regions the frame is noise
uint8 NO_LED_SET=255           # led_set when no LED set is known

std_msgs/Header header         # stamp: capture time (ROS clock); frame_id: world frame
uint64 frame_sequence          # the source's frame sequence number (sequence: IDL keyword)
uint8 status                   # one of STATUS_*
string detail                  # why, for a non-OK status (empty for OK)
# Pose of the camera optical frame (x right, y down, z forward) in the world frame.
# Valid for STATUS_OK, also filled for STATUS_IMPLAUSIBLE (for diagnosis).
geometry_msgs/Point position          # optical centre, metres
geometry_msgs/Quaternion orientation  # world_from_camera rotation, unit
float64[9] position_covariance # row-major 3x3 covariance of position, world frame, m^2
float64 residual_px            # RMS reprojection error of the three LEDs, pixels
float64 range_m                # distance from the tripod origin to the camera, metres
float64[6] image_points_px     # u, v of LED centres A, B, C (image order), distorted pixels
uint32 blob_count              # bright regions found in the frame
bool tracking                  # found by the tracking search near the last fix
# Wall-clock time per pipeline stage on this frame, microseconds.
float32 threshold_us           # histogram threshold
float32 blobs_us               # connected components and centroids
float32 triplet_us             # LED triple selection
float32 undistort_us           # undistortion of the three centres
float32 resection_us           # resection (Newton, AP3P)
float32 pose_us                # orientation, covariance, residual
float32 plausibility_us        # plausibility checks
float32 total_us               # the whole frame, including the above
int64 source_stamp_ns          # the source's own capture timestamp (source clock), nanoseconds
# Id of the LED set (site map) the pose is resected from; NO_LED_SET without a pose or when which
# set is in view cannot be known (then status is STATUS_AMBIGUOUS). One tripod: 0.
uint8 led_set
# Several LED sets in view: the id of the set whose LEDs were solved jointly with led_set's
# (NO_LED_SET: the pose is led_set's three LEDs alone), and how many LEDs the pose rests on (3 per
# set: 6 for a joint fix of two; 0 without a pose). The covariance and residual are of all of them.
uint8 joint_led_set
uint8 leds_in_pose
