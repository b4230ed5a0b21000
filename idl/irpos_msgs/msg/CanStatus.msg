# The CAN bridge's health (irpos-can-bridge), published once a second.
# Matches CanStatus.idl beside this file field for field. Counters count since the bridge started.
uint8 BRIDGE_OK=0        # the last fix is valid and younger than the stale timeout
uint8 BRIDGE_INVALID=1   # the last fix is recent but not valid
uint8 BRIDGE_STALE=2     # no fix yet, too old, or the DDS publisher is gone

std_msgs/Header header     # stamp: when the status was taken (ROS clock)
string interface_name      # CAN interface, e.g. "can0"
string link_state          # "up", "down" (reopening with backoff) or "no_af_can"
uint8 bridge_state         # one of BRIDGE_*: what the CAN status frames say now
bool publisher_alive       # the fix writer's DDS liveliness, as the bridge sees it
float64 fix_age_s          # time since the last fix arrived, seconds (-1: none yet)
uint64 fixes_received      # fixes taken from DDS
uint64 fixes_sent          # fixes whose three frames were all written to the socket
uint64 fixes_skipped       # fixes replaced by a newer one before sending (rate limit)
uint64 fixes_dropped       # pending fixes dropped, oldest first, on a full TX queue
uint64 frames_sent         # CAN frames written (fix and status frames)
uint64 status_frames_sent  # of those, status (heartbeat) frames
uint64 tx_queue_full       # writes refused with ENOBUFS (TX queue full)
uint64 write_errors        # other failed writes (interface down included)
uint64 error_frames        # CAN error frames received (all classes)
uint64 bus_off             # of those, bus-off
uint64 controller_errors   # of those, controller problems (overflow, warning, passive)
uint64 reconnects          # successful reopenings of the CAN socket after a failure
string last_error          # last error message, empty if none
float64 uptime_s           # time since the bridge started, seconds
# One trusted fix writer (issue #12): the bridge forwards the first writer it matched, refuses others
uint64 fixes_refused       # samples of other writers, never sent to CAN
uint32 foreign_writers     # other writers of the fix matched now
string fix_writer_state    # "none", "trusted" (one writer), "conflict" (others refused)
string trusted_writer      # the trusted writer's GUID, empty while none
