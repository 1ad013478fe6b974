// libFuzzer target: the IDL types that no protocol layer reads. Each record is a
// GroundTruth sample (what observers read from swarm/ground_truth), a MapSample (the
// round-trip benchmark's payload, tests/integration/ddsping_main.cpp) or a UavMaps (what
// observers read from swarm/maps, written by swarm replay --dds) as CDR bytes; they go
// through the type support every topic registers (BoundedType: check_cdr against the
// bounds, then the generated decode), under the seed mission's bounds or the config limits
// (`from` picks). Whatever is accepted must be within the bounds, re-serialize into at
// most max_cdr_size bytes (the readers' payload size) and decode again to the same bytes.
#include <cmath>
#include <cstdlib>

#include "dds/convert.hpp"
#include "fuzz_records.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace {

using namespace swarm;
namespace idl = swarm::idl;

enum Kind : std::uint8_t { kTruth = 0, kMap = 1, kUavMaps = 2, kKinds = 3 };

void write_seeds(const std::string& dir);

bool within(const idl::GroundTruth& g, const MessageBounds& b) {
  const std::size_t edges = std::size_t{b.team} * (b.team > 0 ? b.team - 1 : 0) / 2;  // wire_check.cpp
  return g.poses().size() <= b.team && g.targets().size() <= b.targets && g.links().size() <= edges;
}
bool within(const idl::MapSample& m, const MessageBounds& b) { return m.q().size() <= b.cells; }
bool within(const idl::UavMaps& m, const MessageBounds& b) {
  return m.planned().size() <= b.horizon && m.probability().size() <= b.cells && m.uncertainty().size() <= b.cells &&
         m.pheromone().size() <= b.cells && m.revisit().size() <= b.cells;
}

template <class T, class PST>
std::vector<std::uint8_t> serialize(const T& sample) {
  PST type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&sample))());
  if (!type.serialize(const_cast<T*>(&sample), &payload)) std::abort();
  return {payload.data, payload.data + payload.length};
}

/// Serialize what was accepted, bound its size, decode it again: the same bytes once more
/// (bytes, not ==: a NaN in a map or in lambda2 is a value the decoder must carry).
template <class T, class PST>
void round_trip(const T& sample, const MessageBounds& bounds) {
  if (!within(sample, bounds)) std::abort();
  const auto bytes = serialize<T, PST>(sample);
  if (bytes.size() > dds::max_cdr_size<T>(bounds)) std::abort();
  const auto back = fuzz::deserialize<T, PST>(fuzz::Record{0, 0, bytes.data(), bytes.size()}, bounds);
  if (!back || serialize<T, PST>(*back) != bytes) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::write_seeds_if_asked(write_seeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const MessageBounds mission_bounds = bounds_of(fuzz::mission()), limits{};
  for (const auto& r : fuzz::split_records(data, size)) {
    const MessageBounds& bounds = r.from % 2 ? limits : mission_bounds;
    switch (r.kind % kKinds) {
      case kTruth:
        if (auto g = fuzz::deserialize<idl::GroundTruth, idl::GroundTruthPubSubType>(r, bounds))
          round_trip<idl::GroundTruth, idl::GroundTruthPubSubType>(*g, bounds);
        break;
      case kMap:
        if (auto m = fuzz::deserialize<idl::MapSample, idl::MapSamplePubSubType>(r, bounds))
          round_trip<idl::MapSample, idl::MapSamplePubSubType>(*m, bounds);
        break;
      case kUavMaps:
        if (auto m = fuzz::deserialize<idl::UavMaps, idl::UavMapsPubSubType>(r, bounds))
          round_trip<idl::UavMaps, idl::UavMapsPubSubType>(*m, bounds);
        break;
    }
  }
  return 0;
}

namespace {

// The ground truth of three real steps, and agent 1's fused map of step 0 as a MapSample.
void write_seeds(const std::string& dir) {
  const auto m = fuzz::run_seed_mission(3);
  std::vector<std::uint8_t> truth, map;
  for (const auto& st : m.steps)
    fuzz::append_sample<idl::GroundTruth, idl::GroundTruthPubSubType>(truth, kTruth, 0,
                                                                      dds::to_idl(st.record, st.targets));
  fuzz::write_seed(dir, "ground_truth", truth);
  idl::MapSample sample;
  sample.step(0);
  sample.agent(1);
  const auto cmd = dds::to_idl_copy(m.steps[0].commands[0]);
  sample.q(cmd.q());
  fuzz::append_sample<idl::MapSample, idl::MapSamplePubSubType>(map, kMap, 0, sample);
  fuzz::append_sample<idl::MapSample, idl::MapSamplePubSubType>(map, kMap, 1, sample);
  fuzz::write_seed(dir, "map_sample", map);
  std::vector<std::uint8_t> uav_maps;  // agent 1's plan and fused map of step 0 as probability
  dds::MapsSample ms;
  ms.maps.id = 1;
  ms.planned = m.steps[0].commands[0].command.planned;
  for (const float q : cmd.q()) ms.maps.probability.push_back(1 / (1 + std::exp(q)));
  fuzz::append_sample<idl::UavMaps, idl::UavMapsPubSubType>(uav_maps, kUavMaps, 0, dds::to_idl(std::move(ms)));
  fuzz::write_seed(dir, "uav_maps", uav_maps);
}

}  // namespace
