#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "graph/runtime/status_table.hpp"

namespace ptg::runtime {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

HostSnapshot host(const std::string& name, double offset_ms, std::int64_t received_ns) {
  HostSnapshot h;
  h.status.host(name);
  h.status.clock_offset_ms(offset_ms);
  h.status.cpu_percent(37.5);
  h.status.rss_bytes(120'000'000);
  ptg::msg::ComponentStatus c;
  c.name("detector1");
  c.type("detector.ground_based");
  c.state(ptg::msg::COMPONENT_RUNNING);
  ptg::msg::PortStatus p;
  p.topic("kinect1/points");
  p.is_input(true);
  p.messages_per_s(30);
  p.bytes_per_s(4.6e6);
  p.drops(3);
  p.latency_p50_ms(12.5);
  p.latency_p99_ms(40);
  c.ports().push_back(p);
  h.status.components().push_back(c);
  h.received_ns = received_ns;
  return h;
}

TEST(StatusTable, ShowsLivenessClockAndPorts) {
  const std::int64_t now = 100 * kSecond;
  const auto text = format_status_table(
      {host("client1", 4.2, now - kSecond / 2), host("client2", -80, now - 3 * kSecond)}, now);
  EXPECT_NE(text.find("client1      up     clock     +4.2 ms  cpu  37.5%  rss  120.0 MB"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("client2      LOST   clock    -80.0 ms (over 33 ms!)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  detector1            detector.ground_based    running"), std::string::npos)
      << text;
  EXPECT_NE(text.find("    in  kinect1/points                   30.0 msg/s     4.600 MB/s  "
                      "drops 3      p50   12.50 p99   40.00 ms"),
            std::string::npos)
      << text;
}

TEST(StatusTable, JsonCarriesEveryFieldForScripts) {
  const std::int64_t now = 100 * kSecond;
  auto h = host("client1", 4.2, now - kSecond / 2);
  h.status.malformed_samples(2);
  h.status.components()[0].restarts(1);
  const auto json = format_status_json({h, host("client2", -80, now - 3 * kSecond)}, now);
  EXPECT_NE(json.find("\"host\": \"client1\", \"graph\": \"\", \"up\": true, \"age_s\": 0.5, "
                      "\"clock_offset_ms\": 4.2, \"clock_warning\": false"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"host\": \"client2\", \"graph\": \"\", \"up\": false"), std::string::npos)
      << json;
  EXPECT_NE(json.find("\"clock_offset_ms\": -80, \"clock_warning\": true"), std::string::npos)
      << json;
  EXPECT_NE(json.find("\"malformed_samples\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"state\": \"running\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"restarts\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"direction\": \"in\", \"messages\": 0, \"messages_per_s\": 30"),
            std::string::npos)
      << json;
  EXPECT_EQ(format_status_json({}, now), "{\"hosts\": []}\n");
  const auto table = format_status_table({h}, now);
  EXPECT_NE(table.find("  malformed samples refused: 2"), std::string::npos) << table;
  EXPECT_NE(table.find("errors 0  restarts 1"), std::string::npos) << table;
}

// Seventeen hosts, as a rig of 16 clients: one line each, a line for the rig, and one line per
// thing that needs attention, each naming its host; the full view still shows every port.
TEST(StatusTable, ManyHostsGetASummaryWithWhatNeedsAttention) {
  const std::int64_t now = 100 * kSecond;
  std::vector<HostSnapshot> hosts;
  hosts.reserve(17);
  for (int i = 0; i < 17; ++i) {
    hosts.push_back(host(i == 0 ? "master" : "client" + std::to_string(i), 1.0, now - kSecond / 2));
  }
  std::sort(hosts.begin(), hosts.end(), [](const auto& a, const auto& b) {
    return std::string(a.status.host()) < std::string(b.status.host());  // as a std::map has them
  });
  const auto at = [&](const std::string& name) -> HostSnapshot& {
    return *std::find_if(hosts.begin(), hosts.end(),
                         [&](const auto& h) { return std::string(h.status.host()) == name; });
  };
  for (auto& h : hosts) {
    h.status.components()[0].ports()[0].drops(0);
  }
  at("client5").received_ns = now - 3 * kSecond;  // silent
  at("client7").status.clock_offset_ms(45);       // over the graph's 40 ms below
  auto& failed = at("client9").status.components()[0];
  failed.state(ptg::msg::COMPONENT_FAILED);
  failed.errors(2);
  failed.last_error("no camera_info");
  at("client11").status.components()[0].ports()[0].drops(12);
  at("client11").status.components()[0].ports()[0].latency_p99_ms(95);
  for (const auto* busy : {"client12", "client13", "client14", "client15"}) {
    at(busy).status.components()[0].ticks_skipped(busy[7] == '3' ? 9 : 2);
  }
  const auto text = format_status_table(hosts, now, {.clock_limit_ms = 40});
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 17 + 1 + 1 + 5) << text;
  EXPECT_NE(text.find("client3      up         +1.0   37.5   120.0  1 running                   "
                      "30.0       0.0      0  40.0 ms kinect1/points"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("client7      up       +45.0!"), std::string::npos) << text;
  // In the order people count, whatever order the statuses came in.
  EXPECT_LT(text.find("client2 "), text.find("client10 ")) << text;
  EXPECT_LT(text.find("client16 "), text.find("master ")) << text;
  EXPECT_NE(text.find("client9      up         +1.0   37.5   120.0  1 FAILED"), std::string::npos)
      << text;
  EXPECT_NE(text.find("17 hosts: 16 up, 1 LOST; 16 of 17 components running; 12 input drops; "
                      "worst input p99 95.0 ms (client11: kinect1/points)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  client5: LOST, its last status 3.0 s ago\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  client7: clock +45.0 ms from the master, over 40 ms\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  client9: detector1 (detector.ground_based) FAILED, errors 2, last: no "
                      "camera_info\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  client11: detector1 in kinect1/points: 12 dropped\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  ticks skipped: 15 by 4 components (most: client13 detector1 9, client12 "
                      "detector1 2, client14 detector1 2)\n"),
            std::string::npos)
      << text;
  // A healthy rig says so; a few hosts get the full table unless the summary is asked for.
  const std::vector<HostSnapshot> healthy{at("client1"), at("client2"), at("client3")};
  EXPECT_NE(format_status_table(healthy, now, {.view = StatusView::kSummary})
                .find("3 hosts: 3 up, 0 LOST; 3 of 3 components running; 0 input drops"),
            std::string::npos);
  EXPECT_NE(format_status_table(healthy, now, {.view = StatusView::kSummary})
                .find("nothing needs attention"),
            std::string::npos);
  EXPECT_NE(format_status_table(healthy, now).find("    in  kinect1/points"), std::string::npos);
  EXPECT_NE(format_status_table(hosts, now, {.view = StatusView::kFull}).find("(over 33 ms!)"),
            std::string::npos);
}

}  // namespace
}  // namespace ptg::runtime
