#include "irpos/can/trusted_writer.hpp"

namespace irpos::can {

std::string WriterTrust::state() const {
  if (trusted.empty()) return "none";
  return foreign_writers > 0 ? "conflict" : "trusted";
}

TrustedWriter::Event TrustedWriter::see(const std::string& writer) {
  if (writer == trusted_) return Event::None;
  if (trusted_.empty() && refused_.count(writer) == 0) {
    trusted_ = writer;
    return Event::Locked;
  }
  return refused_.insert(writer).second ? Event::Foreign : Event::None;
}

TrustedWriter::Event TrustedWriter::matched(const std::string& writer) {
  std::lock_guard lock(mutex_);
  matched_.insert(writer);
  return see(writer);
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
