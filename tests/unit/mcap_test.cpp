// The MCAP writer and reader (common/record/) and the frame encoder: round trips, the
// file layout of docs/RECORDING.md, hand-computed encodings, and corrupt files refused
// with the offset and record named.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iterator>
#include <sstream>
#include <chrono>
#include <thread>

#include "encode.hpp"
#include "engine.hpp"
#include "swarm/maps.hpp"
#include "mcap_reader.hpp"
#include "mcap_recorder.hpp"
#include "mcap_writer.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("swarm_mcap_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
}

/// Two channels, 3 chunks (chunk_size small), messages at t = 10 * i ns.
fs::path write_sample(const std::string& name, int messages = 30) {
  const auto path = temp_file(name);
  mcap::WriterOptions o;
  o.library = "swarmsearch test";
  o.chunk_size = 200;
  mcap::Writer w(path, o);
  const auto s = w.add_schema("swarmsearch.Test", "jsonschema", R"({"type":"object"})");
  const auto a = w.add_channel(s, "/a", "json");
  const auto b = w.add_channel(s, "/b", "json", {{"k", "v"}});
  w.add_metadata("swarmsearch", {{"cells_x", "50"}, {"dt_s", "2"}});
  for (int i = 0; i < messages; ++i)
    w.write_message(i % 2 ? b : a, static_cast<std::uint32_t>(i), 10u * i, 10u * i, "{\"i\":" + std::to_string(i) + "}");
  w.close();
  return path;
}

TEST(Mcap, Crc32OfTheCheckString) {
  // The standard check value of CRC-32/ISO-HDLC.
  EXPECT_EQ(mcap::crc32("123456789", 9), 0xCBF43926u);
  // Continuing a CRC equals the CRC of the concatenation.
  EXPECT_EQ(mcap::crc32("6789", 4, mcap::crc32("12345", 5)), 0xCBF43926u);
}

