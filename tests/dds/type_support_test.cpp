// BoundedType (common/dds/type_support.hpp): the type support of every topic refuses
// bytes Fast CDR cannot read instead of throwing into the DDS thread. The inputs are the
// findings of tests/fuzz (docs/HARDENING.md).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "dds/convert.hpp"
#include "dds/type_support.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace swarm::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PST, class T>
std::vector<unsigned char> serialize(T sample) {
  PST type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &p));
  return {p.data, p.data + p.length};
}

template <class PST, class T>
bool deserialize(const std::vector<unsigned char>& bytes, T& out) {
  SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  BoundedType<T, PST> type{MessageBounds{}};
  return type.deserialize(&p, &out);
}

idl::Share share() {
  Share s;
  s.step = 3;
  s.src = 1;
  s.h = {0.5f, 1.5f};
  s.observations = {{4, true}};
  return to_idl(std::move(s));
}

TEST(BoundedType, AcceptsWhatItsTypeWrites) {
  idl::Share back;
  ASSERT_TRUE(deserialize<idl::SharePubSubType>(serialize<idl::SharePubSubType>(share()), back));
  EXPECT_EQ(back.step(), 3u);
  EXPECT_EQ(back.h().size(), 2u);
}

// A first encapsulation byte other than 0: BadParamException out of the generated code.
TEST(BoundedType, RefusesAnUnknownEncapsulation) {
  auto bytes = serialize<idl::SharePubSubType>(share());
  bytes[0] = 0x07;
  idl::Share back;
  idl::SharePubSubType plain;
  SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  EXPECT_ANY_THROW(plain.deserialize(&p, &back)) << "the generated type support throws: the reason for BoundedType's refusal";
  EXPECT_FALSE(deserialize<idl::SharePubSubType>(bytes, back));
}

// A boolean byte that is neither 0 nor 1 (Observation.detected): BadParamException too.
TEST(BoundedType, RefusesABooleanOtherThanZeroOrOne) {
  auto bytes = serialize<idl::SharePubSubType>(share());
  // The last Observation's boolean is the sample's last byte.
  ASSERT_EQ(bytes.back(), 1);
  bytes.back() = 2;
  idl::Share back;
  EXPECT_FALSE(deserialize<idl::SharePubSubType>(bytes, back));
}

TEST(BoundedType, RefusesATruncatedSample) {
  auto bytes = serialize<idl::SharePubSubType>(share());
  bytes.resize(bytes.size() / 2);
  idl::Share back;
  EXPECT_FALSE(deserialize<idl::SharePubSubType>(bytes, back));
}

}  // namespace
}  // namespace swarm::dds
