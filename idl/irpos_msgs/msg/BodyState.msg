# The vehicle body's pose and velocity for one camera frame (issue #14).
# Matches BodyState.idl beside this file field for field (the DDS side is built from that IDL).

std_msgs/Header header               # stamp: the frame's exposure (ROS clock); frame_id: world
string child_frame_id                # the body frame (REP-103 FLU: x forward, y left, z up)
uint64 frame_sequence                # the source's frame sequence number, as in Fix
uint8 status                         # Fix.STATUS_*: pose and velocity valid for STATUS_OK
uint8 reset_counter                  # +1 (mod 256) whenever the estimate restarts
int8 quality                         # 0 (poor) .. 100 (best); -1 when invalid
geometry_msgs/PoseWithCovariance pose  # body in the world frame (ENU), 6x6 covariance
geometry_msgs/Vector3 velocity       # body origin's velocity in the world frame, m/s
float64[9] velocity_covariance       # row-major 3x3, world frame, (m/s)^2
bool velocity_valid                  # false before two fixes of a track, and while its largest
                                     # 1-sigma exceeds odometry.velocity_valid_sigma_mps
