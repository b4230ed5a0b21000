// The service's monotonic clock: capture stamps of live sources and every rate and age.
#pragma once

#include "irpos/common/clock.hpp"

namespace irpos::app {

using common::steadyNowNs;  // the one definition: irpos/common/clock.hpp

}  // namespace irpos::app
