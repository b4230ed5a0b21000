// Who holds the dashboard's connections, so that connections that send nothing (or trickle)
// cannot lock real clients out (issue 17):
//   pending  accepted, no authorised request read yet. Holds no client slot. Bounded by
//            max_pending overall and max_pending_per_address per remote address: a new one over
//            either limit evicts the oldest pending one (overall / of that address). A client
//            sends its request right after connecting, so it is promoted long before it is the
//            oldest; a connection that only waits is evicted or hits the header deadline.
//   client   an authorised request was read on it; holds one of max_clients slots until it
//            closes. Busy (a request being answered, a stream) or idle (keep-alive, waiting for
//            the next request). An authorised request that finds every slot taken evicts the
//            oldest idle client; only when all are busy is it refused (503).
// Thread-safe; the table only decides: it hands the connections to evict back to the caller,
// which calls Evictable::evict() outside the lock.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace irpos::dashboard {

// A connection the table can ask to close (any thread: posts the close to its strand).
class Evictable {
 public:
  virtual ~Evictable() = default;
  virtual void evict() = 0;
  // Bytes have arrived that the connection has not read yet (a client's request on its way in,
  // behind a busy server): a pending connection that has them is evicted only after those that
  // have none (idle or trickling ones whose bytes were read), so a flood of idle connections
  // from a client's own address cannot push its request out.
  virtual bool hasUnreadBytes() const { return false; }
};

class ConnectionTable {
 public:
  // DashboardOptions' max_clients, max_pending, max_pending_per_address (their defaults are
  // there, once).
  struct Limits {
    int max_clients = 0;              // client slots (authorised connections)
    int max_pending = 0;              // pending connections in all
    int max_pending_per_address = 0;  // pending connections from one remote address
  };
  using Id = std::uint64_t;
  using Evictions = std::vector<std::shared_ptr<Evictable>>;

  explicit ConnectionTable(Limits limits) : limits_(limits) {}

  // A new pending connection from `address` (any text naming the peer's IP); fills `evict`
  // with the pending connections it pushes out.
  Id admit(const std::string& address, std::weak_ptr<Evictable> connection, Evictions& evict);
  // An authorised request on `id`: it is a busy client now. False when every slot is busy (or
  // `id` was evicted meanwhile); fills `evict` with the idle client that gave up its slot.
  bool claim(Id id, Evictions& evict);
  // The request on `id` is answered: an idle client, evictable for a newer request.
  void release(Id id);
  // The connection `id` is now served by another object (plain HTTP session -> TLS session).
  void rebind(Id id, std::weak_ptr<Evictable> connection);
  void remove(Id id);  // closed
  // The oldest pending connection, removed from the table (out of descriptors: free one).
  std::shared_ptr<Evictable> evictOldestPending();

  int pending() const;
  int clients() const;

 private:
  enum class Kind { kPending, kIdle, kBusy };
  struct Entry {
    Kind kind = Kind::kPending;
    std::string address;                  // the peer's IP
    std::weak_ptr<Evictable> connection;  // asked to close when evicted
  };
  // Removes the oldest entry of `kind` (and `address`, if not empty) and adds it to `evict`.
  bool evictOldest(Kind kind, const std::string& address, Evictions& evict);
  int count(Kind kind, const std::string& address) const;

  const Limits limits_;
  mutable std::mutex mutex_;
  std::map<Id, Entry> entries_;  // by id, which grows with time: oldest first
  Id next_id_ = 1;
};

}  // namespace irpos::dashboard
