// ViewFeed and ViewServer: what the page receives, hand-built messages, HTTP over loopback.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include <cstring>
#include <thread>

#include "feed.hpp"
#include "server.hpp"

namespace sv = swarm::view;
using nlohmann::json;

namespace {

sv::ViewInfo info(const std::string& mode = "live") {
  sv::ViewInfo i;
  i.mode = mode;
  i.source = "test";
  i.cells_x = 3;
  i.cells_y = 2;
  i.cell_size_m = 10;
  i.dt_s = 0.5;
  i.fov_radius_m = 15;
  i.team_size = 2;
  return i;
}

// The grid of UAV `uav` at step k as the file has it (serialized foxglove.Grid, 2 x 1 cells
// holding uav and k), and the JSON the page gets for it.
std::string grid_of(int uav, std::uint32_t k) {
  swarm::RecordLayout l;
  l.cells_x = 2;
  l.cells_y = 1;
  l.cell_size_m = 10;
  l.dt_s = 0.5;
  l.team_size = 2;
  return swarm::encode_grid({static_cast<float>(uav), static_cast<float>(k)}, k, l);
}
json view_grid(int uav, std::uint32_t k) { return json::parse(swarm::grid_view_json(grid_of(uav, k))); }

// One step as the recording has it: /uavs (two UAVs at (k+1, 1) and (1, 2)), /metrics, a grid per UAV.
std::vector<swarm::EncodedMessage> step_messages(std::uint32_t k) {
  json u = {{"step", k}, {"t", k * 0.5},
            {"uavs", {{{"id", 1}, {"m", k + 1}, {"n", 1}, {"heading", 0}, {"active", true}},
                      {{"id", 2}, {"m", 1}, {"n", 2}, {"heading", 2}, {"active", k != 2}}}},
            {"targets", json::array()}, {"links", {{1, 2}}}, {"maintained_links", json::array()}};
  return {{"/scene", "foxglove.SceneUpdate", "{}"},
          {"/uavs", "swarmsearch.Uavs", u.dump()},
          {"/metrics", "swarmsearch.Metrics", json{{"step", k}, {"coverage", 0.1 * k}}.dump()},
          {"/uav1/probability", "foxglove.Grid", grid_of(1, k)},
          {"/uav2/probability", "foxglove.Grid", grid_of(2, k)}};
}

}  // namespace

TEST(ViewFeed, StepsTrailAndGrids) {
  sv::ViewFeed feed(info(), 2);  // grids of the last two steps only
  EXPECT_FALSE(feed.step_json(-1, 1, swarm::MapLayer::Probability));
  for (std::uint32_t k = 0; k < 4; ++k) feed.push(k, step_messages(k));
  auto i = json::parse(feed.info_json());
  EXPECT_EQ(i["first"], 0);
  EXPECT_EQ(i["last"], 3);
  EXPECT_EQ(i["maps_from"], 2);
  auto s = json::parse(*feed.step_json(-1, 2, swarm::MapLayer::Probability));  // live: the last step
  EXPECT_EQ(s["step"], 3);
  EXPECT_EQ(s["grid"], view_grid(2, 3));
  // The page's data: base64 of the float32 values 2 (the UAV) and 3 (the step).
  const std::string raw = swarm::base64_decode(s["grid"]["data"].get<std::string>());
  ASSERT_EQ(raw.size(), 8u);
  float vals[2];
  std::memcpy(vals, raw.data(), 8);
  EXPECT_EQ(vals[0], 2.0f);
  EXPECT_EQ(vals[1], 3.0f);
  EXPECT_EQ(s["metrics"]["coverage"], json(0.1 * 3));
  // Trail: UAV 1 at (1,1) (2,1) (3,1) (4,1); UAV 2 is inactive at step 2, so not in it.
  EXPECT_EQ(s["trail"]["1"], json::parse("[[1,1],[2,1],[3,1],[4,1]]"));
  EXPECT_EQ(s["trail"]["2"], json::parse("[[1,2],[1,2],[1,2]]"));
  auto old = json::parse(*feed.step_json(1, 1, swarm::MapLayer::Probability, 1));
  EXPECT_EQ(old["step"], 1);
  EXPECT_TRUE(old["grid"].is_null());  // dropped: only the last two steps keep grids
  EXPECT_EQ(old["trail"]["1"], json::parse("[[2,1]]"));
  EXPECT_TRUE(json::parse(*feed.step_json(3, 1, swarm::MapLayer::Uncertainty))["grid"].is_null());
  auto rows = json::parse(feed.metrics_json(2))["rows"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["step"], 2);
}

