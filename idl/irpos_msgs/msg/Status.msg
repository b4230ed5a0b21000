# The irpos service's health, published about once a second.
# Matches Status.idl beside this file field for field.
std_msgs/Header header         # stamp: when the status was taken (ROS clock)
float32 frames_in_hz           # camera frames received per second, last interval
float32 frames_out_hz          # fixes (any status) published per second, last interval
uint64 frames_dropped          # frames dropped since start (not processed in time)
string camera_state            # camera state, e.g. "streaming", "reconnecting"
string last_error              # last error message, empty if none
float32 processing_p50_us      # median per-frame processing time, microseconds
float32 processing_p90_us      # 90th percentile, microseconds
float32 processing_p99_us      # 99th percentile, microseconds
float64 uptime_s               # time since the service started, seconds
string version                 # irpos version string
# Recording (--record); both 0 when not recording.
uint64 recorder_frames_written # frames recorded since start
uint64 recorder_frames_dropped # frames not recorded: the recorder's queue was full
# Writers of this service's topics in other participants (issue #12)
uint32 foreign_writers           # such writers now (0: this service is the only one)
string foreign_writer            # the last one seen: "<topic> <writer GUID>", or empty
