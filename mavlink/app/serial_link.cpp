// transport.type serial: MAVLink on a UART (a TELEM port of the flight controller).
#include "irpos/mavlink/serial.hpp"
#include "transports.hpp"

namespace irpos::mavlink::detail {
namespace {

void check(const TransportSettings& t, std::vector<std::string>& e) {
  if (t.serial_device.empty()) e.push_back("transport.serial.device: empty");
  if (!baudConstant(t.serial_baud)) {
    e.push_back("transport.serial.baud: " + std::to_string(t.serial_baud) +
                " is not a baud rate the kernel has (9600 .. 3000000, e.g. 57600, 115200, "
                "921600)");
  }
}

std::unique_ptr<Transport> make(const MavlinkConfig& c, const LinkContext&) {
  return std::make_unique<SerialTransport>(toSerialOptions(c));
}

}  // namespace

TransportKind serialTransport() {
  return {"serial", check, make};
}

}  // namespace irpos::mavlink::detail
