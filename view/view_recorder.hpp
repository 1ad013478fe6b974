// The embedded view (swarm-sim --view-port): a Recorder that feeds the view with the
// frames the engine records, encoded as the file encodes them (docs/VIEW.md).
#pragma once

#include "encode.hpp"
#include "feed.hpp"
#include "frame.hpp"
#include "swarm/config.hpp"

namespace swarm::view {

/// The drawing shape of a mission.
ViewInfo view_info(const MissionConfig& cfg, const std::string& mode, const std::string& source);
/// The recording layout of a mission (grid, dt, team, recording.maps), as the file has it.
RecordLayout record_layout(const MissionConfig& cfg);

class ViewRecorder : public Recorder {
 public:
  ViewRecorder(ViewFeed& feed, RecordLayout layout) : feed_(feed), layout_(std::move(layout)) {}
  void write(const RecordFrame& frame) override { feed_.push(frame.step, encode_frame(frame, layout_)); }
  void close() override { feed_.finish(); }

 private:
  ViewFeed& feed_;
  RecordLayout layout_;
};

}  // namespace swarm::view
