// The type support every topic of ours registers: the fastddsgen PubSubType with a
// deserialize() that refuses, instead of throwing, any sample Fast CDR cannot read.
//
// Why: the generated deserialize() catches only NotEnoughMemoryException; a sample with
// another encapsulation byte or a boolean that is neither 0 nor 1 throws
// BadParamException out of it (found by tests/fuzz/fuzz_world_cdr and fuzz_agent_cdr,
// docs/HARDENING.md), into the DDS thread that takes samples. Returning false makes the
// DataReader drop that sample, as it does for a truncated one.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace swarm::dds {

template <class PST>
class GuardedType : public PST {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PST::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace swarm::dds
