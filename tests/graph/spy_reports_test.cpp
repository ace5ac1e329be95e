// The spy's model of a rig (RigView), its reports and `spy echo`'s decoding and filters, on
// hand-made discovery data and statuses: no DDS, no clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "graph/spy/echo.hpp"
#include "graph/spy/reports.hpp"
#include "graph/spy/rig_view.hpp"
#include "idl/msgs/serialize.hpp"
#include "tests/support/random_message.hpp"

namespace ptg::spy {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kT0 = 1'800'000'000 * kSecond;

Guid guid(std::uint8_t participant, std::uint8_t entity = 0xc1) {
  Guid g{};
  g[0] = 0x01;  // eProsima's vendor bytes
  g[1] = 0x0f;
  g[11] = participant;
  g[15] = entity;
  return g;
}

ParticipantInfo ptgraph_participant(std::uint8_t id, const std::string& host) {
  ParticipantInfo p;
  p.guid = guid(id);
  p.ptgraph = graph::ParticipantIdentity{"demo", host, 100U, graph::ParticipantRole::kHost};
  return p;
}

msg::HostStatus status_of(const std::string& host, const std::string& hash,
                          const std::string& addresses) {
  msg::HostStatus s;
  s.host(host);
  s.graph("demo");
  s.machine("vm (" + addresses + ")");
  s.version("1.2.3");
  s.graph_hash(hash);
  s.pid(100);
  return s;
}

msg::Heartbeat heartbeat_of(const std::string& host) {
  msg::Heartbeat h;
  h.host(host);
  h.pid(100);
  h.machine("vm");
  return h;
}

SpyContext context_of(const RigView& view, std::int64_t now_ns) {
  SpyContext c;
  c.view = &view;
  c.now_ns = now_ns;
  return c;
}

TEST(Incompatibility, NamesThePolicyAndBothSides) {
  QosSummary writer;
  QosSummary reader;
  reader.reliable = true;
  const auto why = incompatibility("ptg::msg::Tracks", writer, "ptg::msg::Tracks", reader);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("reliability"), std::string::npos) << *why;
  EXPECT_NE(why->find("best-effort"), std::string::npos) << *why;

  writer.reliable = true;
  EXPECT_FALSE(incompatibility("ptg::msg::Tracks", writer, "ptg::msg::Tracks", reader));

  reader.durability = QosSummary::Durability::kTransientLocal;
  const auto durability = incompatibility("ptg::msg::Tracks", writer, "ptg::msg::Tracks", reader);
  ASSERT_TRUE(durability);
  EXPECT_NE(durability->find("durability"), std::string::npos) << *durability;

  reader.durability = QosSummary::Durability::kVolatile;
  const auto type = incompatibility("ptg::msg::Tracks", writer, "ptg::msg::Detections", reader);
  ASSERT_TRUE(type);
  EXPECT_NE(type->find("ptg::msg::Detections"), std::string::npos) << *type;

  reader.partitions = {"lab"};
  const auto partition = incompatibility("ptg::msg::Tracks", writer, "ptg::msg::Tracks", reader);
  ASSERT_TRUE(partition);
  EXPECT_NE(partition->find("partition"), std::string::npos) << *partition;
}

