// Runs INSIDE user-mode-linux (tests/system/can_uml/init.sh starts it as the test): the real
// chain irpos-service (sim:) -> DDS -> irpos-can-bridge -> vcan0, recorded by candump -L, and
// the published fixes recorded by a DDS reader of its own. It drives the failures: SIGKILL of
// the service, vcan0 down/up, vcan0 deleted/re-added, and writes what happened when (wall
// clock, as candump stamps frames) to --out for the candied check on the host
// (can_uml_check.test.mjs), which decodes the frames with the DBC and compares.
// --bench-seconds N instead runs the service and the bridge with --latency-report for N s.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"
#include "irpos_msgs/msg/FixPubSubTypes.h"

namespace {

using namespace irpos::testing;
using namespace std::chrono_literals;

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A steady-clock arrival as wall-clock seconds (candump's clock).
double toWall(Clock::time_point t) {
  return wallNow() - std::chrono::duration<double>(Clock::now() - t).count();
}

// candump runs under stdbuf -oL: every frame is in its log file even if it is killed.
// argv through /bin/sh so stdout/stderr go to a file; exec keeps the pid (and the group).
std::vector<std::string> toFile(const std::vector<std::string>& argv, const std::string& path) {
  std::string cmd = "exec";
  for (const auto& a : argv) cmd += " '" + a + "'";
  cmd += " > '" + path + "' 2>&1";
  return {"/bin/sh", "-c", cmd};
}

bool sh(const std::string& cmd) {
  std::printf("+ %s\n", cmd.c_str());
  std::fflush(stdout);
  return std::system(cmd.c_str()) == 0;
}

// GET http://127.0.0.1:port/path, HTTP/1.0 so the server closes: the body, or "" on any error.
std::string httpGet(std::uint16_t port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval timeout{2, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  std::string response;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) == 0) {
    const std::string request = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buf[4096];
      ssize_t n = 0;
      while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0)
        response.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  const auto body = response.find("\r\n\r\n");
  return body == std::string::npos ? "" : response.substr(body + 4);
}

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  std::fflush(stdout);
  if (!ok) ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"irpos CAN system test driver (runs inside user-mode-linux)"};
  std::string service_exe, bridge_exe, xml, out;
  int bench_seconds = 0;
  cli.add_option("--service", service_exe)->required();
  cli.add_option("--bridge", bridge_exe)->required();
  cli.add_option("--xml-profiles", xml)->required();
  cli.add_option("--out", out)->required();
  cli.add_option("--bench-seconds", bench_seconds);
  CLI11_PARSE(cli, argc, argv);

  const std::string domain = std::to_string(testDomain());
  const std::vector<std::string> service_args{service_exe,   "--source",    "sim:figure_eight",
                                              "--domain-id", domain,        "--xml-profiles",
                                              xml,           "--log-level", "warn"};
  std::vector<std::string> bridge_args{bridge_exe,    "--interface", "vcan0",
                                       "--domain-id", domain,        "--xml-profiles",
                                       xml,           "--log-level", "info"};

  if (bench_seconds > 0) {
    bridge_args.push_back("--latency-report");
    bridge_args.push_back(out + "/latency.json");
    ChildProcess bridge(toFile(bridge_args, out + "/bridge.log"));
    std::this_thread::sleep_for(1s);
    ChildProcess service(toFile(service_args, out + "/service.log"));
    std::this_thread::sleep_for(std::chrono::seconds(bench_seconds));
    bridge.kill(SIGTERM);
    const auto st = bridge.waitExit(20s);
    check(st && WIFEXITED(*st) && WEXITSTATUS(*st) == 0, "bridge stopped cleanly on SIGTERM");
    check(std::filesystem::exists(out + "/latency.json"), "latency report written");
    return failures == 0 ? 0 : 1;
  }

  Collector<irpos_msgs::msg::Fix> fixes;
  Collector<irpos_msgs::msg::CanStatus> can_status;
  Reader reader(testDomain());
  reader.subscribe(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix", &fixes);
  reader.subscribe(new irpos_msgs::msg::CanStatusPubSubType(), "rt/irpos/can_status", &can_status);
  nlohmann::json events;

  auto candump = std::make_unique<ChildProcess>(toFile(
      {"/usr/bin/stdbuf", "-oL", "/usr/bin/candump", "-L", "-D", "vcan0"}, out + "/dump.log"));
  ChildProcess bridge(toFile(bridge_args, out + "/bridge.log"));
  std::this_thread::sleep_for(1s);  // heartbeats without any fix first
  events["service_start"] = wallNow();
  auto service = std::make_unique<ChildProcess>(toFile(service_args, out + "/service.log"));

  check(fixes.waitFor([&] { return fixes.samples.size() >= 240; }, 60s),
        "the DDS recorder got 240 fixes from irpos-service");
  // check.test.mjs compares at least 150 complete groups before the kill with the recorded
  // fixes: on a loaded host the bridge's latest-wins slot skips fixes, so 240 recorded fixes do
  // not imply 150 sent (seen: 137). Wait for the sent count itself, with room for the load.
  check(can_status.waitFor(
            [&] {
              return !can_status.samples.empty() && can_status.samples.back().fixes_sent() >= 200;
            },
            60s),
        "rt/irpos/can_status reports >= 200 fixes sent");
  // The service's own dashboard (default 127.0.0.1:8080, UML's own loopback) shows the bridge:
  // irpos-service reads irpos/can_status for its CAN panel.
  nlohmann::json can;
  for (int i = 0; i < 50; ++i) {
    const std::string body = httpGet(8080, "/api/status");
    can = nlohmann::json::parse(body, nullptr, false).value("can", nlohmann::json());
    if (can.is_object() && can.value("state", "") == "ok" && can.value("sent", 0) > 0) break;
    std::this_thread::sleep_for(200ms);
  }
  std::printf("dashboard /api/status can: %s\n", can.dump().c_str());
  check(can.is_object() && can.value("state", "") == "ok" && can.value("sent", 0) > 0 &&
            can.value("interface", "") == "vcan0",
        "irpos-service's /api/status shows the bridge on vcan0: state ok, fixes sent");

  // 1. The service dies without a goodbye: status frames must turn STALE/INVALID.
  events["kill"] = wallNow();
  service->kill(SIGKILL);
  std::this_thread::sleep_for(1500ms);

  // 2. It comes back: OK again.
  events["restart"] = wallNow();
  service = std::make_unique<ChildProcess>(toFile(service_args, out + "/service2.log"));
  const std::size_t before = fixes.count();
  check(fixes.waitFor([&] { return fixes.samples.size() >= before + 120; }, 60s),
        "fixes again after the restart");
  // The bridge discovers the new writer on its own schedule, which under an emulated kernel on a
  // loaded host can lag the recorder's by seconds: the link goes down only once the bridge has
  // forwarded fixes of the restarted service (the host check wants >= 60 groups before it).
  std::uint64_t sent_at_restart = 0;
  {
    std::lock_guard lock(can_status.mutex);
    sent_at_restart = can_status.samples.back().fixes_sent();
  }
  check(can_status.waitFor(
            [&] { return can_status.samples.back().fixes_sent() >= sent_at_restart + 120; }, 30s),
        "rt/irpos/can_status: > 120 more fixes sent after the restart");

  // 3. vcan0 down for 1 s, then up: the bridge reopens by itself.
  // Times are taken after a command returned or before it starts, so the windows checked on
  // the host hold even when the (single-CPU, emulated) kernel stalls under host load.
  check(sh("ip link set vcan0 down"), "vcan0 down");
  events["link_down"] = wallNow();  // down from here on
  std::this_thread::sleep_for(1s);
  events["link_up_issued"] = wallNow();  // still down until here
  check(sh("ip link set vcan0 up"), "vcan0 up");
  events["link_up"] = wallNow();
  std::this_thread::sleep_for(3s);

  // 4. vcan0 deleted (ENODEV) and added again: a new ifindex, the socket must be reopened.
  candump->kill(SIGTERM);
  candump->waitExit(5s);
  events["link_del"] = wallNow();
  check(sh("ip link del dev vcan0"), "vcan0 deleted");
  std::this_thread::sleep_for(1s);
  check(sh("ip link add dev vcan0 type vcan && ip link set up vcan0"), "vcan0 added again");
  events["link_add"] = wallNow();
  candump = std::make_unique<ChildProcess>(toFile(
      {"/usr/bin/stdbuf", "-oL", "/usr/bin/candump", "-L", "-D", "vcan0"}, out + "/dump2.log"));
  std::this_thread::sleep_for(4s);

  check(can_status.waitFor(
            [&] {
              const auto& s = can_status.samples.back();
              return s.reconnects() >= 2 && s.link_state() == "up" && s.bridge_state() == 0;
            },
            10s),
        "rt/irpos/can_status: >= 2 reconnects, link up, state OK");
  events["end"] = wallNow();

  // The same bridge process all along: never restarted, stops cleanly.
  check(bridge.running(), "the bridge is still the process started at the beginning");
  bridge.kill(SIGTERM);
  const auto st = bridge.waitExit(10s);
  check(st && WIFEXITED(*st) && WEXITSTATUS(*st) == 0, "the bridge stopped cleanly on SIGTERM");
  service->kill(SIGKILL);
  candump->kill(SIGTERM);
  candump->waitExit(5s);

  nlohmann::json fix_log = nlohmann::json::array();
  {
    std::lock_guard lock(fixes.mutex);
    for (std::size_t i = 0; i < fixes.samples.size(); ++i) {
      const auto& f = fixes.samples[i];
      fix_log.push_back(
          {{"t", toWall(fixes.arrivals[i])},
           {"seq", f.frame_sequence()},
           {"status", f.status()},
           {"led_set", f.led_set()},
           {"pos", {f.position().x(), f.position().y(), f.position().z()}},
           {"quat",
            {f.orientation().w(), f.orientation().x(), f.orientation().y(), f.orientation().z()}}});
    }
  }
  nlohmann::json last_status;
  {
    std::lock_guard lock(can_status.mutex);
    const auto& s = can_status.samples.back();
    last_status = {{"fixes_received", s.fixes_received()},  {"fixes_sent", s.fixes_sent()},
                   {"fixes_dropped", s.fixes_dropped()},    {"frames_sent", s.frames_sent()},
                   {"write_errors", s.write_errors()},      {"reconnects", s.reconnects()},
                   {"link_state", s.link_state()},          {"last_error", s.last_error()},
                   {"bridge_state", s.bridge_state()},      {"fix_age_s", s.fix_age_s()},
                   {"publisher_alive", s.publisher_alive()}};
  }
  std::printf("can_status at the end: %s\n", last_status.dump().c_str());
  std::ofstream(out + "/fixes.json") << fix_log.dump() << "\n";
  std::ofstream(out + "/events.json")
      << nlohmann::json{{"events", events}, {"can_status", last_status}}.dump(2) << "\n";
  std::printf("%d failure(s)\n", failures);
  return failures == 0 ? 0 : 1;
}
