// libswarm_dds: one DomainParticipant with a publisher and a subscriber per partition,
// the topic names and QoS profiles of docs/DDS.md, and small typed reader/writer
// wrappers. Only common/dds and the shells' main files include Fast DDS headers.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "oversize.hpp"
#include "type_support.hpp"
#include "swarm/messages.hpp"
#include "swarm/protocol.hpp"
#include "wire_check.hpp"

namespace swarm::dds {

/// Any failure to set up DDS entities (what() says which).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr int kDefaultDomain = 42;
constexpr int kMaxDomain = 232;

/// The domain id: `cli` when given (>= 0), else $SWARM_DOMAIN_ID, else 42. Throws
/// std::invalid_argument naming the source when the value is not an integer in 0..232.
int resolve_domain(int cli = -1);

/// Topic names (API: keep them stable, documented in docs/DDS.md).
namespace topic {
inline constexpr const char* kShare = "swarm/share";
inline constexpr const char* kCommand = "swarm/command";
inline constexpr const char* kGroundTruth = "swarm/ground_truth";
inline constexpr const char* kMission = "swarm/mission";
inline constexpr const char* kStatus = "swarm/status";
inline constexpr const char* kMaps = "swarm/maps";  ///< recorded plans and maps: `swarm replay --dds` only
inline constexpr const char* kRelay = "swarm/relay";  ///< world -> every agent: the step's shares once, and who gets which
std::string sensor(int agent_id);  ///< swarm/uav/<id>/sensor
}  // namespace topic

/// Profile names in swarm_qos.xml.
namespace profile {
inline constexpr const char* kParticipant = "swarm_participant";
inline constexpr const char* kStepWriter = "swarm_step_writer";
inline constexpr const char* kStepReader = "swarm_step_reader";
inline constexpr const char* kStateWriter = "swarm_state_writer";
inline constexpr const char* kStateReader = "swarm_state_reader";
inline constexpr const char* kTruthWriter = "swarm_truth_writer";
inline constexpr const char* kTruthReader = "swarm_truth_reader";
}  // namespace profile

/// Shared-memory segment of a participant that keeps Fast DDS's builtin transports
/// (UDPv4 + shared memory): the builtin segment is 512 KB, and a sample that finds no
/// free buffer in it is lost and repaired only after a heartbeat (50 ms), which stalls
/// the lock-step loop when the world writes a relay of N maps in one step.
/// `segment_bytes` > 512 KB replaces the builtin transports by the same two with that
/// segment; $SWARM_SHM_SEGMENT_MB (0..1024, 0 = builtin) overrides it. A profile that
/// configures its own transports is left alone.
void set_shm_segment(eprosima::fastdds::dds::DomainParticipantQos& pqos, std::size_t segment_bytes);

/// Loads the QoS profiles once per process: nothing when FASTRTPS_DEFAULT_PROFILES_FILE
/// is set (Fast DDS loads it), else $SWARM_QOS_FILE, else swarm_qos.xml next to the
/// executable, in ../share/swarmsearch/, or in the source tree. Returns a description
/// of what was loaded (for the log); throws DdsError when no file can be loaded.
std::string load_qos_profiles();

/// The DDS partition of one mission's step topics (status, sensor, share, relay, command,
/// ground truth): missions on one domain never match each other's endpoints. The mission
/// topic stays in the default partition: it is the directory of the missions.
std::string mission_partition(const std::string& world_id);

/// The GUID prefix of the participant that wrote a sample: tells which process sent it.
using ParticipantKey = swarm::PeerKey;
inline ParticipantKey participant_of(const eprosima::fastdds::dds::SampleInfo& info) {
  ParticipantKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = info.publication_handle.value[i];
  return k;
}

/// Counts matched remote endpoints of one reader or writer, and remembers which
/// participants they belong to.
class MatchCount {
 public:
  int current() const { return current_.load(); }
  int total() const { return total_.load(); }
  /// The most endpoints matched at once (bounded by the QoS allocation limits, swarm_qos.xml).
  int peak() const { return peak_.load(); }
  /// True while an endpoint of that participant is matched.
  bool with(const ParticipantKey& p) const {
    std::lock_guard<std::mutex> lock(m_);
    auto it = peers_.find(p);
    return it != peers_.end() && it->second > 0;
  }
  void update(int current, int total_count, int change, const eprosima::fastrtps::rtps::InstanceHandle_t& remote) {
    {
      std::lock_guard<std::mutex> lock(m_);
      ParticipantKey k{};
      for (std::size_t i = 0; i < k.size(); ++i) k[i] = remote.value[i];
      if (change != 0 && (peers_[k] += change) <= 0) peers_.erase(k);
    }
    current_.store(current);
    total_.store(total_count);
    for (int p = peak_.load(); current > p && !peak_.compare_exchange_weak(p, current);) {
    }
  }

 private:
  mutable std::mutex m_;
  std::map<ParticipantKey, int> peers_;
  std::atomic<int> current_{0};
  std::atomic<int> total_{0};
  std::atomic<int> peak_{0};
};

/// A DomainParticipant with one publisher and one subscriber per partition ("" is the
/// default partition); owns every entity it creates and deletes them in order
/// (delete_contained_entities, then delete_participant). Its types are BoundedTypes
/// under its MessageBounds (by default the validated config limits; set_bounds before
/// creating a mission's entities).
class Participant {
 public:
  /// `shm_segment_bytes`: see set_shm_segment (0: Fast DDS's builtin transports).
  Participant(int domain, const std::string& name, std::size_t shm_segment_bytes = 0, MessageBounds bounds = {});
  ~Participant();
  /// Deletes every entity (idempotent). Owners call it first in their destructor, so no
  /// listener callback runs while the listeners and what they touch are destroyed.
  void close();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain() const { return domain_; }
  /// This process's key, as the samples it writes carry it.
  ParticipantKey key() const;

