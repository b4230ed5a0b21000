// The connection table's decisions, without sockets.
#include "connection_table.hpp"

#include <gtest/gtest.h>

namespace irpos::dashboard {
namespace {

struct Fake : Evictable {
  int evicted = 0;
  bool unread = false;  // a request has arrived, not read yet
  void evict() override { ++evicted; }
  bool hasUnreadBytes() const override { return unread; }
};

TEST(ConnectionTable, PendingOverALimitEvictsTheOldestOfThatAddress) {
  ConnectionTable table({2, 4, 2});
  std::vector<std::shared_ptr<Fake>> conns;
  std::vector<ConnectionTable::Id> ids;
  ConnectionTable::Evictions evict;
  for (int i = 0; i < 3; ++i) {
    conns.push_back(std::make_shared<Fake>());
    ids.push_back(table.admit("10.0.0.1", conns.back(), evict));
  }
  ASSERT_EQ(evict.size(), 1u);  // the third from one address pushed the first out
  EXPECT_EQ(evict.front(), conns[0]);
  evict.clear();
  conns.push_back(std::make_shared<Fake>());
  table.admit("10.0.0.2", conns.back(), evict);
  conns.push_back(std::make_shared<Fake>());
  table.admit("10.0.0.3", conns.back(), evict);
  EXPECT_TRUE(evict.empty());  // 4 pending in all: still within max_pending
  conns.push_back(std::make_shared<Fake>());
  table.admit("10.0.0.4", conns.back(), evict);
  ASSERT_EQ(evict.size(), 1u);  // a fifth: the oldest overall (conns[1]) goes
  EXPECT_EQ(evict.front(), conns[1]);
  EXPECT_EQ(table.pending(), 4);
  EXPECT_FALSE(table.claim(ids[0], evict)) << "an evicted connection claimed a slot";
}

// A flood of idle connections from a client's own address must not push out the client's
// connection whose request is already in the socket behind a busy server.
TEST(ConnectionTable, PendingWithARequestArrivedIsEvictedLast) {
  ConnectionTable table({2, 8, 2});
  ConnectionTable::Evictions evict;
  auto client = std::make_shared<Fake>();
  client->unread = true;
  auto idle = std::make_shared<Fake>();
  auto flood = std::make_shared<Fake>();
  table.admit("10.0.0.1", client, evict);
  table.admit("10.0.0.1", idle, evict);
  table.admit("10.0.0.1", flood, evict);
  ASSERT_EQ(evict.size(), 1u);
  EXPECT_EQ(evict.front(), idle) << "the oldest, but its request has arrived: spared";
  evict.clear();
  client->unread = false;  // read: now it is as evictable as any
  table.admit("10.0.0.1", std::make_shared<Fake>(), evict);
  ASSERT_EQ(evict.size(), 1u);
  EXPECT_EQ(evict.front(), client);
}

TEST(ConnectionTable, ClientsHoldSlotsIdleOnesAreEvictedBusyOnesNever) {
  ConnectionTable table({2, 8, 8});
  ConnectionTable::Evictions evict;
  auto a = std::make_shared<Fake>();
  auto b = std::make_shared<Fake>();
  auto c = std::make_shared<Fake>();
  auto d = std::make_shared<Fake>();
  const auto ia = table.admit("x", a, evict);
  const auto ib = table.admit("x", b, evict);
  const auto ic = table.admit("x", c, evict);
  const auto id = table.admit("x", d, evict);
  EXPECT_TRUE(table.claim(ia, evict));
  EXPECT_TRUE(table.claim(ib, evict));
  EXPECT_FALSE(table.claim(ic, evict));  // both busy
  EXPECT_TRUE(evict.empty());
  table.release(ia);  // a idle: gives its slot to c
  EXPECT_TRUE(table.claim(ic, evict));
  ASSERT_EQ(evict.size(), 1u);
  EXPECT_EQ(evict.front(), a);
  evict.clear();
  EXPECT_EQ(table.clients(), 2);
  table.remove(ib);
  EXPECT_TRUE(table.claim(id, evict));
  EXPECT_TRUE(evict.empty());
  EXPECT_EQ(table.evictOldestPending(), nullptr);
}

}  // namespace
}  // namespace irpos::dashboard
