// The rows of an MCAP recording (--record-mcap) from the shared channel table (irpos_channels,
// the one the Foxglove endpoint advertises): each channel's schema, and its messages made from
// the recorder's frames and status reports exactly as the dashboard makes them live (the
// dashboard's fix and status JSON, the annotated JPEG of /stream.mjpg). Here, beside the
// dashboard, because those messages are the dashboard's.
#pragma once

#include <vector>

#include "irpos/channels/channels.hpp"
#include "irpos/runtime/mcap_recording.hpp"

namespace irpos::dashboard {

// One row per channel of channels::channels(), in its order. `jpeg_quality`: 1..100, of the
// recorded frames (dashboard.jpeg_quality). Their producers run on the recorder thread only.
std::vector<runtime::McapChannelRow> recordingChannels(channels::Context context, int jpeg_quality);

// The RecorderOptions an MCAP recording needs: the status reports and each frame's blobs (for the
// annotated image) go through the recorder's queue too.
runtime::RecorderOptions mcapRecorderOptions(int queue_frames);

}  // namespace irpos::dashboard
