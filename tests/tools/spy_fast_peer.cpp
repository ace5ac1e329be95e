// Plain Fast DDS programs on a rig's domain, for the spy test: not ptgraph participants (no
// USER_DATA), each named by its MODE.
//   spy_fast_peer image DOMAIN TOPIC SECONDS INTERFACE PEER...
//       a 640x480 mono8 Image (a heavy type) over the LAN at 5 Hz, best effort
//   spy_fast_peer best-effort-writer DOMAIN TOPIC SECONDS INTERFACE PEER...
//       Detections at 5 Hz, best effort
//   spy_fast_peer reliable-reader DOMAIN TOPIC SECONDS INTERFACE PEER...
//       a reliable Detections reader: it matches no best-effort writer
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include "graph/dds/participant.hpp"

namespace {

using namespace ptg;
using Clock = std::chrono::steady_clock;

void write_until(Clock::time_point end, const auto& write) {
  for (std::uint32_t k = 0; Clock::now() < end; ++k) {
    write(k);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7) {
    std::cerr << "usage: spy_fast_peer image|best-effort-writer|reliable-reader DOMAIN TOPIC "
                 "SECONDS INTERFACE PEER...\n";
    return 2;
  }
  const std::string mode = argv[1];
  dds::ParticipantConfig config;
  config.domain = static_cast<std::uint32_t>(std::stoul(argv[2]));
  config.name = "spy-test-" + mode;
  config.interfaces = {argv[5]};
  for (int i = 6; i < argc; ++i) config.peers.emplace_back(argv[i]);
  const std::string topic = argv[3];
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(std::stod(argv[4])));
  dds::Participant participant(config);
  if (mode == "image") {
    auto writer = participant.make_writer<msg::Image>(topic, dds::TopicQos{.reliable = false});
    msg::Image image;
    image.width(640);
    image.height(480);
    image.step(640);
    image.encoding("mono8");
    image.data().assign(640 * 480, 128);
    write_until(end, [&](std::uint32_t k) {
      image.header().seq(k);
      writer.write(image);
    });
  } else if (mode == "best-effort-writer") {
    auto writer = participant.make_writer<msg::Detections>(topic, dds::TopicQos{.reliable = false});
    msg::Detections detections;
    write_until(end, [&](std::uint32_t k) {
      detections.header().seq(k);
      writer.write(detections);
    });
  } else if (mode == "reliable-reader") {
    auto reader = participant.make_reader<msg::Detections>(
        topic, dds::TopicQos{.reliable = true},
        [](const msg::Detections&, const dds::SampleMeta&) {});
    std::this_thread::sleep_until(end);
  } else {
    std::cerr << "spy_fast_peer: unknown mode '" << mode << "'\n";
    return 2;
  }
  std::cout << "spy_fast_peer " << mode << ": done\n";
  return 0;
}
