#include "irpos/can/trusted_writer.hpp"

#include <algorithm>

namespace irpos::can {

std::string WriterTrust::state() const {
  if (trusted.empty()) return "none";
  return foreign_writers > 0 ? "conflict" : "trusted";
}

TrustedWriter::Event TrustedWriter::see(const std::string& writer, bool sample,
                                        std::int64_t now_ns) {
  if (writer == trusted_) {
    if (sample) heardTrusted(now_ns);
    return Event::None;
  }
  // A writer first seen after the trusted one lost its liveliness (a service killed without a
  // goodbye is matched until its lease ends, 20 s; its restart comes sooner) takes its place:
  // the same rule as after an unmatch, only earlier. Writers seen while it was alive stay refused.
  const auto refusal = refused_.find(writer);
  const bool may_lock = refusal == refused_.end() || refusal->second.reprieved;
  if ((trusted_.empty() || !trusted_alive_) && may_lock) {
    if (refusal != refused_.end()) refused_.erase(refusal);
    trusted_ = writer;
    trusted_alive_ = true;
    trusted_heard_ns_ = now_ns;
    return Event::Locked;
  }
  if (refusal != refused_.end()) return Event::None;
  refused_.emplace(writer, Refusal{now_ns, false});
  ++foreign_seen_;
  return Event::Foreign;
}

void TrustedWriter::heardTrusted(std::int64_t now_ns) {
  trusted_alive_ = true;
  trusted_heard_ns_ = std::max(trusted_heard_ns_, now_ns);
  if (!any_reprieved_) return;  // the walk below would run on every sample
  // A loss under load is not a death: alive again, it was alive after every reprieved writer.
  for (auto& [writer, refusal] : refused_) refusal.reprieved = false;
  any_reprieved_ = false;
}

void TrustedWriter::reprieve(std::int64_t now_ns) {
  // The trusted writer was certainly alive at its last sample, and its loss is reported at most a
  // lease after its last liveliness assertion: writers first seen after both may be its restart.
  const std::int64_t silent_since = std::max(trusted_heard_ns_, now_ns - lease_ns_);
  for (auto& [writer, refusal] : refused_) {
    if (refusal.first_seen_ns <= silent_since) continue;
    refusal.reprieved = true;
    any_reprieved_ = true;
  }
}

TrustedWriter::Event TrustedWriter::matched(const std::string& writer, std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  matched_.insert(writer);
  return see(writer, false, now_ns);
}

void TrustedWriter::livelinessLost(const std::string& writer, std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  if (writer != trusted_) return;
  if (trusted_alive_) reprieve(now_ns);
  trusted_alive_ = false;
}

bool TrustedWriter::unmatched(const std::string& writer, std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  matched_.erase(writer);
  if (writer != trusted_) return false;
  if (trusted_alive_) reprieve(now_ns);
  trusted_.clear();
  return true;
}

bool TrustedWriter::accept(const std::string& writer, std::int64_t now_ns, Event& event) {
  std::lock_guard lock(mutex_);
  event = see(writer, true, now_ns);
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
  t.foreign_seen = foreign_seen_;
  return t;
}

}  // namespace irpos::can