TEST(Mcap, RoundTripKeepsEverythingInLogTimeOrder) {
  const auto path = write_sample("round.mcap");
  const auto bytes = slurp(path);
  ASSERT_EQ(bytes.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  ASSERT_EQ(bytes.substr(bytes.size() - 8), std::string("\x89MCAP0\r\n", 8));
  mcap::Reader r(path);
  EXPECT_EQ(r.profile(), "");
  EXPECT_EQ(r.library(), "swarmsearch test");
  ASSERT_EQ(r.schemas().size(), 1u);
  EXPECT_EQ(r.schemas().at(1).name, "swarmsearch.Test");
  EXPECT_EQ(r.schemas().at(1).encoding, "jsonschema");
  ASSERT_EQ(r.channels().size(), 2u);
  ASSERT_NE(r.channel("/b"), nullptr);
  EXPECT_EQ(r.channel("/b")->metadata.at("k"), "v");
  EXPECT_EQ(r.channel("/b")->message_encoding, "json");
  EXPECT_GE(r.chunks().size(), 3u);
  ASSERT_TRUE(r.statistics().has_value());
  EXPECT_EQ(r.statistics()->message_count, 30u);
  EXPECT_EQ(r.statistics()->chunk_count, r.chunks().size());
  EXPECT_EQ(r.statistics()->message_end_time, 290u);
  EXPECT_EQ(r.statistics()->channel_message_counts.at(r.channel("/a")->id), 15u);
  EXPECT_EQ(r.metadata("swarmsearch")->at("cells_x"), "50");
  EXPECT_FALSE(r.metadata("other").has_value());
  const auto all = r.messages();
  ASSERT_EQ(all.size(), 30u);
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(all[i].log_time, 10u * i);
    EXPECT_EQ(all[i].sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(all[i].data, "{\"i\":" + std::to_string(i) + "}");
  }
  EXPECT_NO_THROW(r.validate());
}

TEST(Mcap, SeeksByTimeAndTopic) {
  mcap::Reader r(write_sample("seek.mcap"));
  mcap::ReadOptions o;
  o.topics = {"/b"};
  o.start_time = 100;
  o.end_time = 150;
  const auto m = r.messages(o);
  ASSERT_EQ(m.size(), 3u);  // 110, 130, 150
  EXPECT_EQ(m[0].log_time, 110u);
  EXPECT_EQ(m[2].log_time, 150u);
}

TEST(Mcap, FlippedChunkByteIsACrcOrZstdErrorNamingTheChunk) {
  const auto path = write_sample("flip.mcap");
  auto bytes = slurp(path);
  const auto chunk = mcap::Reader(path).chunks().at(1);
  bytes[chunk.offset + chunk.length - 3] ^= 0x5A;  // inside the compressed records
  spit(path, bytes);
  mcap::Reader r(path);  // the summary is intact
  try {
    r.messages();
    FAIL() << "a corrupt chunk was read";
  } catch (const mcap::FormatError& e) {
    EXPECT_EQ(e.offset(), chunk.offset);
    EXPECT_NE(std::string(e.what()).find("(Chunk)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.validate(), mcap::FormatError);
}

TEST(Mcap, FlippedSummaryByteIsASummaryCrcError) {
  const auto path = write_sample("summary.mcap");
  auto bytes = slurp(path);
  bytes[bytes.size() - 8 - 40] ^= 1;  // in the summary offsets
  spit(path, bytes);
  try {
    mcap::Reader r(path);
    FAIL() << "a corrupt summary was read";
  } catch (const mcap::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("summary CRC mismatch"), std::string::npos) << e.what();
  }
}

TEST(Mcap, TruncatedFileIsRecoveredUpToItsLastWholeChunk) {
  // A writer killed mid-run: cut at every byte of the data section, the reader keeps
  // exactly the messages of the chunks that are whole before the cut.
  const auto path = write_sample("trunc.mcap");
  const auto bytes = slurp(path);
  const mcap::Reader full(path);
  ASSERT_FALSE(full.recovered());
  const auto all = full.messages();
  ASSERT_GE(full.chunks().size(), 3u);
  const auto cut_path = temp_file("trunc_cut.mcap");
  for (std::size_t cut = full.chunks().front().offset; cut < full.data_end(); cut += 7) {
    spit(cut_path, bytes.substr(0, cut));
    const mcap::Reader r(cut_path);
    EXPECT_TRUE(r.recovered());
    EXPECT_EQ(r.channels().size(), 2u);
    std::vector<std::uint32_t> want, got;
    for (const auto& c : full.chunks())
      if (c.offset + c.length <= cut)
        for (const auto& m : full.messages({{}, c.start_time, c.end_time})) want.push_back(m.sequence);
    for (const auto& m : r.messages()) got.push_back(m.sequence);
    EXPECT_EQ(got, want) << "cut at " << cut;
    EXPECT_NO_THROW(r.validate()) << "cut at " << cut;
    EXPECT_EQ(r.metadata("swarmsearch")->at("cells_x"), "50");
  }
  // The last chunk whole, then a flipped byte inside it: still refused.
  const auto& last = full.chunks().back();
  auto torn = bytes.substr(0, last.offset + last.length + 3);
  torn[last.offset + last.length - 2] ^= 1;  // in its compressed records
  spit(cut_path, torn);
  const mcap::Reader r(cut_path);
  EXPECT_TRUE(r.recovered());
  EXPECT_THROW(r.messages(), mcap::FormatError);
  EXPECT_THROW(r.validate(), mcap::FormatError);
}

TEST(Mcap, DataSectionCrcCoversEveryByteBeforeDataEnd) {
  const auto path = write_sample("data.mcap");
  auto bytes = slurp(path);
  bytes[26] ^= 1;  // in the header's library string (magic 8 + record header 9 + two lengths 8): no chunk CRC covers it
  spit(path, bytes);
  mcap::Reader r(path);
  try {
    r.validate();
    FAIL() << "a changed header passed validate()";
  } catch (const mcap::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("data section CRC mismatch"), std::string::npos) << e.what();
  }
}

TEST(RecordEncode, SceneAndUavsTextIsNlohmannsOwnDump) {
  // The scene and /uavs JSON are written by hand: they must be the text nlohmann's dump()
  // gives for the same values (parse + dump is the identity) with the fields in place.
  RecordLayout l;
  l.cells_x = 4;
  l.cells_y = 3;
  l.cell_size_m = 2.5;
  l.dt_s = 0.1;
  l.team_size = 2;
  RecordFrame f;
  f.step = 7;
  f.t = 0.7000000000000001;
  f.uavs = {{1, true, {{2, 3}, 5}, {-1.25, 1.25}, 7.5, {{{3, 3}, 0}, {{4, 3}, 1}}},
            {2, false, {{1, 1}, 0}, {-3.75, -2.5}, 0, {}}};
  f.targets = {{1, {4, 1}, true, false}, {2, {1, 2}, true, true}, {3, {2, 2}, false, false}};
  f.links = {{1, 2}, {1, 9}};
  f.maintained_links = {{1, 2}};
  const auto msgs = encode_frame(f, l);
  ASSERT_GE(msgs.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const auto j = nlohmann::ordered_json::parse(msgs[i].data);
    EXPECT_EQ(j.dump(), msgs[i].data) << msgs[i].topic;
  }
  const auto scene = nlohmann::ordered_json::parse(msgs[0].data);
  ASSERT_EQ(scene["entities"].size(), 4u);
  const auto& u1 = scene["entities"][0];
  EXPECT_EQ(u1["id"], "uav1");
  EXPECT_EQ(u1["timestamp"]["nsec"], 700000000);
  EXPECT_DOUBLE_EQ(u1["arrows"][0]["pose"]["orientation"]["z"].get<double>(), std::sin(5 * M_PI / 8));
  EXPECT_EQ(u1["lines"][0]["points"].size(), 3u);
  EXPECT_EQ(u1["cylinders"][0]["size"]["x"], 15.0);
  const auto& u2 = scene["entities"][1];
  EXPECT_TRUE(u2["cylinders"].empty());  // no field of view
  EXPECT_TRUE(u2["lines"].empty());      // no plan
  EXPECT_EQ(u2["arrows"][0]["color"]["a"], 0.3);
  EXPECT_EQ(scene["entities"][2]["lines"][0]["points"].size(), 2u);  // the link to an unknown UAV is not drawn
  EXPECT_EQ(scene["entities"][3]["cubes"][1]["color"]["g"], 0.8);    // confirmed: green
  const auto uavs = nlohmann::ordered_json::parse(msgs[1].data);
  EXPECT_EQ(uavs["uavs"][0]["planned"][1], nlohmann::ordered_json::array({4, 3, 1}));
  EXPECT_EQ(uavs["uavs"][1]["active"], false);
  EXPECT_EQ(uavs["links"].size(), 2u);
  EXPECT_EQ(msgs[1].data.substr(0, 32), R"({"step":7,"t":0.7000000000000001)");
}

TEST(RecordEncode, Base64OfHandComputedBytes) {
  const float one = 1.0f;  // 00 00 80 3f
  EXPECT_EQ(base64_encode(&one, 4), "AACAPw==");
  EXPECT_EQ(base64_encode("Man", 3), "TWFu");
  EXPECT_EQ(base64_encode("Ma", 2), "TWE=");
  EXPECT_EQ(base64_decode("TWE="), "Ma");
  EXPECT_EQ(base64_decode("TWFu"), "Man");
  EXPECT_THROW(base64_decode("TWF"), std::invalid_argument);
  EXPECT_THROW(base64_decode("TW!u"), std::invalid_argument);
}

TEST(RecordEncode, LogTimeIsRoundedNanoseconds) {
  EXPECT_EQ(log_time_ns(0, 2.0), 0u);
  EXPECT_EQ(log_time_ns(3, 0.1), 300000000u);  // 3 * 0.1 = 0.30000000000000004
  EXPECT_EQ(log_time_ns(7, 2.5), 17500000000u);
}

std::string hex_bytes(const std::string& hex) {  // "0a 02 ..." -> bytes
  std::string out;
  std::istringstream in(hex);
  for (std::string b; in >> b;) out += static_cast<char>(std::stoi(b, nullptr, 16));
  return out;
}

TEST(RecordEncode, GridIsTheProtobufFoxgloveGridOfHandComputedBytes) {
  RecordLayout l;
  l.cells_x = 2;
  l.cells_y = 3;
  l.cell_size_m = 40;
  l.dt_s = 2;
  l.team_size = 1;
  const std::vector<float> v = {1, 0, 0, 0, 0, 0.5f};  // (1,1) = 1, (2,3) = 0.5
  // The protobuf wire format of foxglove.Grid (foxglove/Grid.proto) worked out by hand:
  // fields in number order, proto3 zeros left out (pose z, orientation x y z, offset 0).
  const std::string want = hex_bytes(
      "0a 02 08 06"                                    // 1 timestamp {seconds: 6} (step 3 x 2 s)
      " 12 03 6d 61 70"                                // 2 frame_id "map"
      " 1a 1f 0a 12 09 00 00 00 00 00 00 44 c0"        // 3 pose {position {x: -40
      " 11 00 00 00 00 00 00 4e c0"                    //   y: -60}
      " 12 09 21 00 00 00 00 00 00 f0 3f"              //   orientation {w: 1}}
      " 25 02 00 00 00"                                // 4 column_count (fixed32) 2
      " 2a 12 09 00 00 00 00 00 00 44 40 11 00 00 00 00 00 00 44 40"  // 5 cell_size {40, 40}
      " 35 08 00 00 00"                                // 6 row_stride 8
      " 3d 04 00 00 00"                                // 7 cell_stride 4
      " 42 09 0a 05 76 61 6c 75 65 18 07"              // 8 fields [{name "value", type FLOAT32}]
      " 4a 18 00 00 80 3f 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 3f");  // 9 data
  const std::string got = encode_grid(v, 3, l);
  EXPECT_EQ(got, want);
  EXPECT_EQ(decode_grid(got), v);
  EXPECT_THROW(encode_grid({1, 2}, 0, l), std::invalid_argument);
  EXPECT_THROW(decode_grid("not a grid"), std::invalid_argument);
  // A grid of two fields per cell, or data that is not whole rows, is not one of ours.
  std::string two_fields = got;
  two_fields += hex_bytes("42 09 0a 05 76 61 6c 75 65 18 07");
  EXPECT_THROW(decode_grid(two_fields), std::invalid_argument);
  EXPECT_THROW(decode_grid(got.substr(0, got.size() - 28) + hex_bytes("4a 04 00 00 80 3f")), std::invalid_argument);
}

TEST(RecordEncode, GridViewJsonIsTheSameGridForTheBrowser) {
  RecordLayout l;
  l.cells_x = 2;
  l.cells_y = 3;
  l.cell_size_m = 40;
  l.dt_s = 2;
  l.team_size = 1;
  const std::vector<float> v = {1, 0, 0, 0, 0, 0.5f};
  const auto text = grid_view_json(encode_grid(v, 3, l));
  const auto j = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(j.dump(), text);
  EXPECT_EQ(j["timestamp"]["sec"], 6);
  EXPECT_EQ(j["timestamp"]["nsec"], 0);
  EXPECT_EQ(j["frame_id"], "map");
  EXPECT_EQ(j["pose"]["position"]["x"], -40.0);
  EXPECT_EQ(j["pose"]["position"]["y"], -60.0);
  EXPECT_EQ(j["pose"]["orientation"]["w"], 1.0);
  EXPECT_EQ(j["column_count"], 2);
  EXPECT_EQ(j["cell_size"]["x"], 40.0);
  EXPECT_EQ(j["row_stride"], 8);
  EXPECT_EQ(j["cell_stride"], 4);
  EXPECT_EQ(j["fields"][0]["name"], "value");
  EXPECT_EQ(j["fields"][0]["type"], 7);
  // 1.0f, 0 x 4, 0.5f (00 00 00 3f): 24 bytes.
  EXPECT_EQ(j["data"], "AACAPwAAAAAAAAAAAAAAAAAAAAAAAAA/");
  EXPECT_THROW(grid_view_json("not a grid"), std::invalid_argument);
}

TEST(RecordEncode, GridSchemaIsTheDescriptorSetOfGridAndItsImports) {
  EXPECT_EQ(record_schemas()[0].name, "foxglove.Grid");
  EXPECT_EQ(record_schemas()[0].encoding, "protobuf");
  EXPECT_EQ(record_schemas()[0].data, grid_descriptor_set());
  google::protobuf::FileDescriptorSet set;
  ASSERT_TRUE(set.ParseFromString(grid_descriptor_set()));
  std::vector<std::string> names;
  for (const auto& f : set.file()) names.push_back(f.name());
  // Every file after the files it imports, Grid.proto last (a pool can add them in order).
  EXPECT_EQ(names, (std::vector<std::string>{"foxglove/PackedElementField.proto", "foxglove/Quaternion.proto",
                                             "foxglove/Vector3.proto", "foxglove/Pose.proto", "foxglove/Vector2.proto",
                                             "google/protobuf/timestamp.proto", "foxglove/Grid.proto"}));
  google::protobuf::DescriptorPool pool;  // empty: everything must come from the set
  for (const auto& f : set.file()) ASSERT_NE(pool.BuildFile(f), nullptr) << f.name();
  const auto* grid = pool.FindMessageTypeByName("foxglove.Grid");
  ASSERT_NE(grid, nullptr);
  EXPECT_EQ(grid->FindFieldByName("data")->number(), 9);
  EXPECT_EQ(grid->FindFieldByName("data")->type(), google::protobuf::FieldDescriptor::TYPE_BYTES);
  EXPECT_EQ(grid->FindFieldByName("column_count")->type(), google::protobuf::FieldDescriptor::TYPE_FIXED32);
  EXPECT_EQ(grid->FindFieldByName("timestamp")->message_type()->full_name(), "google.protobuf.Timestamp");
}

TEST(RecordEncode, FrameGivesTheContractChannelsInOrder) {
  RecordLayout l;
  l.cells_x = 2;
  l.cells_y = 2;
  l.cell_size_m = 10;
  l.dt_s = 1;
  l.team_size = 2;
  l.maps = {MapLayer::Probability, MapLayer::Revisit};
  const auto channels = record_channels(l);
  ASSERT_EQ(channels.size(), 8u);
  EXPECT_EQ(channels[0].topic, "/scene");
  EXPECT_EQ(channels[0].schema, "foxglove.SceneUpdate");
  EXPECT_EQ(channels[3].topic, "/links");
  EXPECT_EQ(channels[4].topic, "/uav1/probability");
  EXPECT_EQ(channels[5].topic, "/uav1/revisit");
  EXPECT_EQ(channels[7].topic, "/uav2/revisit");
  EXPECT_EQ(channels[7].schema, "foxglove.Grid");
  EXPECT_EQ(channels[7].message_encoding, "protobuf");
  EXPECT_EQ(channels[0].message_encoding, "json");

  RecordFrame f;
  f.step = 4;
  f.t = 4;
  RecordedUav u;
  u.id = 1;
  u.pose = {{2, 1}, 2};
  u.position = {5, -5};
  u.planned = {{{2, 2}, 2}};
  f.uavs = {u};
  f.targets = {{1, {1, 2}, true, false}};
  f.links = {{1, 2}};
  f.metrics_json = R"({"step":4,"t_s":4})";
  f.link_stats_json = R"([{"src":1,"dst":2}])";
  RecordedMaps m;
  m.id = 1;
  m.probability = {0.5f, 0.5f, 0.5f, 0.5f};
  m.pheromone = {1, 1, 1, 1};  // not a chosen layer
  f.maps = {m};
  const auto out = encode_frame(f, l);
  ASSERT_EQ(out.size(), 5u);  // scene, uavs, metrics, links, uav1/probability
  EXPECT_EQ(out[2].data, f.metrics_json);
  EXPECT_EQ(out[3].data, R"({"step":4,"links":[{"src":1,"dst":2}]})");
  EXPECT_EQ(out[4].topic, "/uav1/probability");
  const auto uavs = nlohmann::json::parse(out[1].data);
  EXPECT_EQ(uavs["uavs"][0]["m"], 2);
  EXPECT_EQ(uavs["uavs"][0]["heading"], 2);
  EXPECT_EQ(uavs["uavs"][0]["planned"][0], nlohmann::json({2, 2, 2}));
  EXPECT_EQ(uavs["targets"][0]["detected"], true);
  EXPECT_EQ(uavs["links"][0], nlohmann::json({1, 2}));
  const auto scene = nlohmann::json::parse(out[0].data);
  const auto& arrow = scene["entities"][0]["arrows"][0];
  // Heading 2 = north: yaw 90 degrees, quaternion (0, 0, sin 45, cos 45).
  EXPECT_NEAR(arrow["pose"]["orientation"]["z"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(arrow["pose"]["position"]["x"], 5.0);
  // The planned cell (2, 2) of a 2 x 2 grid of 10 m cells centred on the origin: (5, 5).
  EXPECT_EQ(scene["entities"][0]["lines"][0]["points"][1]["y"], 5.0);
}

TEST(McapRecorder, TheWriterThreadsErrorReachesTheCaller) {
  // Encoding runs on the recorder's thread: a malformed frame (a map of the wrong size)
  // is rethrown by a later write() or by close(), and again by every later close().
  RecordLayout l;
  l.cells_x = 2;
  l.cells_y = 2;
  l.cell_size_m = 10;
  l.dt_s = 0.5;
  l.team_size = 1;
  const auto path = temp_file("rec_error.mcap");
  McapRecorder rec(path, l, {"abc123", "0.1.0", 1});
  RecordFrame bad;
  bad.maps = {{1, {0.1f, 0.2f, 0.3f}, {}, {}, {}}};
  bool thrown = false;
  try {
    rec.write(bad);
    for (std::uint32_t k = 1; k < 10 * McapRecorder::kQueueFrames; ++k) {
      RecordFrame f;
      f.step = k;
      rec.write(f);
    }
    rec.close();
  } catch (const std::invalid_argument& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("3 values for a 2 x 2 grid"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
  EXPECT_THROW(rec.close(), std::invalid_argument);  // sticky
}

TEST(McapRecorder, TheFileDependsOnTheFramesNotOnTheWriterThreadsTiming) {
  // Chunks close by size: the same frames give the same bytes, whether the writer
  // thread keeps up (a pause between frames) or the queue is full.
  RecordLayout l;
  l.cells_x = 20;
  l.cells_y = 20;
  l.cell_size_m = 10;
  l.dt_s = 0.5;
  l.team_size = 2;
  auto run = [&](const std::string& name, bool pause) {
    const auto path = temp_file(name);
    McapRecorder rec(path, l, {"abc123", "0.1.0", 1});
    for (std::uint32_t k = 0; k < 400; ++k) {
      RecordFrame f;
      f.step = k;
      f.t = k * 0.5;
      for (int id = 1; id <= 2; ++id) {
        std::vector<float> v(400);
        for (std::size_t c = 0; c < v.size(); ++c) v[c] = static_cast<float>((k * 31 + c * 7 + id) % 101) / 100;
        f.maps.push_back({id, v, v, v, v});
      }
      rec.write(std::move(f));
      if (pause && k % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    rec.close();
    return slurp(path);
  };
  const auto a = run("timing_a.mcap", false), b = run("timing_b.mcap", true);
  EXPECT_EQ(a, b);
  EXPECT_GT(mcap::Reader(temp_file("timing_a.mcap")).chunks().size(), 1u);
}

TEST(McapRecorder, WritesTheMetadataRecordAndOneMessagePerChannelAndFrame) {
  RecordLayout l;
  l.cells_x = 2;
  l.cells_y = 2;
  l.cell_size_m = 10;
  l.dt_s = 0.5;
  l.team_size = 1;
  const auto path = temp_file("rec.mcap");
  {
    McapRecorder rec(path, l, {"abc123", "0.1.0", 2});
    for (std::uint32_t k = 0; k < 6; k += 2) {
      RecordFrame f;
      f.step = k;
      f.t = k * 0.5;
      f.maps = {{1, {0.1f, 0.2f, 0.3f, 0.4f}, {1, 1, 1, 1}, {0, 0, 0, 0}, {0, 1, 0, 1}}};
      rec.write(f);
    }
    rec.close();
  }
  mcap::Reader r(path);
  r.validate();
  EXPECT_EQ(r.library(), "swarmsearch 0.1.0");
  const auto meta = *r.metadata("swarmsearch");
  EXPECT_EQ(meta.at("mission_hash"), "abc123");
  EXPECT_EQ(meta.at("every_steps"), "2");
  EXPECT_EQ(meta.at("dt_s"), "0.5");
  EXPECT_EQ(meta.at("cell_size_m"), "10");
  EXPECT_EQ(meta.at("team_size"), "1");
  EXPECT_EQ(meta.size(), 8u);
  mcap::ReadOptions o;
  o.topics = {"/uav1/revisit"};
  const auto m = r.messages(o);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[2].sequence, 4u);
  EXPECT_EQ(m[2].log_time, 2000000000u);
  EXPECT_EQ(m[2].publish_time, 2000000000u);
  EXPECT_EQ(decode_grid(m[2].data), (std::vector<float>{0, 1, 0, 1}));
  // No metrics_json in these frames: no /metrics messages; /links always.
  EXPECT_EQ(r.statistics()->channel_message_counts.count(r.channel("/metrics")->id), 0u);
  EXPECT_EQ(r.statistics()->message_count, 3u * (3 + 4));
}

// ---- the frames the World records (docs/RECORDING.md "Where the frames come from") ----

MissionConfig small_mission() {
  MissionConfig cfg;
  cfg.grid = {20, 10, 40.0};
  cfg.team.size = 2;
  cfg.team.uavs = {{5, 5, 0}, {15, 5, 180}};
  cfg.targets.count = 1;
  cfg.targets.cells = {{6, 5}};
  cfg.time.max_steps = 50;
  cfg.validate();
  return cfg;
}

TEST(RecordFrames, OnlyWhenAskedAndOnTheRecordedSteps) {
  MissionConfig cfg = small_mission();
  cfg.recording.every_steps = 3;
  EmbeddedEngine off(cfg);
  EXPECT_FALSE(off.step().frame.has_value());  // no sink of frames: none built
  EmbeddedEngine on(cfg);
  on.world().record_frames(true);
  for (std::uint32_t k = 0; k < 7; ++k) EXPECT_EQ(on.step().frame.has_value(), k % 3 == 0) << "step " << k;
}

TEST(RecordFrames, MapsAreTheAgentsMapsAsTheWorldSeesThem) {
  MissionConfig cfg = small_mission();
  EmbeddedEngine e(cfg);
  e.world().record_frames(true);
  StepRecord rec;
  for (int k = 0; k < 12; ++k) rec = e.step();
  ASSERT_TRUE(rec.frame.has_value());
  const RecordFrame& f = *rec.frame;
  EXPECT_EQ(f.step, 11u);
  EXPECT_DOUBLE_EQ(f.t, 11 * cfg.time.dt_s);
  ASSERT_EQ(f.uavs.size(), 2u);
  ASSERT_EQ(f.maps.size(), 2u);
  ASSERT_EQ(f.targets.size(), 1u);
  EXPECT_EQ(f.targets[0].cell, (Cell{6, 5}));
  EXPECT_EQ(f.links, rec.edges);
  for (int id = 1; id <= 2; ++id) {
    const Agent& a = e.agent(id);
    const RecordedMaps& m = f.maps[id - 1];
    EXPECT_EQ(m.id, id);
    ASSERT_EQ(m.probability.size(), 200u);
    ASSERT_EQ(m.revisit.size(), 200u);
    for (std::size_t c = 0; c < 200; ++c) {
      const float q = static_cast<float>(a.q()[c]);
      ASSERT_EQ(m.probability[c], static_cast<float>(probability_from_log_odds(q))) << c;
      ASSERT_EQ(m.uncertainty[c], static_cast<float>(uncertainty(q, cfg.maps.k_eta))) << c;
      ASSERT_EQ(m.pheromone[c], static_cast<float>(a.pheromone()[c])) << c;
      ASSERT_EQ(m.revisit[c], static_cast<float>(a.release()[c])) << c;
    }
    // The pose of the step (before its turn) is the trajectory row's.
    EXPECT_EQ(f.uavs[id - 1].pose, rec.trajectory[id - 1].pose);
  }
}

TEST(RecordFrames, TelemetryCarriesOnlyTheListedLayersOnRecordedSteps) {
  MissionConfig cfg = small_mission();
  cfg.recording.every_steps = 2;
  cfg.recording.maps = {MapLayer::Probability, MapLayer::Revisit};
  World w(cfg);
  Agent a(w.config(), 1), b(w.config(), 2);
  for (std::uint32_t k = 0; k < 3; ++k) {
    std::vector<Share> shares;
    for (const auto& r : w.sense()) shares.push_back((r.agent == 1 ? a : b).sense(r));
    std::vector<AgentOutput> outs;
    for (const auto& box : w.relay(shares)) outs.push_back((box.dst == 1 ? a : b).act(box));
    EXPECT_TRUE(outs[0].telemetry.pheromone.empty());
    EXPECT_EQ(outs[0].telemetry.revisit.size(), k % 2 == 0 ? 200u : 0u) << "step " << k;
    w.finish_step(outs);
  }
  cfg.recording.enabled = false;
  cfg.recording.maps = all_map_layers();
  World w2(cfg);
  Agent c(w2.config(), 1);
  const auto share = c.sense(w2.sense()[0]);
  (void)share;
  const auto out = c.act(Inbox{0, 1, {}, {}});
  EXPECT_TRUE(out.telemetry.pheromone.empty());
  EXPECT_TRUE(out.telemetry.revisit.empty());
}

TEST(RecordFrames, MalformedRecordingMapsAreRefused) {
  MissionConfig cfg = small_mission();
  const MissionShape shape = shape_of(cfg);
  AgentOutput o;
  o.command.agent = o.telemetry.agent = 1;
  o.telemetry.q.assign(200, 0.0f);
  EXPECT_EQ(check_message(o, shape), RejectReason::Ok);
  o.telemetry.pheromone.assign(199, 0.0f);
  EXPECT_EQ(check_message(o, shape), RejectReason::BadSize);
  o.telemetry.pheromone.assign(200, std::numeric_limits<float>::infinity());
  EXPECT_EQ(check_message(o, shape), RejectReason::NonFinite);
  o.telemetry.pheromone.clear();
  o.telemetry.revisit.assign(200, 2);
  EXPECT_EQ(check_message(o, shape), RejectReason::BadState);
}

TEST(RecordingConfig, KeysAreStrictAndValidated) {
  const auto err = [](const std::string& yaml) {
    try {
      load_mission_yaml(yaml);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_NE(err("recording: {every_steps: 0}").find("recording.every_steps = 0: must be in [1, 1000000]"), std::string::npos);
  EXPECT_NE(err("recording: {maps: [probability, probability]}").find("recording.maps[1] = 'probability': listed twice"),
            std::string::npos);
  EXPECT_NE(err("recording: {maps: [heat]}").find("'heat' is not one of probability | uncertainty | pheromone | revisit"),
            std::string::npos);
  const auto cfg = load_mission_yaml("recording: {enabled: false, every_steps: 5, maps: [revisit]}");
  EXPECT_FALSE(cfg.recording.enabled);
  EXPECT_EQ(cfg.recording.maps, std::vector<MapLayer>{MapLayer::Revisit});
  // config.yaml writes them back.
  EXPECT_NE(to_yaml(cfg).find("recording:\n  enabled: false\n  every_steps: 5\n  maps:\n    - revisit\n"), std::string::npos)
      << to_yaml(cfg);
  EXPECT_EQ(load_mission_yaml(to_yaml(cfg)).recording.every_steps, 5);
}

}  // namespace
}  // namespace swarm
