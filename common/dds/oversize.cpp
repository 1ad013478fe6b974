#include "oversize.hpp"

#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutConsumer.hpp>

namespace swarm::dds {

namespace {
namespace flog = eprosima::fastdds::dds;
constexpr std::uint32_t kSlack = 8;  // reserved payload sizes are at least this far apart

struct Registry {
  std::mutex m;
  std::set<std::uint32_t> sizes;                          // unique_payload_size
  std::map<std::uint32_t, std::function<void()>> watches;  // payload size -> reader
};
// Never destroyed: Fast DDS's logging thread may still consume entries during static destruction.
Registry& registry() {
  static auto* r = new Registry;
  return *r;
}

/// Counts oversize drops, passes every other entry to the stdout consumer Fast DDS had.
class Consumer : public flog::LogConsumer {
 public:
  void Consume(const flog::Log::Entry& e) override {
    if (const auto p = oversize_drop_payload(e.context.category ? e.context.category : "", e.message)) {
      // Called under the registry's lock, so that ~OversizeWatch waits for a call in progress.
      auto& r = registry();
      std::lock_guard<std::mutex> lock(r.m);
      // Fast DDS's history payload is the type's payload size plus up to kSlack bytes (2.9: + 3).
      if (auto it = r.watches.upper_bound(p); it != r.watches.begin() && p - (--it)->first < kSlack)
        return it->second();
    }
    out_.Consume(e);
  }

 private:
  flog::StdoutConsumer out_;
};

void install_consumer() {
  static std::once_flag once;
  std::call_once(once, [] {
    flog::Log::ClearConsumers();  // the default stdout consumer: Consumer prints through its own
    flog::Log::RegisterConsumer(std::make_unique<Consumer>());
  });
}
}  // namespace

std::uint32_t unique_payload_size(std::size_t at_least) {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.m);
  auto size = static_cast<std::uint32_t>(at_least);
  auto too_close = [&] {
    const auto it = r.sizes.lower_bound(size > kSlack ? size - kSlack + 1 : 0);
    return it != r.sizes.end() && *it < size + kSlack;
  };
  while (too_close()) size += kSlack;
  r.sizes.insert(size);
  return size;
}

std::uint32_t oversize_drop_payload(const std::string& category, const std::string& message) {
  static const std::string kKey = "is larger than the history payload size of '";
  if (category != "RTPS_READER_HISTORY") return 0;
  const auto at = message.find(kKey);
  if (at == std::string::npos) return 0;
  const char* digits = message.c_str() + at + kKey.size();
  char* end = nullptr;
  const unsigned long v = std::strtoul(digits, &end, 10);
  if (end == digits || *end != '\'' || v == 0 || v > UINT32_MAX) return 0;
  return static_cast<std::uint32_t>(v);
}

OversizeWatch::OversizeWatch(std::uint32_t payload_size, std::function<void()> on_drop) : payload_size_(payload_size) {
  install_consumer();
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.m);
  r.watches[payload_size_] = std::move(on_drop);
}

OversizeWatch::~OversizeWatch() {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.m);
  r.watches.erase(payload_size_);
}

void flush_oversize_drops() { flog::Log::Flush(); }

}  // namespace swarm::dds
