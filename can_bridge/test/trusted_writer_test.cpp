#include "irpos/can/trusted_writer.hpp"

#include <gtest/gtest.h>

namespace irpos::can {
namespace {

using Event = TrustedWriter::Event;

TEST(TrustedWriter, LocksOntoTheFirstMatchedWriterAndRefusesOthers) {
  TrustedWriter t;
  EXPECT_EQ(t.snapshot().state(), "none");
  EXPECT_EQ(t.matched("service"), Event::Locked);
  EXPECT_EQ(t.snapshot().state(), "trusted");
  EXPECT_EQ(t.matched("intruder"), Event::Foreign);
  Event e = Event::None;
  EXPECT_TRUE(t.accept("service", e));
  EXPECT_EQ(e, Event::None);
  EXPECT_FALSE(t.accept("intruder", e));
  EXPECT_EQ(e, Event::None);  // already reported when it matched
  EXPECT_FALSE(t.accept("intruder", e));
  const WriterTrust s = t.snapshot();
  EXPECT_EQ(s.trusted, "service");
  EXPECT_EQ(s.refused_samples, 2u);
  EXPECT_EQ(s.foreign_writers, 1u);
  EXPECT_EQ(s.foreign_seen, 1u);
  EXPECT_EQ(s.state(), "conflict");
  EXPECT_FALSE(t.unmatched("intruder"));
  EXPECT_EQ(t.snapshot().state(), "trusted");
}

TEST(TrustedWriter, ASampleBeforeItsMatchLocksAndAnUnknownWriterIsReportedOnce) {
  TrustedWriter t;
  Event e = Event::None;
  EXPECT_TRUE(t.accept("service", e));
  EXPECT_EQ(e, Event::Locked);
  EXPECT_FALSE(t.accept("intruder", e));
  EXPECT_EQ(e, Event::Foreign);
  EXPECT_FALSE(t.accept("intruder", e));
  EXPECT_EQ(e, Event::None);
  EXPECT_EQ(t.matched("intruder"), Event::None);
}

TEST(TrustedWriter, AGoneTrustedWriterIsReplacedByTheNextNewOneNotByARefusedOne) {
  TrustedWriter t;
  t.matched("service");
  t.matched("intruder");
  EXPECT_TRUE(t.unmatched("service"));
  EXPECT_EQ(t.snapshot().state(), "none");
  Event e = Event::None;
  EXPECT_FALSE(t.accept("intruder", e));  // still refused: it never becomes the trusted one
  EXPECT_EQ(t.matched("restarted_service"), Event::Locked);
  EXPECT_TRUE(t.accept("restarted_service", e));
  EXPECT_EQ(t.snapshot().state(), "conflict");  // the intruder is still matched
}

// A service killed without a goodbye stays matched until its lease ends; its restart matches
// before that. Refused as a second writer, it would never reach CAN again.
TEST(TrustedWriter, AWriterAfterTheTrustedOneLostItsLivelinessTakesItsPlace) {
  TrustedWriter t;
  t.matched("service");
  t.matched("intruder");  // while the service is alive: refused for good
  t.livelinessChanged("service", false);
  Event e = Event::None;
  EXPECT_FALSE(t.accept("intruder", e));
  EXPECT_EQ(t.matched("restarted_service"), Event::Locked);
  EXPECT_TRUE(t.accept("restarted_service", e));
  EXPECT_FALSE(t.accept("service", e));  // the old one, should it come back, is refused
  EXPECT_FALSE(t.unmatched("service"));
}

}  // namespace
}  // namespace irpos::can
