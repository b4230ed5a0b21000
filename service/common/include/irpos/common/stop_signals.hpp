// The signal policy of irpos-service and irpos-can-bridge: SIGINT, SIGTERM, SIGHUP, SIGQUIT,
// SIGUSR1 and SIGUSR2 all stop the binary cleanly (its "stopped:" line, recordings closed, exit
// 0); there is no reload (restart it for a new config). SIGPIPE is ignored, so a log reader that
// went away (stdout a pipe, `irpos-service | head`) makes writes fail instead of killing the
// process: the log may be lost, positioning goes on.
#pragma once

#include <signal.h>

namespace irpos::common {

// SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2.
sigset_t stopSignals();

// Call at the start of main, before any thread exists (threads inherit the mask): ignores
// SIGPIPE and blocks the stop signals, to be taken by one thread with sigwait()/sigtimedwait()
// on the returned set, so no handler ever runs inside DDS or OpenCV code.
sigset_t blockStopSignals();

}  // namespace irpos::common