  /// The bounds of the types registered from now on (a type is registered once per
  /// participant: call this before the first entity of a type that depends on them).
  void set_bounds(const MessageBounds& bounds) { bounds_ = bounds; }
  const MessageBounds& bounds() const { return bounds_; }

  /// Registers the type (once) and creates the topic (once per name).
  eprosima::fastdds::dds::Topic* topic(const std::string& name, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type);
  /// The same with BoundedType<T, PST> under bounds().
  template <class T, class PST>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    return topic(name, std::make_unique<BoundedType<T, PST>>(bounds_));
  }

  eprosima::fastdds::dds::DataWriter* create_writer(eprosima::fastdds::dds::Topic* t, const char* profile_name,
                                                    const std::string& partition,
                                                    eprosima::fastdds::dds::DataWriterListener* l);
  eprosima::fastdds::dds::DataReader* create_reader(eprosima::fastdds::dds::Topic* t, const char* profile_name,
                                                    const std::string& partition,
                                                    eprosima::fastdds::dds::DataReaderListener* l);

 private:
  eprosima::fastdds::dds::Publisher* publisher(const std::string& partition);
  eprosima::fastdds::dds::Subscriber* subscriber(const std::string& partition);

  int domain_;
  MessageBounds bounds_;
  std::mutex m_;  // entities may be created while listener threads run
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Publisher*> publishers_;
  std::map<std::string, eprosima::fastdds::dds::Subscriber*> subscribers_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

/// Typed writer. T is a generated IDL type, PST its PubSubType. `on_change` is called
/// (from DDS threads) whenever its match count changes, so the owner can wake its loop.
template <class T, class PST>
class Writer : public eprosima::fastdds::dds::DataWriterListener {
 public:
  Writer(Participant& p, const std::string& topic_name, const char* profile_name, const std::string& partition,
         std::function<void()> on_change = {})
      : on_change_(std::move(on_change)) {
    writer_ = p.create_writer(p.template topic<T, PST>(topic_name), profile_name, partition, this);
  }
  /// Returns false when the middleware refused the sample (logged by the caller).
  bool write(T& sample) { return writer_->write(&sample); }
  int matched() const { return matches_.current(); }
  bool matched_with(const ParticipantKey& p) const { return matches_.with(p); }
  eprosima::fastdds::dds::DataWriter* get() { return writer_; }
  /// Waits until every matched reader acknowledged what was written (shutdown).
  bool wait_acked(double seconds) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    matches_.update(s.current_count, s.total_count, s.current_count_change, s.last_subscription_handle);
    if (on_change_) on_change_();
  }

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;  // owned by the Participant
  MatchCount matches_;
  std::function<void()> on_change_;
};

/// Typed reader: every valid sample is handed to `on_sample` from a DDS thread; every
/// sample its BoundedType refused to decode is counted by reason and reported to
/// `on_refused` (same thread, after the take: no middleware lock is held), and so is every
/// sample Fast DDS dropped for being larger than the payload size (TooLarge, from Fast
/// DDS's logging thread: oversize.hpp; flush_oversize_drops() before reading the counts).
template <class T, class PST>
class Reader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Handler = std::function<void(T&&, const eprosima::fastdds::dds::SampleInfo&)>;
  using RefusalHandler = std::function<void(RejectReason why, std::uint32_t count)>;
  Reader(Participant& p, const std::string& topic_name, const char* profile_name, const std::string& partition,
         Handler on_sample, std::function<void()> on_change = {}, RefusalHandler on_refused = {})
      : on_sample_(std::move(on_sample)), on_change_(std::move(on_change)), on_refused_(std::move(on_refused)) {
    reader_ = p.create_reader(p.template topic<T, PST>(topic_name), profile_name, partition, this);
    oversize_ = std::make_unique<OversizeWatch>(reader_->type()->m_typeSize, [this] {
      ++refused_;
      if (on_refused_) on_refused_(RejectReason::TooLarge, 1);
    });
  }
  int matched() const { return matches_.current(); }
  int matched_total() const { return matches_.total(); }
  int matched_peak() const { return matches_.peak(); }
  bool matched_with(const ParticipantKey& p) const { return matches_.with(p); }
  /// Samples refused before decoding, all reasons (tests).
  std::uint64_t refused() const { return refused_.load(); }
  eprosima::fastdds::dds::DataReader* get() { return reader_; }

  void on_data_available(eprosima::fastdds::dds::DataReader* r) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    WireRefusals& refusals = wire_refusals();
    for (;;) {
      refusals.clear();
      const auto rc = r->take_next_sample(&sample, &info);
      for (int why = 0; why < kRejectReasons; ++why)
        if (const auto n = refusals.count[why]) {
          refused_ += n;
          if (on_refused_) on_refused_(static_cast<RejectReason>(why), n);
        }
      if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) break;
      if (info.valid_data && !refusals.last_failed) on_sample_(std::move(sample), info);
      sample = T();
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    matches_.update(s.current_count, s.total_count, s.current_count_change, s.last_publication_handle);
    if (on_change_) on_change_();
  }

 private:
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;  // owned by the Participant
  MatchCount matches_;
  Handler on_sample_;
  std::function<void()> on_change_;
  RefusalHandler on_refused_;
  std::atomic<std::uint64_t> refused_{0};
  std::unique_ptr<OversizeWatch> oversize_;  // last: gone before what its callback uses
};

}  // namespace swarm::dds
