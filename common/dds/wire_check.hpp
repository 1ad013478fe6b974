// The CDR bytes of every IDL type checked against a mission's MessageBounds before the
// generated code decodes them (docs/DDS.md, "Bad input").
//
// Why not the generated code alone: Fast CDR 1.0 resizes a std::vector to the length the
// bytes claim and only checks that as many *bytes* as elements remain, so 10 MB claiming
// 10^7 shares allocate ~1 GB before the read fails (and the vector keeps that size);
// a boolean other than 0 or 1 throws BadParamException, which the generated
// deserialize does not catch (it would end the process from a DDS thread); and
// fastddsgen 2.3 checks an IDL bound (sequence<float, N>) when writing, not when reading.
// So each type is walked here first, field by field as in idl/swarm.idl: every sequence
// within its bound and within what the remaining bytes can hold, every text within its
// bound, every boolean 0 or 1. tests/dds/wire_check_test.cpp fails when a type of
// swarm.idl and its walk here differ.
#pragma once

#include <cstddef>
#include <cstdint>

#include "swarm/protocol.hpp"
#include "swarm_idl/swarm.h"

namespace swarm::dds {

/// Ok; TooLarge when a sequence or text is longer than `bounds` allow; BadEncoding when
/// the bytes (encapsulation included) are not a T. Reads nothing past data + size.
template <class T>
RejectReason check_cdr(const std::uint8_t* data, std::size_t size, const MessageBounds& bounds);

/// An upper bound of the CDR size (encapsulation included) of a T within `bounds`: the
/// payload size of the readers' histories, so a larger sample is dropped before it is
/// reassembled (swarm_qos.xml: PREALLOCATED history memory).
template <class T>
std::size_t max_cdr_size(const MessageBounds& bounds);

#define SWARM_WIRE_TYPE(T)                                                                  \
  template <>                                                                               \
  RejectReason check_cdr<idl::T>(const std::uint8_t*, std::size_t, const MessageBounds&); \
  template <>                                                                               \
  std::size_t max_cdr_size<idl::T>(const MessageBounds&);
SWARM_WIRE_TYPE(SensorReading)
SWARM_WIRE_TYPE(Share)
SWARM_WIRE_TYPE(Relay)
SWARM_WIRE_TYPE(Command)
SWARM_WIRE_TYPE(MapSample)
SWARM_WIRE_TYPE(MissionAnnouncement)
SWARM_WIRE_TYPE(Status)
SWARM_WIRE_TYPE(GroundTruth)
SWARM_WIRE_TYPE(UavMaps)
#undef SWARM_WIRE_TYPE

}  // namespace swarm::dds
