// The type support every topic of ours registers (Participant::topic<T, PST>): the
// fastddsgen PubSubType whose reader side decodes only what check_cdr (wire_check.hpp)
// accepts under the mission's MessageBounds, and never lets an exception out.
//
// Why: the generated deserialize() resizes a sequence to its claimed length before it
// reads it, catches only NotEnoughMemoryException, and throws BadParamException on an
// unknown encapsulation or a boolean other than 0 or 1 -- into the DDS thread that takes
// samples (found by tests/fuzz/fuzz_world_cdr and fuzz_agent_cdr and by
// integration.abuse.bounded; docs/HARDENING.md, docs/DDS.md "Bad input").
#pragma once

#include <array>
#include <cstdint>
#include <exception>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "swarm/protocol.hpp"
#include "wire_check.hpp"

namespace swarm::dds {

/// What the bounded types refused to decode in this thread since the last clear(): the
/// Reader clears it before each take and reads it after, so it knows which samples the
/// middleware took but could not decode (Fast DDS 2.9 drops none of them itself: it
/// hands a sample whose deserialize failed to the caller as valid data).
struct WireRefusals {
  std::array<std::uint32_t, kRejectReasons> count{};
  bool last_failed = false;  ///< the last decode in this thread failed
  void clear() {
    count = {};
    last_failed = false;
  }
};
WireRefusals& wire_refusals();

/// A generated type support PST of T whose reader side decodes only what check_cdr
/// accepts under the participant's MessageBounds, and whose payload size (m_typeSize,
/// the readers' preallocated history payloads, swarm_qos.xml) is max_cdr_size: a
/// larger sample is dropped by the middleware before it is reassembled.
template <class T, class PST>
class BoundedType : public PST {
 public:
  explicit BoundedType(const MessageBounds& bounds) : bounds_(bounds) {
    this->m_typeSize = static_cast<std::uint32_t>(max_cdr_size<T>(bounds));
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    RejectReason why = check_cdr<T>(payload->data, payload->length, bounds_);
    if (why == RejectReason::Ok) {
      try {
        if (PST::deserialize(payload, data)) {
          wire_refusals().last_failed = false;
          return true;
        }
      } catch (const std::exception&) {  // nothing may leave a DDS thread; check_cdr should make this unreachable
      }
      why = RejectReason::BadEncoding;
    }
    *static_cast<T*>(data) = T();  // Fast CDR leaves a vector at the claimed size when it throws
    auto& refused = wire_refusals();
    ++refused.count[static_cast<int>(why)];
    refused.last_failed = true;
    return false;
  }

 private:
  MessageBounds bounds_;
};

}  // namespace swarm::dds
