// Bad requests, path traversal, limits, and clients that misbehave.
#include <gtest/gtest.h>
#include <malloc.h>

#include "hostile_client.hpp"
#include "test_server.hpp"

namespace irpos::dashboard::test {
namespace {

// Built with ASan or TSan (GCC's macros and Clang's __has_feature).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define IRPOS_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define IRPOS_TEST_SANITIZED 1
#endif
#endif
#ifdef IRPOS_TEST_SANITIZED
// The sanitizer runtimes' allocator statistics (sanitizer/allocator_interface.h, which not
// every GCC ships; the runtimes of both compilers export it).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// Heap bytes this process has allocated and not freed, kilobytes: what a backlog of queued
// messages or frames would grow. Under a sanitizer its allocator's own count (which leaves out
// ASan's quarantine of freed blocks), else glibc's (small chunks in use + mmapped chunks).
// RSS (residentKb) under ASan also holds the quarantine (freed blocks kept unusable, 256 MB by
// default) and both sanitizers' shadow memory, so it grows with allocation churn, not with what
// is held: only unsanitized builds bound it.
long heapInUseKb() {
#ifdef IRPOS_TEST_SANITIZED
  return static_cast<long>(__sanitizer_get_current_allocated_bytes() / 1024);
#else
  const struct mallinfo2 m = ::mallinfo2();
  return static_cast<long>((m.uordblks + m.hblkhd) / 1024);
#endif
}

std::string request(const std::string& method, const std::string& target,
                    const std::string& extra = "") {
  return method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra + "\r\n";
}

TEST(DashboardLimits, MalformedRequestsGet400AndOthersTheirCodes) {
  Server server;
  const auto port = server.port();
  EXPECT_EQ(rawStatus(port, "GARBAGE\r\n\r\n"), 400);
  EXPECT_EQ(rawStatus(port, "GET / HTTP/9.9\r\n\r\n"), 400);
  EXPECT_EQ(rawStatus(port, "GET / HTTP/1.1\r\nHost: x\r\nContent-Length: abc\r\n\r\n"), 400);
  EXPECT_EQ(rawStatus(port, "GET / HTTP/1.1\r\nBad Header\r\n\r\n"), 400);
  EXPECT_EQ(rawStatus(port, request("GET", "/no/such/page")), 404);
  EXPECT_EQ(rawStatus(port, request("POST", "/api/status", "Content-Length: 2\r\n") + "{}"), 405);
  EXPECT_EQ(rawStatus(port, request("DELETE", "/index.html")), 405);
  EXPECT_EQ(rawStatus(port, request("PUT", "/metrics", "Content-Length: 0\r\n")), 405);
  EXPECT_EQ(rawStatus(port, request("GET", "/ws")), 426);  // not an upgrade
  EXPECT_EQ(rawStatus(port, request("GET", "/stream.mjpg?fps=abc")), 400);
  EXPECT_EQ(rawStatus(port, request("GET", "/stream.mjpg?fps=0")), 400);
  EXPECT_EQ(rawStatus(port, request("GET", "/", "X-Big: " + std::string(10000, 'a') + "\r\n")),
            431);
  EXPECT_EQ(
      rawStatus(port, request("POST", "/", "Content-Length: 5000\r\n") + std::string(5000, 'x')),
      413);
  // The server is still fine.
  EXPECT_EQ(rawStatus(port, request("GET", "/")), 200);
}

TEST(DashboardLimits, PathTraversalIsRefused) {
  Server server;
  for (const std::string target : {"/../secret.txt",
                                   "/..%2fsecret.txt",
                                   "/%2e%2e/secret.txt",
                                   "/%2E%2E/secret.txt",
                                   "/.%2e/secret.txt",
                                   "/%2e./secret.txt",
                                   "/%2e%2e%2fsecret.txt",
                                   "/vendor/../../secret.txt",
                                   "/vendor/%2e%2e/%2e%2e/secret.txt",
                                   "/..%5csecret.txt",
                                   "/..\\secret.txt",
                                   "//etc/passwd",
                                   "/%2fetc%2fpasswd",
                                   "/%2Fetc/passwd",
                                   "/etc/passwd",
                                   "/./index.html",
                                   "/index.html%00.js",
                                   "/%252e%252e/secret.txt",
                                   "http://127.0.0.1/../secret.txt",
                                   "../secret.txt",
                                   "/.secret"}) {
    std::string body;
    const int status = rawStatus(server.port(), request("GET", target), &body);
    EXPECT_TRUE(status == 400 || status == 404) << target << " -> " << status;
    EXPECT_EQ(body.find("SECRET-OUTSIDE-ROOT"), std::string::npos) << target;
    EXPECT_EQ(body.find("root:"), std::string::npos) << target;
  }
  // An absolute path given as the whole file: not outside the root either.
  std::string body;
  EXPECT_NE(rawStatus(server.port(), request("GET", server.web().secretPath()), &body), 200);
  EXPECT_EQ(body.find("SECRET-OUTSIDE-ROOT"), std::string::npos);
}

// max_clients bounds the busy clients (streams here): one more request gets 503; a client slot
// held by an idle keep-alive connection is given to a new request instead (oldest first).
TEST(DashboardLimits, MaxClientsIsEnforcedAndSlotsComeBack) {
  DashboardOptions o;
  o.max_clients = 3;
  Server server(o);
  std::vector<std::unique_ptr<MjpegReader>> streams;
  for (int i = 0; i < 3; ++i) {
    streams.push_back(std::make_unique<MjpegReader>(server.port(), "/stream.mjpg"));
    ASSERT_TRUE(streams.back()->header());  // answered: it holds its slot now
  }
  EXPECT_EQ(rawStatus(server.port(), request("GET", "/")), 503);
  streams.pop_back();  // one leaves; the server notices the close
  int status = 0;
  for (int attempt = 0; attempt < 50 && status != 200; ++attempt) {
    std::this_thread::sleep_for(20ms);
    status = rawStatus(server.port(), request("GET", "/"));
  }
  EXPECT_EQ(status, 200);
  // The free slot taken by an idle keep-alive client, which a new request then evicts.
  Connection idle(server.port());
  ASSERT_FALSE(idle.write(request("GET", "/")));
  Response res;
  ASSERT_FALSE(idle.read(res));
  EXPECT_EQ(res.result_int(), 200);
  const auto metrics = get(server.port(), "/metrics").body();
  EXPECT_TRUE(idle.closedWithin(1s)) << "the idle keep-alive client kept its slot";
  EXPECT_GE(metric(metrics, "irpos_dashboard_clients_refused_total"), 1);
  EXPECT_GE(metric(metrics, "irpos_dashboard_clients_evicted_total"), 1);
}

TEST(DashboardLimits, IdleConnectionsAreClosed) {
  DashboardOptions o;
  o.idle_timeout = 300ms;
  Server server(o);
  Connection idle(server.port());
  // Nothing sent: the server closes it after the idle timeout (read gives EOF, not a timeout).
  const auto got = idle.readUntil("\r\n", 3s);
  EXPECT_FALSE(got.has_value());
  const auto metrics = get(server.port(), "/metrics").body();
  EXPECT_GE(metric(metrics, "irpos_dashboard_clients_timed_out_total"), 1);
}

TEST(DashboardLimits, ClientsThatNeverReadStayBoundedAndDoNotStallOthers) {
  DashboardOptions o;
  o.io_threads = 2;
  o.max_fps = 60;
  o.write_timeout = 500ms;
  o.idle_timeout = 20s;
  o.socket_send_buffer = 8192;  // else loopback autotuning buffers megabytes before a write waits
  Server server(o, 2ms);        // 500 frames/s
  server.startPublishing();
  // Warm up (encoder buffers, JSON), then measure.
  {
    MjpegReader warm(server.port(), "/stream.mjpg");
    ASSERT_TRUE(warm.header());
    ASSERT_TRUE(warm.part());
  }
  const long rss_before = residentKb();
  const long heap_before = heapInUseKb();

  // Clients with a tiny receive window that never read a byte after the request.
  MjpegReader stuck_mjpeg(server.port(), "/stream.mjpg", 2048);
  WsReader stuck_ws(server.port(), "/ws", 2048);
  ASSERT_FALSE(stuck_ws.handshakeError());
  const std::uint64_t published_when_stuck = server.published();
  // A good client meanwhile keeps getting fresh fixes.
  WsReader good(server.port());
  ASSERT_FALSE(good.handshakeError());
  const auto until = std::chrono::steady_clock::now() + 3s;
  int fixes = 0;
  while (std::chrono::steady_clock::now() < until) {
    const auto fix = good.nextOf("fix", 2s);
    ASSERT_TRUE(fix) << "the good client stalled";
    const auto seq = (*fix)["seq"].get<std::uint64_t>();
    EXPECT_LE(server.published() - seq, 200u) << "the good client got a stale fix";
    ++fixes;
  }
  EXPECT_GT(fixes, 30);
  MjpegReader good_mjpeg(server.port(), "/stream.mjpg?fps=20");
  ASSERT_TRUE(good_mjpeg.header());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(good_mjpeg.part());

  const auto metrics = get(server.port(), "/metrics").body();
  // The stuck WebSocket client's fixes were replaced, not queued (a queue replaces none). They
  // are replaced only until its write times out and it is closed (write_timeout, 0.5 s of
  // publishing): 300-360 of them idle, 93 at load 15 where the publisher makes fewer than the
  // 500/s asked for; so a floor well below either, not a share of what was published.
  EXPECT_GT(metric(metrics, "irpos_dashboard_ws_fixes_dropped_total"), 20)
      << server.published() - published_when_stuck << " fixes published since it stopped reading";
  // The stuck MJPEG client's write timed out and it was closed.
  EXPECT_GE(metric(metrics, "irpos_dashboard_clients_timed_out_total"), 1);
  // What the stuck clients make the server hold: bounded (no queue of fixes or frames).
  const long heap_after = heapInUseKb();
  EXPECT_LT(heap_after - heap_before, 30 * 1024)
      << "the heap in use grew from " << heap_before << " kB to " << heap_after << " kB";
  // And the whole process, where RSS means that (not under a sanitizer: see heapInUseKb).
  const long rss_after = residentKb();
  if (!kSanitized) {
    EXPECT_LT(rss_after - rss_before, 30 * 1024)
        << "RSS grew from " << rss_before << " kB to " << rss_after << " kB";
  }
}

// A viewer slower than the stream (one part per 400 ms against 30 fps) with a small receive
// window, as on a slow link: what it reads is the frame that was latest when it took the
// previous one, not the next of a backlog in the server's send buffer (without the drain gate
// the age grows by ~0.37 s per part, ~3 s by the eighth).
TEST(DashboardLimits, SlowViewerGetsTheLatestFrameNotABacklog) {
  DashboardOptions o;
  o.max_fps = 30;
  Server server(o, 10ms);  // 100 frames/s
  server.startPublishing();
  MjpegReader slow(server.port(), "/stream.mjpg?fps=30", 4096);
  ASSERT_TRUE(slow.header());
  std::vector<double> ages;
  std::vector<double> stamps;
  for (int i = 0; i < 8; ++i) {
    std::this_thread::sleep_for(400ms);
    const auto part = slow.part();
    ASSERT_TRUE(part);
    const double stamp = std::stod(part->headers.at("x-timestamp"));
    const double now =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    ages.push_back(now - stamp);
    stamps.push_back(stamp);
  }
  for (std::size_t i = 4; i < ages.size(); ++i) {
    EXPECT_LT(ages[i], 1.0) << "part " << i << " was " << ages[i] << " s old";
    // Frames in between were skipped, not queued: parts are ~a read interval apart.
    EXPECT_GT(stamps[i] - stamps[i - 1], 0.2) << "part " << i;
  }
  std::printf("slow viewer: part ages");
  for (double a : ages) std::printf(" %.2f", a);
  std::printf(" s\n");
}

// A WebSocket client on a slow link (a 4 kB receive window, reading 800 bytes every 100 ms:
// 8 kB/s, against ~45 kB/s of fixes) while the server's send buffer is as large as loopback
// autotuning makes it (1 MB): what it reads is recent (the fix latest when the link had room),
// not the next of a backlog in the kernel's send queue, and the fixes skipped are counted.
// Without the drain gate the age grows by ~0.8 s every second (~8 s by the end).
TEST(DashboardLimits, SlowWebSocketReaderGetsRecentFixesNotABacklog) {
  DashboardOptions o;
  o.socket_send_buffer = 1 << 20;
  Server server(o, 10ms);  // 100 fixes/s
  server.startPublishing();
  Connection slow(server.port(), 4096);
  ASSERT_FALSE(slow.write(wsUpgrade()));
  const auto head = slow.readUntil("\r\n\r\n");
  ASSERT_TRUE(head);
  ASSERT_EQ(head->rfind("HTTP/1.1 101", 0), 0u) << *head;
  std::string raw;
  std::vector<std::pair<double, double>> ages;  // (test time s, fix age s)
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  while (seconds() < 12) {
    std::this_thread::sleep_for(100ms);
    const auto got = slow.readSome(800, 2s);
    ASSERT_TRUE(got) << "the connection closed or stalled at " << seconds() << " s";
    raw += *got;
    while (const auto text = nextTextFrame(raw)) {
      const auto m = nlohmann::json::parse(*text);
      if (m["type"] != "fix") continue;
      const double now_ns =
          static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count());
      ages.emplace_back(seconds(), (now_ns - m["stamp_ns"].get<double>()) * 1e-9);
    }
  }
  ASSERT_GT(ages.size(), 20u);
  double worst_late = 0;
  for (const auto& [t, age] : ages) {
    if (t > 6) worst_late = std::max(worst_late, age);
  }
  EXPECT_LT(worst_late, 2.5) << "fixes read after 6 s were up to " << worst_late << " s old";
  const auto metrics = get(server.port(), "/metrics").body();
  EXPECT_GT(metric(metrics, "irpos_dashboard_ws_fixes_dropped_total"), 100);
  std::printf("slow WebSocket reader: %zu fixes, last age %.2f s, worst after 6 s %.2f s\n",
              ages.size(), ages.back().second, worst_late);
}

}  // namespace
}  // namespace irpos::dashboard::test
