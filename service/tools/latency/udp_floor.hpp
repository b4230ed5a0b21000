// The machine's own floor for the DDS latency: one UDP datagram of a fix's size per frame from
// another process over loopback, stamped when sent, timed when the receiving thread wakes. Run
// side by side with the DDS measurement, it separates what Fast DDS and irpos add from what
// the kernel, the scheduler and the virtual machine take anyway.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace irpos::latency {

// Child side: sends `count` datagrams to 127.0.0.1:port every `period` (0: back to back).
int runUdpSender(std::uint16_t port, std::size_t count, std::chrono::microseconds period);

// One datagram as the receiver got it.
struct UdpArrival {
  std::int64_t recv_ns;  // arrival, steady clock
  double latency_us;     // one way, sender's stamp to arrival
};

// Parent side: spawns `self --udp-sender ...`, returns the arrivals of `samples` datagrams
// after `skip`. Throws std::runtime_error on socket or spawn failure.
std::vector<UdpArrival> measureUdpFloor(const std::string& self, std::size_t samples,
                                        std::size_t skip, std::chrono::microseconds period);

}  // namespace irpos::latency
