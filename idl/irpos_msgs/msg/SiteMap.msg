# Every LED set of the flight area (the --site map, or the one tripod of vision.tripod /
# vision.leds as set 0), published once per run on a latched topic (transient-local, reliable,
# keep-last 1): a reader that joins late still gets it.
# Matches SiteMap.idl beside this file field for field (the DDS side is built from that IDL).

std_msgs/Header header  # stamp: when published; frame_id: world frame
LedSet[] sets           # in map order, at least one
