#include "irpos/app/frame_slot.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace irpos::app {
namespace {

using std::chrono::milliseconds;

Frame frame(std::uint64_t sequence) {
  Frame f;
  f.image = cv::Mat(1, 1, CV_8UC1, cv::Scalar(0));
  f.sequence = sequence;
  return f;
}

TEST(FrameSlot, LatestWinsAndDropsAreCounted) {
  FrameSlot slot;
  EXPECT_FALSE(slot.take(milliseconds(0)));  // empty: times out
  slot.put(frame(1));
  slot.put(frame(2));
  slot.put(frame(3));
  EXPECT_EQ(slot.dropped(), 2u);
  auto f = slot.take(milliseconds(0));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sequence, 3u);
  EXPECT_FALSE(slot.take(milliseconds(0)));  // taken: empty again
  slot.put(frame(4));
  EXPECT_EQ(slot.dropped(), 2u);  // nothing replaced
  EXPECT_EQ(slot.accepted(), 4u);
}

TEST(FrameSlot, CloseHandsOutTheLastFrameThenNothing) {
  FrameSlot slot;
  slot.put(frame(7));
  slot.close();
  EXPECT_TRUE(slot.closed());
  EXPECT_FALSE(slot.put(frame(8)));
  auto f = slot.take(milliseconds(0));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sequence, 7u);
  EXPECT_FALSE(slot.take(std::chrono::hours(1)));  // closed and empty: at once
}

TEST(FrameSlot, CloseUnblocksAWaitingConsumer) {
  FrameSlot slot;
  std::thread consumer([&] { EXPECT_FALSE(slot.take(std::chrono::hours(1))); });
  std::this_thread::sleep_for(milliseconds(20));
  slot.close();
  consumer.join();  // would hang for an hour without the wake-up
}

TEST(FrameSlot, TwoThreadsLoseFramesOnlyByReplacement) {
  constexpr std::uint64_t kFrames = 20000;
  FrameSlot slot;
  std::vector<std::uint64_t> received;
  std::thread consumer([&] {
    // Until closed and empty; a long timeout, so a nullopt means closed.
    while (auto f = slot.take(std::chrono::seconds(10))) {
      received.push_back(f->sequence);
      if (received.size() % 64 == 0) std::this_thread::yield();  // let the producer overtake
    }
  });
  for (std::uint64_t i = 0; i < kFrames; ++i) slot.put(frame(i));
  slot.close();
  consumer.join();
  EXPECT_EQ(received.size() + slot.dropped(), kFrames);
  ASSERT_FALSE(received.empty());
  EXPECT_EQ(received.back(), kFrames - 1);  // the latest is never lost
  for (std::size_t i = 1; i < received.size(); ++i) EXPECT_LT(received[i - 1], received[i]);
}

TEST(FrameSlot, PutWhenFreeWaitsAndNeverDrops) {
  constexpr std::uint64_t kFrames = 2000;
  FrameSlot slot;
  std::vector<std::uint64_t> received;
  std::thread consumer([&] {
    while (auto f = slot.take(std::chrono::seconds(10))) {
      received.push_back(f->sequence);
      if (received.size() % 64 == 0) std::this_thread::sleep_for(milliseconds(1));  // slow
    }
  });
  for (std::uint64_t i = 0; i < kFrames; ++i) ASSERT_TRUE(slot.putWhenFree(frame(i)));
  slot.close();
  consumer.join();
  EXPECT_EQ(slot.dropped(), 0u);
  ASSERT_EQ(received.size(), kFrames);
  for (std::uint64_t i = 0; i < kFrames; ++i) EXPECT_EQ(received[i], i);
}

TEST(FrameSlot, CloseUnblocksAWaitingProducer) {
  FrameSlot slot;
  ASSERT_TRUE(slot.putWhenFree(frame(1)));
  std::thread producer([&] { EXPECT_FALSE(slot.putWhenFree(frame(2))); });
  std::this_thread::sleep_for(milliseconds(20));
  slot.close();
  producer.join();  // would wait for ever without the wake-up
  auto f = slot.take(milliseconds(0));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sequence, 1u);  // the frame put before close() is still handed out
}

}  // namespace
}  // namespace irpos::app
