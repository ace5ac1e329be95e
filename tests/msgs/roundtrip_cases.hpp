// The round-trip properties every catalog type must have, as a type-parameterized suite: each
// IDL file's types are instantiated in their own translation unit, so the suite compiles on
// every core at once.
//
// Every type survives CDR serialisation byte for byte, with random contents, empty and huge
// sequences, bounds, and special float values; malformed payloads are refused, never read past
// their end. Serialisation here is byte-identical to what the DDS type support writes.
#pragma once

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

#include "idl/msgs/print.hpp"
#include "idl/msgs/serialize.hpp"
#include "idl/pubsub_traits.hpp"
#include "tests/support/random_message.hpp"
#include "tests/support/typed_catalog.hpp"

namespace ptg::roundtrip {

using testing::random_message;
using testing::Sizes;

template <class T>
class RoundTrip : public ::testing::Test {};
TYPED_TEST_SUITE_P(RoundTrip);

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

TYPED_TEST_P(RoundTrip, RandomContentsByteForByte) {
  for (int seed = 0; seed < testing::trials_for<TypeParam>(40); ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_round_trip(*random_message<TypeParam>(seed));
  }
}

TYPED_TEST_P(RoundTrip, EmptySequencesAndStrings) {
  expect_round_trip(TypeParam{});
  expect_round_trip(*random_message<TypeParam>(7, {.sizes = Sizes::kEmpty}));
}

TYPED_TEST_P(RoundTrip, AtBoundsAndWithinMaxSize) {
  const auto m = random_message<TypeParam>(11, {.sizes = Sizes::kAtBounds});
  expect_round_trip(*m);
  EXPECT_EQ(msgs::bound_violation(*m), std::nullopt);
}

TYPED_TEST_P(RoundTrip, HugeSequences) {
  const auto m = random_message<TypeParam>(13, {.sizes = Sizes::kHuge});
  expect_round_trip(*m);
}

// NaN != NaN, so only the bytes are compared.
TYPED_TEST_P(RoundTrip, SpecialFloatsKeepTheirBits) {
  for (int seed = 0; seed < testing::trials_for<TypeParam>(10); ++seed) {
    expect_round_trip(*random_message<TypeParam>(seed, {.special_floats = true}), false);
  }
}

// Guards the test above against a serialiser that ignores its input.
TYPED_TEST_P(RoundTrip, DifferentContentsGiveDifferentBytes) {
  const auto a = random_message<TypeParam>(1);
  const auto b = random_message<TypeParam>(2);
  EXPECT_FALSE(*a == *b);
  EXPECT_NE(msgs::serialize(*a), msgs::serialize(*b));
}

TYPED_TEST_P(RoundTrip, TruncatedPayloadIsRefused) {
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
TYPED_TEST_P(RoundTrip, SameBytesAsTheDdsTypeSupport) {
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

REGISTER_TYPED_TEST_SUITE_P(RoundTrip, RandomContentsByteForByte, EmptySequencesAndStrings,
                            AtBoundsAndWithinMaxSize, HugeSequences, SpecialFloatsKeepTheirBits,
                            DifferentContentsGiveDifferentBytes, TruncatedPayloadIsRefused,
                            SameBytesAsTheDdsTypeSupport);

}  // namespace ptg::roundtrip