TEST(ViewFeed, EveryKStepsSeeksToTheHeldStepAtOrBelow) {
  sv::ViewFeed feed(info("replay"), 0);
  for (std::uint32_t k : {0u, 5u, 10u}) feed.push(k, step_messages(k));
  EXPECT_EQ(json::parse(*feed.step_json(7, 1, swarm::MapLayer::Probability))["step"], 5);
  feed.seek(9);
  EXPECT_EQ(feed.playback().cursor, 5);
  feed.step_by(1);
  EXPECT_EQ(feed.playback().cursor, 10);
  feed.step_by(5);
  EXPECT_EQ(feed.playback().cursor, 10);  // clamped
  feed.seek(-3);
  EXPECT_EQ(feed.playback().cursor, 0);
  EXPECT_EQ(json::parse(*feed.step_json(-1, 1, swarm::MapLayer::Probability))["step"], 0);  // replay: the cursor
  EXPECT_TRUE(feed.advance_to_time(2.6));  // step 5.2 -> held step 5, more follow
  EXPECT_EQ(feed.playback().cursor, 5);
  EXPECT_FALSE(feed.advance_to_time(5.0));  // step 10, the last
  EXPECT_THROW(feed.set_speed(0), std::invalid_argument);
  EXPECT_THROW(feed.push(11, {{"/metrics", "swarmsearch.Metrics", "{}"}}), std::invalid_argument);  // no /uavs
}

TEST(ViewFeed, RepeatedStepReplacesInPlace) {
  sv::ViewFeed feed(info(), 0);
  feed.push(0, step_messages(0));
  feed.push(1, step_messages(1));
  auto again = step_messages(0);
  again[2].data = json{{"step", 0}, {"coverage", 42}}.dump();
  feed.push(0, again);
  EXPECT_EQ(json::parse(feed.info_json())["steps"], 2);
  EXPECT_EQ(json::parse(*feed.step_json(0, 1, swarm::MapLayer::Probability))["metrics"]["coverage"], 42);
}

TEST(ViewServer, ServesPageAndApiAndRefusesABoundPort) {
  sv::ViewFeed feed(info("replay"), 0);
  for (std::uint32_t k = 0; k < 3; ++k) feed.push(k, step_messages(k));
  sv::ViewServer server(feed);
  const int port = server.start("127.0.0.1", 0);
  ASSERT_GT(port, 0);
  httplib::Client c("127.0.0.1", port);
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("swarmsearch view"), std::string::npos);
  EXPECT_EQ(page->body.find("http"), std::string::npos) << "the page must load nothing from elsewhere";
  auto s = c.Get("/api/step?k=1&uav=2&layer=probability");
  ASSERT_TRUE(s);
  EXPECT_EQ(json::parse(s->body)["grid"], view_grid(2, 1));
  EXPECT_EQ(c.Get("/api/step?k=1&uav=3")->status, 400);
  EXPECT_EQ(c.Get("/api/step?layer=heat")->status, 400);
  EXPECT_EQ(c.Get("/api/step?k=x")->status, 400);
  auto ctl = c.Post("/api/control?action=seek&k=2", "", "text/plain");
  ASSERT_TRUE(ctl);
  EXPECT_EQ(json::parse(ctl->body)["cursor"], 2);
  EXPECT_EQ(json::parse(ctl->body)["playing"], false);
  EXPECT_EQ(c.Post("/api/control?action=jump", "", "text/plain")->status, 400);
  sv::ViewServer second(feed);
  EXPECT_THROW(second.start("127.0.0.1", port), sv::BindError);
}

TEST(ReplayClock, PlaysAtSpeedAndStopsAtTheEnd) {
  sv::ViewFeed feed(info("replay"), 0);
  for (std::uint32_t k = 0; k < 5; ++k) feed.push(k, step_messages(k));
  feed.set_speed(50);  // 5 steps of 0.5 s: 2.5 s recorded, 50 ms of wall clock
  std::vector<std::int64_t> seen;
  std::mutex m;
  {
    sv::ReplayClock clock(feed, [&](std::int64_t k) { std::lock_guard<std::mutex> l(m); seen.push_back(k); });
    for (int i = 0; i < 200 && feed.playback().playing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_FALSE(feed.playback().playing);
  EXPECT_EQ(feed.playback().cursor, 4);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), 0);
  EXPECT_EQ(seen.back(), 4);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
}
