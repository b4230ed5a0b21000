# One LED set of the site map (issue #16), as the service uses it.
# Matches LedSet.idl beside this file field for field (the DDS side is built from that IDL).

uint8 id                         # the set's id (0..254): what Fix.led_set says of its poses
# The set's frame (the tripod frame: x along the front arm, z up) in the world frame:
# position of its origin in metres, orientation world_from_set.
geometry_msgs/Pose pose
# The LEDs in the set's frame, metres, in image order A, B, C (right, front, left arm).
geometry_msgs/Point[3] leds
# The same LEDs in the world frame, metres (pose applied), for readers that only draw them.
geometry_msgs/Point[3] leds_world
