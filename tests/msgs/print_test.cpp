#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "idl/msgs/header.hpp"
#include "idl/msgs/print.hpp"
#include "tests/support/random_message.hpp"
#include "tests/support/typed_catalog.hpp"

namespace ptg {
namespace {

msg::Detections two_people() {
  msg::Detections d;
  msgs::Stamper stamper("detector1", "world");
  stamper.stamp(d, 1'700'000'000'123'456'789);
  d.camera("kinect1");
  for (int i = 0; i < 2; ++i) {
    msg::Detection p;
    p.index(static_cast<std::uint32_t>(i));
    p.centroid().x(1.25 + i);
    p.centroid().y(-0.5);
    p.centroid().z(0.9);
    p.height_m(1.75F);
    p.confidence(-0.25F);
    d.items().push_back(p);
  }
  return d;
}

TEST(Print, DetectionsReadLikeYaml) {
  EXPECT_EQ(
      msgs::to_yaml(two_people()),
      "ptg::msg::Detections:\n"
      "  header: {stamp_ns: 1700000000123456789, frame_id: world, seq: 0, source: detector1}\n"
      "  camera: kinect1\n"
      "  items:  # 2\n"
      "    - index: 0\n"
      "      centroid: {x: 1.25, y: -0.5, z: 0.9}\n"
      "      bottom: {x: 0, y: 0, z: 0}\n"
      "      top: {x: 0, y: 0, z: 0}\n"
      "      height_m: 1.75\n"
      "      width_m: 0\n"
      "      confidence: -0.25\n"
      "      distance_m: 0\n"
      "    - index: 1\n"
      "      centroid: {x: 2.25, y: -0.5, z: 0.9}\n"
      "      bottom: {x: 0, y: 0, z: 0}\n"
      "      top: {x: 0, y: 0, z: 0}\n"
      "      height_m: 1.75\n"
      "      width_m: 0\n"
      "      confidence: -0.25\n"
      "      distance_m: 0\n");
}

TEST(Print, LongSequencesAreCutWithACount) {
  msg::Tracks t;
  t.items().resize(5);
  t.items()[3].state(msg::TRACK_LOST);
  const auto text = msgs::to_yaml(t, {.max_elements = 2, .type_line = false});
  EXPECT_EQ(text.rfind("header: {", 0), 0U) << text;
  EXPECT_NE(text.find("items:  # 5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    state: TRACK_TENTATIVE\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  # ... 3 more\n"), std::string::npos) << text;
  EXPECT_NE(text.find("position_covariance: [0, 0, ... (2 more)]"), std::string::npos) << text;
  EXPECT_EQ(text.find("TRACK_LOST"), std::string::npos) << "the 4th track should be cut";
}

TEST(Print, BuffersPrintAsSizeAndFirstBytes) {
  msg::Image image;
  image.encoding("rgb8");
  image.data() = {0x00, 0x1f, 0xff};
  EXPECT_NE(msgs::to_yaml(image).find("data: <3 bytes: 00 1f ff>"), std::string::npos);
  image.data().assign(100, 0xab);
  EXPECT_NE(msgs::to_yaml(image, {.max_elements = 4}).find("data: <100 bytes: ab ab ab ab ...>"),
            std::string::npos);
}

TEST(Print, SpecialValuesAndQuoting) {
  msg::SafetyStatus s;
  s.min_distance_m(std::numeric_limits<float>::quiet_NaN());
  s.warn_distance_m(std::numeric_limits<float>::infinity());
  s.level(msg::SAFETY_STOP);
  s.header().frame_id("a: b");
  s.header().source("");
  const auto text = msgs::to_yaml(s);
  EXPECT_NE(text.find("min_distance_m: .nan\n"), std::string::npos) << text;
  EXPECT_NE(text.find("warn_distance_m: .inf\n"), std::string::npos) << text;
  EXPECT_NE(text.find("level: SAFETY_STOP\n"), std::string::npos) << text;
  EXPECT_NE(text.find("frame_id: \"a: b\""), std::string::npos) << text;
  EXPECT_NE(text.find("source: \"\"}"), std::string::npos) << text;
}

TEST(Print, OutOfRangeEnumIsShownNotHidden) {
  msg::FlowEvent e;
  e.direction(static_cast<msg::FlowDirection>(7));
  EXPECT_NE(msgs::to_yaml(e).find("direction: <invalid 7>"), std::string::npos);
}

TEST(Print, PlainHeaderCharArraysPrintAsText) {
  auto image = std::make_unique<msg::DepthVga>();
  msgs::Stamper stamper("kinect1", "kinect1_optical");
  stamper.stamp(*image, 42);
  const auto text = msgs::to_yaml(*image, {.max_elements = 3});
  EXPECT_NE(text.find("header: {stamp_ns: 42, seq: 0, frame_id: kinect1_optical, source: kinect1}"),
            std::string::npos)
      << text.substr(0, 300);
  EXPECT_NE(text.find("data: [0, 0, 0, ... (307197 more)]"), std::string::npos);
}

template <class T>
class PrintAll : public ::testing::Test {};
TYPED_TEST_SUITE(PrintAll, testing::AllStructTypes, testing::CatalogTypeName);

// Every field name of every type shows up, whatever the contents.
TYPED_TEST(PrintAll, EveryFieldIsPrinted) {
  const auto m = testing::random_message<TypeParam>(9, {.special_floats = true});
  const auto text = msgs::to_yaml(*m);
  EXPECT_EQ(text.rfind(std::string(msgs::type_name<TypeParam>()) + ":\n", 0), 0U);
  for (const auto name : msgs::reflect::StructInfo<TypeParam>::kFields) {
    EXPECT_NE(text.find(std::string(name) + ":"), std::string::npos) << name << "\n" << text;
  }
  EXPECT_LT(text.size(), 64U * 1024U) << "printing must stay short even for huge messages";
}

TEST(Stamper, StampsHeaderAndCountsSequence) {
  msgs::Stamper stamper("tracker", "world");
  msg::Tracks a;
  msg::Tracks b;
  stamper.stamp(a, 100);
  stamper.stamp(b, 200);
  EXPECT_EQ(msgs::stamp_ns(a), 100);
  EXPECT_EQ(msgs::sequence_number(a), 0U);
  EXPECT_EQ(msgs::sequence_number(b), 1U);
  EXPECT_EQ(msgs::frame_id(b), "world");
  EXPECT_EQ(msgs::source(b), "tracker");
  EXPECT_EQ(stamper.next_sequence(), 2U);
}

TEST(Stamper, RefusesNamesThatDoNotFit) {
  try {
    msgs::Stamper stamper(std::string(64, 'x'), "world");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("header source"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("64 characters, at most 63"), std::string::npos);
  }
  EXPECT_NO_THROW(msgs::Stamper(std::string(63, 'x'), std::string(63, 'y')));
}

}  // namespace
}  // namespace ptg
