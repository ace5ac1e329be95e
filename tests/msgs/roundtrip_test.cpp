// Every catalog type survives CDR serialisation byte for byte, with random contents, empty and
// huge sequences, bounds, and special float values; malformed payloads are refused, never read
// past their end. Serialisation here is byte-identical to what the DDS type support writes.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "idl/msgs/print.hpp"
#include "idl/msgs/serialize.hpp"
#include "idl/pubsub_traits.hpp"
#include "tests/support/random_message.hpp"
#include "tests/support/typed_catalog.hpp"

namespace ptg {
namespace {

using testing::MessageRandomizer;
using testing::random_message;
using testing::RandomOptions;
using testing::Sizes;

template <class T>
class RoundTrip : public ::testing::Test {};
TYPED_TEST_SUITE(RoundTrip, testing::AllStructTypes, testing::CatalogTypeName);

template <class T>
void expect_round_trip(const T& m, bool compare_values = true) {
  const auto bytes = msgs::serialize(m);
  ASSERT_EQ(bytes.size(), msgs::serialized_size(m));
  auto back = std::make_unique<T>();
  msgs::deserialize(bytes, *back);
  if (compare_values) {
    EXPECT_TRUE(*back == m) << "decoded differs from\n" << msgs::to_yaml(m);
  }
  EXPECT_EQ(msgs::serialize(*back), bytes) << "re-encoding changed the bytes";
}

TYPED_TEST(RoundTrip, RandomContentsByteForByte) {
  for (int seed = 0; seed < testing::trials_for<TypeParam>(40); ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_round_trip(*random_message<TypeParam>(seed));
  }
}

TYPED_TEST(RoundTrip, EmptySequencesAndStrings) {
  expect_round_trip(TypeParam{});
  expect_round_trip(*random_message<TypeParam>(7, {.sizes = Sizes::kEmpty}));
}

TYPED_TEST(RoundTrip, AtBoundsAndWithinMaxSize) {
  const auto m = random_message<TypeParam>(11, {.sizes = Sizes::kAtBounds});
  expect_round_trip(*m);
  EXPECT_EQ(msgs::bound_violation(*m), std::nullopt);
}

TYPED_TEST(RoundTrip, HugeSequences) {
  const auto m = random_message<TypeParam>(13, {.sizes = Sizes::kHuge});
  expect_round_trip(*m);
}

// NaN != NaN, so only the bytes are compared.
TYPED_TEST(RoundTrip, SpecialFloatsKeepTheirBits) {
  for (int seed = 0; seed < testing::trials_for<TypeParam>(10); ++seed) {
    expect_round_trip(*random_message<TypeParam>(seed, {.special_floats = true}), false);
  }
}

// Guards the test above against a serialiser that ignores its input.
TYPED_TEST(RoundTrip, DifferentContentsGiveDifferentBytes) {
  const auto a = random_message<TypeParam>(1);
  const auto b = random_message<TypeParam>(2);
  EXPECT_FALSE(*a == *b);
  EXPECT_NE(msgs::serialize(*a), msgs::serialize(*b));
}

TYPED_TEST(RoundTrip, TruncatedPayloadIsRefused) {
  const auto m = random_message<TypeParam>(3);
  const auto bytes = msgs::serialize(*m);
  // Every prefix of a small message; about 200 prefixes of a large one.
  const std::size_t step = std::max<std::size_t>(1, bytes.size() / 200);
  for (std::size_t n = 0; n < bytes.size(); n += step) {
    auto back = std::make_unique<TypeParam>();
    const std::span<const std::byte> prefix(bytes.data(), n);
    try {
      msgs::deserialize(prefix, *back);
      ADD_FAILURE() << "a " << n << "-byte prefix of " << bytes.size() << " bytes decoded";
    } catch (const msgs::MalformedMessage& e) {
      EXPECT_NE(std::string(e.what()).find(msgs::type_name<TypeParam>()), std::string::npos)
          << e.what();
    }
  }
}

// Our bytes are the DDS payload: the fastddsgen type support decodes them, and we decode its.
TYPED_TEST(RoundTrip, SameBytesAsTheDdsTypeSupport) {
  typename msgs::reflect::PubSubTypeOf<TypeParam>::type support;
  const auto m = random_message<TypeParam>(5);
  const auto ours = msgs::serialize(*m);

  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      static_cast<std::uint32_t>(support.getSerializedSizeProvider(m.get())()));
  ASSERT_TRUE(support.serialize(m.get(), &payload));
  ASSERT_EQ(payload.length, ours.size());
  EXPECT_EQ(0, std::memcmp(payload.data, ours.data(), ours.size()));

  auto back = std::make_unique<TypeParam>();
  ASSERT_TRUE(support.deserialize(&payload, back.get()));
  EXPECT_TRUE(*back == *m);
}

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