TEST(RigView, AHostSilentPastLostAfterIsLostThenReturned) {
  RigView view(1'500'000'000);
  view.heartbeat_received("demo", heartbeat_of("client1"), kT0);
  view.advance(kT0 + 1'400'000'000);
  EXPECT_FALSE(view.hosts().at({"demo", "client1"}).lost);
  view.advance(kT0 + 1'600'000'000);
  const auto& lost = view.hosts().at({"demo", "client1"});
  EXPECT_TRUE(lost.lost);
  EXPECT_EQ(lost.lost_since_ns, kT0);
  view.heartbeat_received("demo", heartbeat_of("client1"), kT0 + 5 * kSecond);
  const auto& back = view.hosts().at({"demo", "client1"});
  EXPECT_FALSE(back.lost);
  EXPECT_EQ(back.returns, 1U);
  EXPECT_EQ(back.returned_at_ns, kT0 + 5 * kSecond);
}

// Three hosts up, heard now; client2's graph files differ.
RigView three_hosts(std::int64_t now_ns) {
  RigView view;
  const std::vector<std::pair<std::string, std::string>> hosts = {
      {"master", "10.0.1.1"}, {"client1", "10.0.1.2"}, {"client2", "10.0.1.3"}};
  std::uint8_t id = 1;
  for (const auto& [host, address] : hosts) {
    view.participant_seen(ptgraph_participant(id++, host), now_ns);
    view.heartbeat_received("demo", heartbeat_of(host), now_ns);
    view.status_received(
        status_of(host, host == "client2" ? "00000000000000ff" : "0123456789abcdef", address),
        now_ns);
  }
  return view;
}

TEST(HostRows, TheHostWhoseGraphFilesDifferIsFlagged) {
  const auto view = three_hosts(kT0);
  const auto rows = host_rows(context_of(view, kT0));
  ASSERT_EQ(rows.size(), 3U);
  for (const auto& r : rows) {
    EXPECT_EQ(r.differs, r.host == "client2") << r.host;
    EXPECT_TRUE(r.up) << r.host;
    EXPECT_EQ(r.vendor, "ptgraph (Fast DDS)");
  }
  const std::string table = format_hosts(rows, false);
  EXPECT_NE(table.find("* version or graph files unlike"), std::string::npos) << table;
}

TEST(CheckRig, HealthyDegradedBroken) {
  auto view = three_hosts(kT0);
  view.status_received(status_of("client2", "0123456789abcdef", "10.0.1.3"), kT0);
  auto findings = check_rig(context_of(view, kT0));
  EXPECT_EQ(check_exit_status(findings), 0) << format_findings(findings, false, kT0);
  const std::string json = format_findings(findings, true, kT0);
  EXPECT_NE(json.find(R"("verdict": "healthy", "status": 0, "findings": 0, "time_ns": )" +
                      std::to_string(kT0)),
            std::string::npos)
      << json;

  // Another program's participant: degraded.
  ParticipantInfo other;
  other.guid = guid(9);
  other.guid[0] = 0x01;
  other.guid[1] = 0x10;  // Cyclone DDS (ADLINK/ZettaScale)
  other.process = "ddsperf";
  other.pid = 4242;
  other.hostname = "vm";
  other.addresses = "udp/10.0.1.2:7410@3";
  view.participant_seen(other, kT0);
  findings = check_rig(context_of(view, kT0));
  EXPECT_EQ(check_exit_status(findings), 3) << format_findings(findings, false, kT0);

  // An Image written on the LAN: broken, named with the host its address belongs to.
  EndpointInfo image;
  image.guid = guid(9, 0x02);
  image.participant = other.guid;
  image.writer = true;
  image.topic = "camera/raw";
  image.type = "ptg::msg::Image";
  view.endpoint_seen(image);
  findings = check_rig(context_of(view, kT0));
  EXPECT_EQ(check_exit_status(findings), 4);
  const std::string text = format_findings(findings, false, kT0);
  EXPECT_NE(text.find("broken: topic camera/raw: heavy type Image on the LAN, written on host "
                      "client1 (ddsperf 4242)"),
            std::string::npos)
      << text;

  // A host silent for 2 s: broken, named.
  view.advance(kT0 + 2 * kSecond);
  findings = check_rig(context_of(view, kT0 + 2 * kSecond));
  const std::string lost = format_findings(findings, false, kT0 + 2 * kSecond);
  EXPECT_NE(lost.find("broken: host master: lost since"), std::string::npos) << lost;
}

TEST(TopicRows, AReaderMatchingNoWriterIsReportedWithBothSides) {
  auto view = three_hosts(kT0);
  EndpointInfo writer;
  writer.guid = guid(2, 0x02);
  writer.participant = guid(2);
  writer.writer = true;
  writer.topic = "ptg/demo/detections";
  writer.type = "ptg::msg::Detections";
  EndpointInfo reader = writer;
  reader.guid = guid(1, 0x07);
  reader.participant = guid(1);
  reader.writer = false;
  reader.qos.reliable = true;
  view.endpoint_seen(writer);
  view.endpoint_seen(reader);
  const auto rows = topic_rows(context_of(view, kT0));
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].graph_topic, "detections");
  ASSERT_FALSE(rows[0].problems.empty());
  EXPECT_NE(rows[0].problems[0].find("reader on host master (ptgraph run 100) matches no "
                                     "writer; writer on host client1 (ptgraph run 100): "
                                     "reliability"),
            std::string::npos)
      << rows[0].problems[0];
  // Matched: the writer is read, nothing to report.
  reader.qos.reliable = false;
  view.endpoint_seen(reader);
  const auto matched = topic_rows(context_of(view, kT0));
  EXPECT_TRUE(matched[0].problems.empty());
  EXPECT_TRUE(matched[0].notes.empty());
}

TEST(Bandwidth, WriterSideRatesPerHostPairAgainstTheBudget) {
  auto view = three_hosts(kT0);
  // client1 writes 10 messages of 100 bytes a second on detections, which master reads.
  auto s = *view.hosts().at({"demo", "client1"}).status;
  msg::ComponentStatus comp;
  comp.name("people_a");
  msg::PortStatus port;
  port.port("detections");
  port.topic("detections");
  port.is_input(false);
  port.messages_per_s(10);
  port.bytes_per_s(1000);
  comp.ports().push_back(port);
  s.components().push_back(comp);
  view.status_received(s, kT0);
  EndpointInfo reader;
  reader.guid = guid(1, 0x07);
  reader.participant = guid(1);
  reader.topic = "ptg/demo/detections";
  reader.type = "ptg::msg::Detections";
  view.endpoint_seen(reader);
  const auto bw = bandwidth(context_of(view, kT0));
  const LinkRow* link = nullptr;
  for (const auto& l : bw.links) {
    if (l.from == "client1" && l.to == "master") link = &l;
  }
  ASSERT_NE(link, nullptr);
  EXPECT_NEAR(link->payload_mbps, 0.008, 1e-9);
  // Each 100-byte sample in one datagram with 64 bytes of RTPS and UDP and 34 of IP and
  // Ethernet, plus 33 announcements of 566 bytes every 3 s.
  EXPECT_NEAR(link->wire_mbps, (10 * 198 + 33 * 566 / 3.0) * 8 / 1e6, 1e-9);
  EXPECT_EQ(link->topics, std::vector<std::string>{"detections"});
  EXPECT_FALSE(bw.over_budget);
  // What client1 writes, and of it what goes to the LAN: here all of it, to one host.
  const auto client1 = std::find_if(bw.hosts.begin(), bw.hosts.end(),
                                    [](const HostTraffic& h) { return h.host == "client1"; });
  ASSERT_NE(client1, bw.hosts.end());
  EXPECT_NEAR(client1->written_mbps, 0.008, 1e-9);
  EXPECT_NEAR(client1->lan_payload_mbps, 0.008, 1e-9);
  EXPECT_EQ(client1->heaviest_topic, "detections");
  EXPECT_NE(format_bandwidth(bw, false).find("HEAVIEST TOPIC"), std::string::npos);
}

TEST(Top, CpuShareBetweenTwoStatusesSortedAndFiltered) {
  auto view = three_hosts(kT0);
  const auto with_components = [&](const std::string& host, std::int64_t stamp,
                                   std::vector<std::pair<std::string, double>> cpu) {
    auto s = *view.hosts().at({"demo", host}).status;
    s.header().stamp_ns(stamp);
    s.components().clear();
    for (const auto& [name, seconds] : cpu) {
      msg::ComponentStatus c;
      c.name(name);
      c.state(msg::ComponentState::COMPONENT_RUNNING);
      c.cpu_time_s(seconds);
      s.components().push_back(c);
    }
    view.status_received(s, stamp);
  };
  TopModel model;
  with_components("client1", kT0, {{"kinect_a", 10.0}, {"people_a", 4.0}});
  with_components("master", kT0, {{"tracker", 1.0}});
  auto rows = model.rows(context_of(view, kT0), TopSort::kCpu, "");
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_FALSE(rows[0].cpu_percent) << "one status: no share yet";
  // A second later: kinect_a used 0.25 s, people_a 0.5 s, tracker 0.1 s.
  with_components("client1", kT0 + kSecond, {{"kinect_a", 10.25}, {"people_a", 4.5}});
  with_components("master", kT0 + kSecond, {{"tracker", 1.1}});
  rows = model.rows(context_of(view, kT0 + kSecond), TopSort::kCpu, "");
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_EQ(rows[0].component, "people_a");
  EXPECT_NEAR(*rows[0].cpu_percent, 50.0, 1e-9);
  EXPECT_EQ(rows[1].component, "kinect_a");
  EXPECT_NEAR(*rows[1].cpu_percent, 25.0, 1e-9);
  EXPECT_EQ(rows[2].component, "tracker");
  const auto only_master = model.rows(context_of(view, kT0 + kSecond), TopSort::kHost, "master");
  ASSERT_EQ(only_master.size(), 1U);
  EXPECT_EQ(only_master[0].component, "tracker");
  const std::string screen =
      format_top(context_of(view, kT0 + kSecond), rows, bandwidth(context_of(view, kT0 + kSecond)),
                 TopSort::kCpu, "");
  EXPECT_NE(screen.find("people_a"), std::string::npos) << screen;
  EXPECT_NE(screen.find("50.0%"), std::string::npos) << screen;
  EXPECT_NE(screen.find("sorted by cpu"), std::string::npos) << screen;
}

TEST(Echo, DecodesEveryCatalogTypeItSerializes) {
  msg::Detections d;
  d.camera("kinect_a");
  d.header().stamp_ns(123);
  for (int i = 0; i < 3; ++i) {
    msg::Detection item;
    item.confidence(0.25F * static_cast<float>(i + 1));
    d.items().push_back(item);
  }
  const auto bytes = msgs::serialize(d);
  const auto value = decode_catalog("ptg::msg::Detections", bytes);
  ASSERT_TRUE(value);
  std::string error;
  const auto confidences = msgs::select(*value, "items[*].confidence", error);
  ASSERT_EQ(confidences.size(), 3U) << error;
  double c = 0;
  ASSERT_TRUE(confidences[2]->as_number(c));
  EXPECT_DOUBLE_EQ(c, 0.75);
  EXPECT_TRUE(msgs::select(*value, "items[3]", error).empty());
  EXPECT_NE(error.find("items[3]"), std::string::npos) << error;
  EXPECT_FALSE(decode_catalog("other::Type", bytes));
  EXPECT_TRUE(in_catalog("ptg::msg::Tracks"));
  EXPECT_FALSE(in_catalog("DDSPerf::KeyedSeq"));
  EXPECT_NE(msgs::to_json(*value).find(R"("camera": "kinect_a")"), std::string::npos);
}

TEST(Echo, FiltersHoldOnAnyElementAndRefuseBadExpressions) {
  msg::Detections d;
  d.camera("kinect_a");
  msg::Detection low;
  low.confidence(0.2F);
  msg::Detection high;
  high.confidence(0.9F);
  d.items().push_back(low);
  const auto only_low = msgs::to_value(d);
  d.items().push_back(high);
  const auto both = msgs::to_value(d);
  std::string error;
  const auto f = SampleFilter::parse("items[*].confidence > 0.5 && camera == kinect_a", error);
  ASSERT_TRUE(f) << error;
  EXPECT_TRUE(f->matches(both, error)) << error;
  EXPECT_FALSE(f->matches(only_low, error));
  const auto other = SampleFilter::parse("camera != \"kinect_a\"", error);
  ASSERT_TRUE(other) << error;
  EXPECT_FALSE(other->matches(both, error));
  EXPECT_FALSE(SampleFilter::parse("items[*].confidence >", error));
  EXPECT_FALSE(error.empty());
  error.clear();
  const auto missing = SampleFilter::parse("nosuch.field == 1", error);
  ASSERT_TRUE(missing);
  EXPECT_FALSE(missing->matches(both, error));
  EXPECT_NE(error.find("nosuch"), std::string::npos) << error;
}

// Random bytes, and valid samples cut or flipped, as every catalog type: a value or
// MalformedMessage, never a crash (run under ASan by the sanitize label).
template <class... T>
void fuzz_types(std::mt19937_64& rng, std::tuple<T...>* /*types*/) {
  const auto fuzz_one = [&]<class M>(M* /*type*/) {
    const std::string name(msgs::type_name<M>());
    const auto valid = msgs::serialize(*testing::random_message<M>(rng()));
    for (int round = 0; round < 200; ++round) {
      std::vector<std::byte> bytes;
      if (round % 2 == 0) {
        bytes.resize(rng() % 300);
        for (auto& b : bytes) b = static_cast<std::byte>(rng());
        if (bytes.size() >= 4) {
          bytes[0] = std::byte{0};
          bytes[1] = std::byte{1};  // CDR little endian, so the body is parsed
        }
      } else {
        bytes = valid;
        bytes.resize(rng() % (bytes.size() + 1));
        for (int flips = 0; flips < 4 && !bytes.empty(); ++flips) {
          bytes[rng() % bytes.size()] = static_cast<std::byte>(rng());
        }
      }
      try {
        const auto value = decode_catalog(name, bytes);
        ASSERT_TRUE(value) << name;
        (void)msgs::to_json(*value);
        (void)msgs::to_yaml(*value);
      } catch (const msgs::MalformedMessage&) {
      }
    }
  };
  (fuzz_one(static_cast<T*>(nullptr)), ...);
}

TEST(Echo, FuzzedCdrNeverCrashes) {
  std::mt19937_64 rng(20261225);
  fuzz_types(rng, static_cast<msgs::reflect::TopicTypes*>(nullptr));
}

}  // namespace
}  // namespace ptg::spy
