#include "participant.hpp"

#include "discovery.hpp"
#include "oversize.hpp"
#include "security.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <unistd.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#ifndef SWARM_QOS_SOURCE_PATH
#define SWARM_QOS_SOURCE_PATH ""
#endif

namespace swarm::dds {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;
namespace fdds = eprosima::fastdds::dds;

int resolve_domain(int cli) {
  long value = cli;
  std::string source = "--domain";
  if (cli < 0) {
    const char* env = std::getenv("SWARM_DOMAIN_ID");
    if (!env || !*env) return kDefaultDomain;
    source = "SWARM_DOMAIN_ID";
    char* end = nullptr;
    value = std::strtol(env, &end, 10);
    if (*end != '\0') throw std::invalid_argument(source + "=" + env + ": not an integer (domain ids are 0.." +
                                                  std::to_string(kMaxDomain) + ")");
  }
  if (value < 0 || value > kMaxDomain)
    throw std::invalid_argument(source + "=" + std::to_string(value) + ": domain ids are 0.." +
                                std::to_string(kMaxDomain));
  return static_cast<int>(value);
}

std::string mission_partition(const std::string& world_id) { return "swarm.mission." + world_id; }

WireRefusals& wire_refusals() {
  thread_local WireRefusals refusals;
  return refusals;
}

namespace topic {
std::string sensor(int agent_id) { return "swarm/uav/" + std::to_string(agent_id) + "/sensor"; }
}  // namespace topic

namespace {
std::filesystem::path exe_dir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : p.parent_path();
}

std::string do_load() {
  if (const char* user = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); user && *user) {
    // Fast DDS 2.9 reads this file only when asked: get_participant_qos_from_profile
    // alone does not load it.
    if (DomainParticipantFactory::get_instance()->load_profiles() != ReturnCode_t::RETCODE_OK)
      throw DdsError(std::string("cannot load the QoS profiles of FASTRTPS_DEFAULT_PROFILES_FILE=") + user);
    return std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + user;
  }
  std::vector<std::filesystem::path> candidates;
  if (const char* own = std::getenv("SWARM_QOS_FILE"); own && *own) {
    candidates.push_back(own);
  } else {
    const auto dir = exe_dir();
    if (!dir.empty()) {
      candidates.push_back(dir / "swarm_qos.xml");
      candidates.push_back(dir.parent_path() / "swarm_qos.xml");
      candidates.push_back(dir.parent_path() / "share" / "swarmsearch" / "swarm_qos.xml");
    }
    candidates.push_back(SWARM_QOS_SOURCE_PATH);
  }
  for (const auto& c : candidates) {
    if (c.empty() || !std::filesystem::exists(c)) continue;
    if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(c.string()) != ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot load QoS profiles from " + c.string() + " (see the Fast DDS log above)");
    return c.string();
  }
  std::string msg = "no QoS profile file swarm_qos.xml found (tried";
  for (const auto& c : candidates) msg.append(" ").append(c.string());
  msg.append("); set SWARM_QOS_FILE or FASTRTPS_DEFAULT_PROFILES_FILE");
  throw DdsError(msg);
}
}  // namespace

