// ptg_bench_msgs: cost of the message library on the hot paths: CDR encoding of camera frames
// and detections against a plain memcpy of the same bytes, the printer, conversions to cv::Mat.
//
//   ptg_bench_msgs [--budget-ms MS]
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "idl/msgs/cv.hpp"
#include "idl/msgs/header.hpp"
#include "idl/msgs/print.hpp"
#include "idl/msgs/serialize.hpp"
#include "tools/bench/harness.hpp"

namespace {

using namespace ptg;

msg::Detections detections(int people) {
  msg::Detections d;
  msgs::Stamper("detector1", "world").stamp(d, 1'700'000'000'000'000'000);
  d.camera("kinect1");
  for (int i = 0; i < people; ++i) {
    msg::Detection p;
    p.index(static_cast<std::uint32_t>(i));
    p.centroid().x(0.5 * i);
    p.height_m(1.7F);
    d.items().push_back(p);
  }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  std::chrono::milliseconds budget(400);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--budget-ms" && i + 1 < argc) {
      budget = std::chrono::milliseconds(std::stol(argv[++i]));
    } else if (arg == "--help" || arg == "-h") {
      std::cout << "usage: ptg_bench_msgs [--budget-ms MS]   (time per case, default 400)\n";
      return 0;
    } else {
      std::cerr << "ptg_bench_msgs: unknown option '" << arg << "'\n";
      return 1;
    }
  }
  std::cout << "ptg_bench_msgs: one thread, " << budget.count() << " ms per case\n";

  // FullHD rgb8, as a camera host handles it before any DDS transport.
  auto image = msgs::make_image(1920, 1080, "rgb8");
  cv::randu(msgs::view(image), 0, 255);
  const std::size_t frame_bytes = image.data().size();
  std::vector<std::uint8_t> copy_target(frame_bytes);
  const auto image_cdr = msgs::serialize(image);
  auto plain = std::make_unique<msg::ImageRgb8FullHd>();
  plain->width(1920);
  plain->height(1080);
  plain->step(1920 * 3);
  std::memcpy(plain->data().data(), image.data().data(), frame_bytes);

  bench::print_table(
      "FullHD rgb8 frame (6,220,800 B): CDR encode/decode against memcpy of the pixels",
      {bench::measure(
           "memcpy 6,220,800 B (reference)",
           [&] {
             std::memcpy(copy_target.data(), image.data().data(), frame_bytes);
             bench::keep(copy_target);
           },
           frame_bytes, budget),
       bench::measure(
           "serialize(Image)", [&] { bench::keep(msgs::serialize(image)); }, frame_bytes, budget),
       bench::measure(
           "deserialize(Image)",
           [&] {
             msg::Image back;
             msgs::deserialize(image_cdr, back);
             bench::keep(back);
           },
           frame_bytes, budget),
       bench::measure(
           "serialize(ImageRgb8FullHd) (plain type)", [&] { bench::keep(msgs::serialize(*plain)); },
           frame_bytes, budget),
       bench::measure(
           "view(Image) -> cv::Mat (no copy)", [&] { bench::keep(msgs::view(image)); }, 0, budget),
       bench::measure(
           "to_image(cv::Mat) (one copy)",
           [&] { bench::keep(msgs::to_image(msgs::view(image), "rgb8")); }, frame_bytes, budget)});

  const auto d10 = detections(10);
  const auto d10_cdr = msgs::serialize(d10);
  std::vector<std::byte> small_target(d10_cdr.size());
  bench::print_table(
      "Detections, 10 people (" + std::to_string(d10_cdr.size()) +
          " B on the wire): against memcpy of the same bytes",
      {bench::measure(
           "memcpy " + std::to_string(d10_cdr.size()) + " B (reference)",
           [&] {
             std::memcpy(small_target.data(), d10_cdr.data(), d10_cdr.size());
             bench::keep(small_target);
           },
           d10_cdr.size(), budget),
       bench::measure(
           "serialized_size(Detections)", [&] { bench::keep(msgs::serialized_size(d10)); }, 0,
           budget),
       bench::measure(
           "serialize(Detections)", [&] { bench::keep(msgs::serialize(d10)); }, d10_cdr.size(),
           budget),
       bench::measure(
           "deserialize(Detections)",
           [&] {
             msg::Detections back;
             msgs::deserialize(d10_cdr, back);
             bench::keep(back);
           },
           d10_cdr.size(), budget),
       bench::measure(
           "to_yaml(Detections)", [&] { bench::keep(msgs::to_yaml(d10)); }, 0, budget)});
  return 0;
}
