#include "irpos/can/trusted_writer.hpp"

namespace irpos::can {

std::string WriterTrust::state() const {
  if (trusted.empty()) return "none";
  return foreign_writers > 0 ? "conflict" : "trusted";
}

TrustedWriter::Event TrustedWriter::see(const std::string& writer) {
  if (writer == trusted_) return Event::None;
  // A writer first seen after the trusted one lost its liveliness (a service killed without a
  // goodbye is matched until its lease ends, 20 s; its restart comes sooner) takes its place:
  // the same rule as after an unmatch, only earlier. Writers seen while it was alive stay refused.
  if ((trusted_.empty() || !trusted_alive_) && refused_.count(writer) == 0) {
    trusted_ = writer;
    trusted_alive_ = true;
    return Event::Locked;
  }
  return refused_.insert(writer).second ? Event::Foreign : Event::None;
}

TrustedWriter::Event TrustedWriter::matched(const std::string& writer) {
  std::lock_guard lock(mutex_);
  matched_.insert(writer);
  return see(writer);
}

void TrustedWriter::livelinessChanged(const std::string& writer, bool alive) {
  std::lock_guard lock(mutex_);
  if (writer == trusted_) trusted_alive_ = alive;
}

bool TrustedWriter::unmatched(const std::string& writer) {
  std::lock_guard lock(mutex_);
  matched_.erase(writer);
  if (writer != trusted_) return false;
  trusted_.clear();
  return true;
}

bool TrustedWriter::accept(const std::string& writer, Event& event) {
  std::lock_guard lock(mutex_);
  event = see(writer);
  if (writer == trusted_) return true;
  ++refused_samples_;
  return false;
}

WriterTrust TrustedWriter::snapshot() const {
  std::lock_guard lock(mutex_);
  WriterTrust t;
  t.trusted = trusted_;
  t.refused_samples = refused_samples_;
  for (const std::string& w : matched_) {
    if (w != trusted_) ++t.foreign_writers;
  }
  t.foreign_seen = refused_.size();
  return t;
}

}  // namespace irpos::can
