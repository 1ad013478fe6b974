// Samples that Fast DDS itself drops for being larger than a reader's history payload size
// (swarm_qos.xml: PREALLOCATED histories sized by max_cdr_size), counted like every other
// refusal (`<kind>.too_large`, docs/DDS.md "Bounds").
//
// Why through the log: Fast DDS 2.9 drops such a sample in ReaderHistory::
// can_change_be_added_nts (also for a fragmented one, at its first fragment) and tells no
// DataReader listener: on_sample_rejected never fires and on_sample_lost only now and then,
// for the gap a later sample leaves (checked with integration.abuse.bounded's samples,
// docs/HARDENING.md). The one report is a log entry of category RTPS_READER_HISTORY,
//   "Change payload size of 'S' bytes is larger than the history payload size of 'P' bytes ..."
// which names no reader, only P. So every reader's payload size is made unique within the
// process (unique_payload_size, applied when a type is registered) and a LogConsumer maps
// P back to the reader. That entry is then no longer printed (the reader's refusal log
// reports it, bounded); every other Fast DDS log entry still goes to stdout as before.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace swarm::dds {

/// The smallest payload size >= `at_least` (in steps of 8 bytes) at least 8 bytes away from
/// every other one reserved in this process: Fast DDS's history payload is the type's size
/// plus a few bytes (2.9: 3), so a drop's P names one reader. A few bytes over the bound are
/// harmless (check_cdr still refuses what is over it). Reserved for the process's lifetime.
std::uint32_t unique_payload_size(std::size_t at_least);

/// The history payload size P named by a Fast DDS log entry that reports an oversize drop
/// (category RTPS_READER_HISTORY, the message above); 0 for any other entry.
std::uint32_t oversize_drop_payload(const std::string& category, const std::string& message);

/// While it lives, every oversize drop of a reader whose payload size is `payload_size`
/// calls `on_drop` (from Fast DDS's logging thread, no DDS lock held; under the registry's
/// lock, so it must not create or destroy a watch nor register a type).
class OversizeWatch {
 public:
  OversizeWatch(std::uint32_t payload_size, std::function<void()> on_drop);
  ~OversizeWatch();
  OversizeWatch(const OversizeWatch&) = delete;
  OversizeWatch& operator=(const OversizeWatch&) = delete;

 private:
  std::uint32_t payload_size_;
};

/// Waits until Fast DDS's logging thread handled every entry logged so far, so that the
/// counts are complete (before a process writes its figures). Call it holding no lock an
/// `on_drop` takes.
void flush_oversize_drops();

}  // namespace swarm::dds
