#include "irpos/can/can_log_socket.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>

namespace irpos::can {

CanLogSocket::CanLogSocket(std::string path, std::string interface_name)
    : path_(std::move(path)), interface_name_(std::move(interface_name)) {}

CanLogSocket::~CanLogSocket() {
  close();
}

OpenStatus CanLogSocket::open(std::string& error) {
  close();
  file_ = std::fopen(path_.c_str(), "a");
  if (file_ == nullptr) {
    error = "--can-log: cannot open '" + path_ + "' for appending: " + std::strerror(errno);
    return OpenStatus::Failed;
  }
  return OpenStatus::Ok;
}

void CanLogSocket::close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

WriteStatus CanLogSocket::write(const CanFrame& frame, std::string& error) {
  if (file_ == nullptr) {
    error = "--can-log: '" + path_ + "' is not open";
    return WriteStatus::LinkDown;
  }
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  char data[2 * 8 + 1] = {};
  for (std::size_t i = 0; i < frame.len && i < frame.data.size(); ++i) {
    std::snprintf(data + 2 * i, 3, "%02X", frame.data[i]);
  }
  const int n =
      std::fprintf(file_, "(%lld.%06lld) %s %0*X#%s\n", static_cast<long long>(us / 1000000),
                   static_cast<long long>(us % 1000000), interface_name_.c_str(),
                   frame.extended ? 8 : 3, frame.id, data);
  if (n < 0 || std::fflush(file_) != 0) {
    error = "--can-log: cannot write '" + path_ + "': " + std::strerror(errno);
    return WriteStatus::Failed;
  }
  return WriteStatus::Ok;
}

}  // namespace irpos::can
