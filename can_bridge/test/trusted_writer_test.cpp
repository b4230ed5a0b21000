#include "irpos/can/trusted_writer.hpp"

#include <gtest/gtest.h>

namespace irpos::can {
namespace {

using Event = TrustedWriter::Event;

constexpr std::int64_t ms(std::int64_t v) {
  return v * 1'000'000;
}
constexpr std::chrono::milliseconds kLease{100};  // the reader's requested liveliness lease

TEST(TrustedWriter, LocksOntoTheFirstMatchedWriterAndRefusesOthers) {
  TrustedWriter t(kLease);
  EXPECT_EQ(t.snapshot().state(), "none");
  EXPECT_EQ(t.matched("service", ms(0)), Event::Locked);
  EXPECT_EQ(t.snapshot().state(), "trusted");
  EXPECT_EQ(t.matched("intruder", ms(10)), Event::Foreign);
  Event e = Event::None;
  EXPECT_TRUE(t.accept("service", ms(20), e));
  EXPECT_EQ(e, Event::None);
  EXPECT_FALSE(t.accept("intruder", ms(30), e));
  EXPECT_EQ(e, Event::None);  // already reported when it matched
  EXPECT_FALSE(t.accept("intruder", ms(40), e));
  const WriterTrust s = t.snapshot();
  EXPECT_EQ(s.trusted, "service");
  EXPECT_EQ(s.refused_samples, 2u);
  EXPECT_EQ(s.foreign_writers, 1u);
  EXPECT_EQ(s.foreign_seen, 1u);
  EXPECT_EQ(s.state(), "conflict");
  EXPECT_FALSE(t.unmatched("intruder", ms(50)));
  EXPECT_EQ(t.snapshot().state(), "trusted");
}

TEST(TrustedWriter, ASampleBeforeItsMatchLocksAndAnUnknownWriterIsReportedOnce) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  EXPECT_TRUE(t.accept("service", ms(0), e));
  EXPECT_EQ(e, Event::Locked);
  EXPECT_FALSE(t.accept("intruder", ms(10), e));
  EXPECT_EQ(e, Event::Foreign);
  EXPECT_FALSE(t.accept("intruder", ms(20), e));
  EXPECT_EQ(e, Event::None);
  EXPECT_EQ(t.matched("intruder", ms(30)), Event::None);
}

TEST(TrustedWriter, AGoneTrustedWriterIsReplacedByTheNextNewOneNotByARefusedOne) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.matched("service", ms(0));
  t.matched("intruder", ms(10));
  t.accept("service", ms(20), e);  // the service still sends after the intruder appeared
  EXPECT_TRUE(t.unmatched("service", ms(1000)));
  EXPECT_EQ(t.snapshot().state(), "none");
  EXPECT_FALSE(t.accept("intruder", ms(1010), e));  // still refused: it never becomes trusted
  EXPECT_EQ(t.matched("restarted_service", ms(1020)), Event::Locked);
  EXPECT_TRUE(t.accept("restarted_service", ms(1030), e));
  EXPECT_EQ(t.snapshot().state(), "conflict");  // the intruder is still matched
}

// A service killed without a goodbye stays matched until its lease ends; its restart matches
// before that. Refused as a second writer, it would never reach CAN again.
TEST(TrustedWriter, AWriterAfterTheTrustedOneLostItsLivelinessTakesItsPlace) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.matched("service", ms(0));
  t.matched("intruder", ms(10));  // while the service is alive: refused for good
  t.accept("service", ms(30), e);
  t.livelinessLost("service", ms(200));
  EXPECT_FALSE(t.accept("intruder", ms(210), e));
  EXPECT_EQ(t.matched("restarted_service", ms(220)), Event::Locked);
  EXPECT_TRUE(t.accept("restarted_service", ms(230), e));
  EXPECT_FALSE(t.accept("service", ms(240), e));  // the old one, should it come back, is refused
  EXPECT_FALSE(t.unmatched("service", ms(20000)));
}

// The order seen in can_uml_bridge_run: the service is killed at 1000 ms, its restart's first
// sample arrives at 1083 ms, and the old writer's loss is reported only at 1100 ms (a lease after
// its last assertion). Refused for good, the restart never reached CAN: 56 s without a fix.
TEST(TrustedWriter, ARestartSeenJustBeforeTheOldWritersLossTakesItsPlaceAtTheLoss) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.matched("service", ms(0));
  EXPECT_TRUE(t.accept("service", ms(1000), e));  // its last sample before the kill
  EXPECT_FALSE(t.accept("restarted_service", ms(1083), e));
  EXPECT_EQ(e, Event::Foreign);  // the old one still counts as alive: refused for now
  t.livelinessLost("service", ms(1100));
  EXPECT_TRUE(t.accept("restarted_service", ms(1101), e));
  EXPECT_EQ(e, Event::Locked);
  EXPECT_EQ(t.snapshot().trusted, "restarted_service");
  EXPECT_FALSE(t.unmatched("service", ms(21000)));  // the participant lease ends much later
  EXPECT_FALSE(t.accept("service", ms(21010), e));
  EXPECT_EQ(t.matched("intruder", ms(22000)), Event::Foreign);
  EXPECT_EQ(t.snapshot().foreign_seen, 3u);  // the restart (once), the old service, the intruder
}

