// Bounds, corrupt lengths and payload sizes of particular messages.
#include <gtest/gtest.h>

#include "idl/msgs/serialize.hpp"

namespace ptg {
namespace {

TEST(Bounds, OverBoundSequenceIsRefusedOnBothSides) {
  msg::HumanClouds clouds;
  clouds.items().resize(1);
  clouds.items()[0].points().x().resize(8193);
  try {
    (void)msgs::serialize(clouds);
    FAIL() << "an over-bound sequence was serialised";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "ptg::msg::HumanClouds.items[0].points.x: 8193 elements, at most 8192 allowed");
  }
  // Bytes from a peer that ignores the bound: encode with Fast CDR directly.
  std::vector<char> buffer(1 << 20);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  clouds.serialize(cdr);
  const std::span<const std::byte> wire(reinterpret_cast<const std::byte*>(buffer.data()),
                                        cdr.getSerializedDataLength());
  msg::HumanClouds back;
  EXPECT_THROW(msgs::deserialize(wire, back), msgs::MalformedMessage);
}

TEST(Bounds, CorruptSequenceLengthIsRefused) {
  msg::Detections d;
  // The items length is the last thing an empty list writes.
  const std::size_t at = msgs::serialize(d).size() - 4;
  d.items().resize(2);
  auto bytes = msgs::serialize(d);
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + at, 4);
  ASSERT_EQ(length, 2U);
  length = 0x7fffffff;
  std::memcpy(bytes.data() + at, &length, 4);
  msg::Detections back;
  EXPECT_THROW(msgs::deserialize(bytes, back), msgs::MalformedMessage);
}

TEST(Bounds, ShorterThanEncapsulation) {
  msg::Tracks t;
  const std::array<std::byte, 3> tiny{};
  try {
    msgs::deserialize(tiny, t);
    FAIL();
  } catch (const msgs::MalformedMessage& e) {
    EXPECT_STREQ(e.what(),
                 "ptg::msg::Tracks: 3 bytes, shorter than the 4-byte CDR encapsulation header");
  }
}

TEST(Sizes, KnownPayloadSizes) {
  // 4 encapsulation + header (8 stamp + 4+len+1 frame + pad + 8 seq + 4+len+1 source) ...
  msg::ImageRgb8FullHd image;
  EXPECT_EQ(msgs::serialized_size(image), msgs::max_serialized_size<msg::ImageRgb8FullHd>());
  EXPECT_GE(msgs::serialized_size(image), 6220800U);
  EXPECT_LT(msgs::serialized_size(image), 6220800U + 256U);

  msg::Image dynamic;
  dynamic.data().resize(1920 * 1080 * 3);
  EXPECT_GE(msgs::serialized_size(dynamic), 6220800U);
  EXPECT_LT(msgs::serialized_size(dynamic), 6220800U + 256U);
}

}  // namespace
}  // namespace ptg
