#include "connection_table.hpp"

namespace irpos::dashboard {

int ConnectionTable::count(Kind kind, const std::string& address) const {
  int n = 0;
  for (const auto& [id, e] : entries_) {
    n += e.kind == kind && (address.empty() || e.address == address);
  }
  return n;
}

bool ConnectionTable::evictOldest(Kind kind, const std::string& address, Evictions& evict) {
  // Pending connections with a request on its way in go last (Evictable::hasUnreadBytes).
  for (const bool spare_unread : {kind == Kind::kPending, false}) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->second.kind != kind || (!address.empty() && it->second.address != address)) continue;
      auto c = it->second.connection.lock();
      if (spare_unread && c && c->hasUnreadBytes()) continue;
      if (c) evict.push_back(std::move(c));
      entries_.erase(it);
      return true;
    }
    if (!spare_unread) break;
  }
  return false;
}

ConnectionTable::Id ConnectionTable::admit(const std::string& address,
                                           std::weak_ptr<Evictable> connection, Evictions& evict) {
  std::lock_guard lock(mutex_);
  while (count(Kind::kPending, address) >= limits_.max_pending_per_address &&
         evictOldest(Kind::kPending, address, evict)) {
  }
  while (count(Kind::kPending, {}) >= limits_.max_pending &&
         evictOldest(Kind::kPending, {}, evict)) {
  }
  const Id id = next_id_++;
  entries_.emplace(id, Entry{Kind::kPending, address, std::move(connection)});
  return id;
}

bool ConnectionTable::claim(Id id, Evictions& evict) {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return false;
  if (it->second.kind != Kind::kPending) {
    it->second.kind = Kind::kBusy;
    return true;
  }
  if (count(Kind::kIdle, {}) + count(Kind::kBusy, {}) >= limits_.max_clients &&
      !evictOldest(Kind::kIdle, {}, evict)) {
    return false;
  }
  it->second.kind = Kind::kBusy;
  return true;
}

void ConnectionTable::release(Id id) {
  std::lock_guard lock(mutex_);
  if (const auto it = entries_.find(id); it != entries_.end() && it->second.kind == Kind::kBusy) {
    it->second.kind = Kind::kIdle;
  }
}

void ConnectionTable::rebind(Id id, std::weak_ptr<Evictable> connection) {
  std::lock_guard lock(mutex_);
  if (const auto it = entries_.find(id); it != entries_.end()) {
    it->second.connection = std::move(connection);
  }
}

void ConnectionTable::remove(Id id) {
  std::lock_guard lock(mutex_);
  entries_.erase(id);
}

std::shared_ptr<Evictable> ConnectionTable::evictOldestPending() {
  Evictions evict;
  std::lock_guard lock(mutex_);
  evictOldest(Kind::kPending, {}, evict);
  return evict.empty() ? nullptr : evict.front();
}

int ConnectionTable::pending() const {
  std::lock_guard lock(mutex_);
  return count(Kind::kPending, {});
}

int ConnectionTable::clients() const {
  std::lock_guard lock(mutex_);
  return count(Kind::kIdle, {}) + count(Kind::kBusy, {});
}

}  // namespace irpos::dashboard