std::string load_qos_profiles() {
  static std::once_flag once;
  static std::string loaded;
  static std::string error;
  std::call_once(once, [] {
    try {
      loaded = do_load();
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  if (!error.empty()) throw DdsError(error);
  return loaded;
}

void set_shm_segment(fdds::DomainParticipantQos& pqos, std::size_t segment_bytes) {
  auto& t = pqos.transport();
  if (!t.use_builtin_transports || !t.user_transports.empty()) return;  // the profile chose its transports
  if (const char* env = std::getenv("SWARM_SHM_SEGMENT_MB"); env && *env) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (*end != '\0' || v < 0 || v > 1024)
      throw DdsError(std::string("SWARM_SHM_SEGMENT_MB=") + env + ": expected 0..1024 (0: Fast DDS default)");
    segment_bytes = static_cast<std::size_t>(v) << 20;
  }
  if (segment_bytes <= (512u << 10)) return;
  segment_bytes = std::min<std::size_t>(segment_bytes, std::size_t{1} << 30);
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(static_cast<std::uint32_t>(segment_bytes));
  t.user_transports.push_back(shm);  // shared memory first, then UDPv4, as the builtin ones
  t.user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  t.use_builtin_transports = false;
}

Participant::Participant(int domain, const std::string& name, std::size_t shm_segment_bytes, MessageBounds bounds)
    : domain_(domain), bounds_(bounds) {
  load_qos_profiles();
  auto* factory = DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(profile::kParticipant, pqos) != ReturnCode_t::RETCODE_OK)
    throw DdsError(std::string("QoS profile '") + profile::kParticipant + "' not found");
  pqos.name(name);
  set_shm_segment(pqos, shm_segment_bytes);
  apply_discovery(pqos, domain);
  const auto creds = process_credentials();
  if (creds) set_security_properties(pqos, *creds);
  participant_ = factory->create_participant(domain, pqos);
  if (!participant_ && creds)
    throw DdsError("cannot create a secure DomainParticipant on domain " + std::to_string(domain) +
                   ": Fast DDS refused the credentials " + creds->certificate.string() + ", " +
                   creds->permissions.string() + " or " + creds->governance.string() + " (its log above says why)");
  if (!participant_) throw DdsError("cannot create a DomainParticipant on domain " + std::to_string(domain));
}

Participant::~Participant() { close(); }

void Participant::close() {
  std::lock_guard<std::mutex> lock(m_);
  if (!participant_) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  publishers_.clear();
  subscribers_.clear();
  topics_.clear();
}

ParticipantKey Participant::key() const {
  ParticipantKey k{};
  const auto prefix = participant_->guid().guidPrefix;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = prefix.value[i];
  return k;
}

fdds::Publisher* Participant::publisher(const std::string& partition) {
  if (auto it = publishers_.find(partition); it != publishers_.end()) return it->second;
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  if (!partition.empty()) qos.partition().push_back(partition.c_str());
  fdds::Publisher* p = participant_->create_publisher(qos);
  if (!p) throw DdsError("cannot create a publisher for partition '" + partition + "'");
  return publishers_[partition] = p;
}

fdds::Subscriber* Participant::subscriber(const std::string& partition) {
  if (auto it = subscribers_.find(partition); it != subscribers_.end()) return it->second;
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!partition.empty()) qos.partition().push_back(partition.c_str());
  fdds::Subscriber* s = participant_->create_subscriber(qos);
  if (!s) throw DdsError("cannot create a subscriber for partition '" + partition + "'");
  return subscribers_[partition] = s;
}

fdds::Topic* Participant::topic(const std::string& name, std::unique_ptr<fdds::TopicDataType> type) {
  std::lock_guard<std::mutex> lock(m_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  const std::string type_name = type->getName();
  if (participant_->find_type(type_name).empty()) {
    // A payload size of its own in this process: an oversize drop names only that (oversize.hpp).
    type->m_typeSize = unique_payload_size(type->m_typeSize);
    fdds::TypeSupport ts(type.release());
    if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot register type " + type_name);
  }
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

fdds::DataWriter* Participant::create_writer(fdds::Topic* t, const char* profile_name, const std::string& partition,
                                            fdds::DataWriterListener* l) {
  std::lock_guard<std::mutex> lock(m_);
  fdds::Publisher* pub = publisher(partition);
  fdds::DataWriterQos qos;
  if (pub->get_datawriter_qos_from_profile(profile_name, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError(std::string("QoS profile '") + profile_name + "' not found");
  fdds::DataWriter* w = pub->create_datawriter(t, qos, l, fdds::StatusMask::publication_matched());
  if (!w) throw DdsError("cannot create a writer on " + t->get_name() + " with profile " + profile_name);
  return w;
}

fdds::DataReader* Participant::create_reader(fdds::Topic* t, const char* profile_name, const std::string& partition,
                                            fdds::DataReaderListener* l) {
  std::lock_guard<std::mutex> lock(m_);
  fdds::Subscriber* sub = subscriber(partition);
  fdds::DataReaderQos qos;
  if (sub->get_datareader_qos_from_profile(profile_name, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError(std::string("QoS profile '") + profile_name + "' not found");
  fdds::DataReader* r = sub->create_datareader(
      t, qos, l, fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
  if (!r) throw DdsError("cannot create a reader on " + t->get_name() + " with profile " + profile_name);
  return r;
}

}  // namespace swarm::dds