// A writer that appeared while the trusted one still sent is an intruder, even if the trusted
// one dies a moment later: its loss does not open the door to it.
TEST(TrustedWriter, AWriterSeenWhileTheTrustedOneStillSentStaysRefusedAfterItsLoss) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.matched("service", ms(0));
  t.accept("service", ms(1000), e);
  EXPECT_EQ(t.matched("intruder", ms(1010)), Event::Foreign);
  t.accept("service", ms(1016), e);  // alive after the intruder appeared
  t.livelinessLost("service", ms(1120));
  EXPECT_FALSE(t.accept("intruder", ms(1121), e));
  EXPECT_EQ(e, Event::None);
  EXPECT_EQ(t.matched("restarted_service", ms(1500)), Event::Locked);
}

// Liveliness is asserted without samples (a service whose camera stalls): a writer that
// appeared during such a silence, more than a lease before the loss, stays refused.
TEST(TrustedWriter, AWriterSeenMoreThanALeaseBeforeTheLossStaysRefused) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.accept("service", ms(0), e);
  EXPECT_FALSE(t.accept("intruder", ms(5000), e));
  t.livelinessLost("service", ms(10000));
  EXPECT_FALSE(t.accept("intruder", ms(10001), e));
}

// Two writers that appeared in the silence: the first to send is trusted, the other is refused
// (and not reported again).
TEST(TrustedWriter, OfTwoWritersSeenInTheSilenceTheFirstToSendIsTrusted) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.accept("service", ms(1000), e);
  EXPECT_EQ(t.matched("a", ms(1050)), Event::Foreign);
  EXPECT_EQ(t.matched("b", ms(1060)), Event::Foreign);
  t.livelinessLost("service", ms(1100));
  EXPECT_TRUE(t.accept("b", ms(1101), e));
  EXPECT_EQ(e, Event::Locked);
  EXPECT_FALSE(t.accept("a", ms(1102), e));
  EXPECT_EQ(e, Event::None);
  EXPECT_EQ(t.snapshot().foreign_seen, 2u);
  EXPECT_EQ(t.snapshot().state(), "conflict");
}

// On a loaded machine liveliness is lost for a moment while the service still runs. Once it
// is heard again, it was alive after the writers a loss reprieved: they are intruders again.
TEST(TrustedWriter, ALossThatEndsWithoutAHandOverTakesTheReprieveBack) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.accept("service", ms(1000), e);
  EXPECT_FALSE(t.accept("intruder", ms(1050), e));
  t.livelinessLost("service", ms(1100));  // the intruder is reprieved, but is silent
  EXPECT_TRUE(t.accept("service", ms(1160), e));
  t.livelinessLost("service", ms(5000));  // the service dies long after
  EXPECT_FALSE(t.accept("intruder", ms(5001), e));
  EXPECT_EQ(t.snapshot().trusted, "service");
}

// The order seen in a fresh-clone CI run of can_uml_bridge_run: the service is killed, its
// writer's loss is reported 87 ms later, and 4.6 s later the restart appears. Fast DDS 2.9 named
// the old writer in the restart's "alive" event, which once made the old writer alive again:
// the restart was refused, and no fix reached CAN.
TEST(TrustedWriter, AnAliveEventNamingTheLostWriterDoesNotReviveIt) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.matched("service", ms(0));
  EXPECT_TRUE(t.accept("service", ms(1000), e));  // its last sample before the kill
  t.livelinessLost("service", ms(1087));
  EXPECT_EQ(t.matched("service", ms(5600)), Event::None);  // the handle of the restart's event
  EXPECT_TRUE(t.accept("restarted_service", ms(5636), e));
  EXPECT_EQ(e, Event::Locked);
  EXPECT_EQ(t.snapshot().trusted, "restarted_service");
}

// A loss under load that is only a loss: the trusted writer's own next sample is what makes it
// alive again, so a writer that appears after that sample is refused.
TEST(TrustedWriter, TheTrustedWritersOwnSampleMakesItAliveAgain) {
  TrustedWriter t(kLease);
  Event e = Event::None;
  t.accept("service", ms(0), e);
  t.livelinessLost("service", ms(200));
  EXPECT_TRUE(t.accept("service", ms(250), e));
  EXPECT_FALSE(t.accept("intruder", ms(260), e));
  EXPECT_EQ(e, Event::Foreign);
  EXPECT_EQ(t.snapshot().trusted, "service");
}

}  // namespace
}  // namespace irpos::can
