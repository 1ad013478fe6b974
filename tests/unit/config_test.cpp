// Unit tests of the mission configuration: defaults, strict YAML loading with exact
// error messages, overrides, and the to_yaml round trip.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <limits>
#include <string>

#include "swarm/config.hpp"

namespace swarm {
namespace {

// The whole what() of the ConfigError thrown by f, or "<no error>".
template <class F> std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

std::string load_error(const std::string& yaml) {
  return error_of([&] { load_mission_yaml(yaml); });
}

std::string override_error(const std::string& assignment) {
  MissionConfig cfg;
  return error_of([&] { apply_override(cfg, assignment); });
}

const std::string kSensorRule = "must satisfy 0 < p_false < 0.5 < p_detect < 1 (Theorem 1)";

// ------------------------------------------------------------------ defaults

TEST(ConfigDefaults, Validate) {
  const MissionConfig c;
  EXPECT_NO_THROW(c.validate());
}

TEST(ConfigDefaults, AreScenario1) {
  const MissionConfig c;
  EXPECT_EQ(c.grid.cells_x, 50);
  EXPECT_EQ(c.grid.cells_y, 50);
  EXPECT_DOUBLE_EQ(c.grid.cell_size_m, 40.0);
  EXPECT_DOUBLE_EQ(c.sensor.radius_m, 60.0);
  EXPECT_DOUBLE_EQ(c.sensor.p_detect, 0.9);
  EXPECT_DOUBLE_EQ(c.sensor.p_false, 0.3);
  EXPECT_DOUBLE_EQ(c.comm.range_m, 4000.0);
  EXPECT_DOUBLE_EQ(c.time.dt_s, 0.1);
  EXPECT_DOUBLE_EQ(c.uav.speed_mps * c.time.dt_s, c.grid.cell_size_m);  // one cell per step
  ASSERT_EQ(c.team.uavs.size(), 4u);  // Table 1 (A_3 at (30,1), the typo fixed)
  EXPECT_EQ(c.team.uavs[2].m, 30);
  EXPECT_EQ(c.team.uavs[2].heading_deg, 45);
  EXPECT_EQ(c.team.uavs[3].heading_deg, 135);
  ASSERT_EQ(c.targets.cells.size(), 3u);  // Table 2
  EXPECT_EQ(c.targets.cells[1].m, 10);
  EXPECT_EQ(c.targets.cells[1].n, 40);
  EXPECT_EQ(c.connectivity.mode, ConnectivityMode::Mst);
}

TEST(ConfigLoad, EmptyMappingEqualsDefaults) {
  const MissionConfig loaded = load_mission_yaml("{}");
  EXPECT_EQ(to_yaml(loaded), to_yaml(MissionConfig{}));
  EXPECT_EQ(loaded.seed, 1u);
  EXPECT_EQ(loaded.name, "scenario1");
}

TEST(ConfigLoad, KeysOverrideOnlyWhatTheyName) {
  const MissionConfig c = load_mission_yaml(
      "name: test\n"
      "seed: 42\n"
      "sensor: {radius_m: 100, p_detect: 0.8}\n"
      "connectivity: {mode: full}\n"
      "pheromone: {revisit: false, case2_scope: all}\n"
      "team: {size: 2, uavs: [{m: 5, n: 5, heading_deg: 90}, {m: 8, n: 5, heading_deg: -45}]}\n");
  EXPECT_EQ(c.name, "test");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_DOUBLE_EQ(c.sensor.radius_m, 100.0);
  EXPECT_DOUBLE_EQ(c.sensor.p_detect, 0.8);
  EXPECT_DOUBLE_EQ(c.sensor.p_false, 0.3);  // untouched default
  EXPECT_EQ(c.connectivity.mode, ConnectivityMode::Full);
  EXPECT_FALSE(c.pheromone.revisit);
  EXPECT_EQ(c.pheromone.case2_scope, Case2Scope::All);
  ASSERT_EQ(c.team.uavs.size(), 2u);
  EXPECT_EQ(c.team.uavs[1].m, 8);
  EXPECT_EQ(c.team.uavs[1].heading_deg, -45);
}

// -------------------------------------------------------- exact error messages

TEST(ConfigErrors, UnknownKey) {
  EXPECT_EQ(load_error("sensor: {radius: 60}"),
            "config:1:10: sensor.radius: unknown key; did you mean 'sensor.radius_m'? (see docs/CONFIG.md for the "
            "keys of 'sensor')");
  EXPECT_EQ(load_error("colour: red"),
            "config:1:1: colour: unknown key (see docs/CONFIG.md for the keys of 'top level')");
  EXPECT_EQ(load_error("team: {uavs: [{m: 1, n: 1, heading: 0}]}"),
            "config:1:28: team.uavs[0].heading: unknown key; did you mean 'team.uavs[0].heading_deg'? (see "
            "docs/CONFIG.md for the keys of 'team.uavs[0]')");
}

// The closest known key by edit distance, and the file's line and column of the key.
TEST(ConfigErrors, UnknownKeySuggestionAndLine) {
  const std::string yaml = "name: x\nplanner:\n  horizon: 3\n  lamda_b: 0.2\n";
  EXPECT_EQ(error_of([&] { load_mission_yaml(yaml, "mission.yaml"); }),
            "mission.yaml:4:3: planner.lamda_b: unknown key; did you mean 'planner.lambda_b'? (see docs/CONFIG.md "
            "for the keys of 'planner')");
  EXPECT_EQ(load_error("grid: {cellsize: 3}"),
            "config:1:8: grid.cellsize: unknown key; did you mean 'grid.cell_size_m'? (see docs/CONFIG.md for "
            "the keys of 'grid')");
  EXPECT_EQ(load_error("seeed: 3"),
            "config:1:1: seeed: unknown key; did you mean 'seed'? (see docs/CONFIG.md for the keys of 'top level')");
  EXPECT_EQ(load_error("sensor:\n  p_detcet: 0.8"),
            "config:2:3: sensor.p_detcet: unknown key; did you mean 'sensor.p_detect'? (see docs/CONFIG.md for the "
            "keys of 'sensor')");
  // Nothing close: no suggestion.
  EXPECT_EQ(load_error("grid:\n  xyzzy: 1"),
            "config:2:3: grid.xyzzy: unknown key (see docs/CONFIG.md for the keys of 'grid')");
}

TEST(ConfigErrors, UnknownOverrideKeySuggestsWithoutLine) {
  EXPECT_EQ(override_error("planner.horizont=3"),
            "override: planner.horizont: unknown key; did you mean 'planner.horizon'? (see docs/CONFIG.md for the "
            "keys of 'planner')");
  EXPECT_EQ(override_error("sensr.p_detect=0.8"),
            "override: sensr: unknown key; did you mean 'sensor'? (see docs/CONFIG.md for the keys of 'top level')");
}

TEST(ConfigErrors, WrongType) {
  EXPECT_EQ(load_error("sensor: {p_detect: abc}"), "config: sensor.p_detect: expected a finite number, got 'abc'");
  EXPECT_EQ(load_error("sensor: {p_detect: [0.9]}"), "config: sensor.p_detect: expected a number, got a list");
  EXPECT_EQ(load_error("sensor: {radius_m: .inf}"), "config: sensor.radius_m: expected a finite number, got '.inf'");
  EXPECT_EQ(load_error("pheromone: {revisit: yes}"), "config: pheromone.revisit: expected true or false, got 'yes'");
  EXPECT_EQ(load_error("connectivity: {mode: star}"), "config: connectivity.mode: 'star' is not one of mst | full | none");
  EXPECT_EQ(load_error("maps: {fusion: {a: 1}}"),
            "config: maps.fusion: expected one of consensus | evidence | none, got a mapping");
  EXPECT_EQ(load_error("seed: -1"), "config: seed: expected a non-negative integer, got '-1'");
  EXPECT_EQ(load_error("name: [a]"), "config: name: expected a string, got a list");
}

TEST(ConfigErrors, IntegerGivenAFraction) {
  EXPECT_EQ(load_error("grid: {cells_x: 1.5}"), "config: grid.cells_x: expected an integer, got '1.5'");
  EXPECT_EQ(load_error("planner: {horizon: 3abc}"), "config: planner.horizon: expected an integer, got '3abc'");
}

TEST(ConfigErrors, PFalseAtOrAboveHalf) {
  EXPECT_EQ(load_error("sensor: {p_false: 0.5}"), "config: sensor.p_false = 0.5: " + kSensorRule);
  EXPECT_EQ(load_error("sensor: {p_false: 0}"), "config: sensor.p_false = 0: " + kSensorRule);
}

TEST(ConfigErrors, PDetectNotAbovePFalse) {
  // p_detect = p_false = 0.3: p_false passes its range, p_detect fails "0.5 < p_detect".
  EXPECT_EQ(load_error("sensor: {p_detect: 0.3}"), "config: sensor.p_detect = 0.3: " + kSensorRule);
  EXPECT_EQ(load_error("sensor: {p_detect: 0.45, p_false: 0.4}"), "config: sensor.p_detect = 0.45: " + kSensorRule);
  EXPECT_EQ(load_error("sensor: {p_detect: 1}"), "config: sensor.p_detect = 1: " + kSensorRule);
}

TEST(ConfigErrors, HeadingNotAMultipleOf45) {
  EXPECT_EQ(load_error("team: {size: 1, uavs: [{m: 10, n: 1, heading_deg: 30}]}"),
            "config: team.uavs[0].heading_deg = 30: must be a multiple of 45 (8 headings)");
}

TEST(ConfigErrors, TablePlacementCountMismatch) {
  // Four default rows for a team of 3.
  EXPECT_EQ(load_error("team: {size: 3}"), "config: team.uavs = 4: placement 'table' needs exactly team.size = 3 entries");
  EXPECT_EQ(load_error("targets: {count: 1}"),
            "config: targets.cells = 3: placement 'table' needs exactly targets.count = 1 entries");
  // Random placement ignores the table.
  EXPECT_EQ(load_error("team: {size: 3, placement: random}"), "<no error>");
}

TEST(ConfigErrors, DuplicateCells) {
  EXPECT_EQ(load_error("targets: {count: 2, cells: [{m: 5, n: 5}, {m: 5, n: 5}]}"),
            "config: targets.cells[1].m = 5: at most one target per cell (Sec. 2.1)");
  EXPECT_EQ(load_error("team: {size: 2, uavs: [{m: 7, n: 3, heading_deg: 0}, {m: 7, n: 3, heading_deg: 90}]}"),
            "config: team.uavs[1].m = 7: two UAVs may not start in the same cell");
}

TEST(ConfigErrors, OtherRanges) {
  EXPECT_EQ(load_error("grid: {cells_x: 1}"), "config: grid.cells_x = 1: must be in [2, 2000]");
  EXPECT_EQ(load_error("targets: {cells: [{m: 51, n: 1}, {m: 1, n: 1}, {m: 2, n: 2}]}"),
            "config: targets.cells[0].m = 51: must be in [1, grid.cells_x]");
  EXPECT_EQ(load_error("maps: {q_max: 2}"),
            "config: maps.q_max = 2: must exceed |ln(1/p - 1)| of p_max and p_min, or no cell can ever be confirmed");
  EXPECT_EQ(load_error("time: {dt_s: 0.01}"),
            "config: uav.speed_mps = 400: speed_mps * dt_s / cell_size_m * cos(45 deg) must round to >= 1 cell "
            "(kinematics (1))");
}

TEST(ConfigErrors, NotAMapping) {
  EXPECT_EQ(load_error("[1, 2]"), "config: : expected a mapping, got a list");
  EXPECT_EQ(load_error("42"), "config: : expected a mapping, got '42'");
  EXPECT_EQ(load_error("grid: 5"), "config: grid: expected a mapping, got '5'");
  EXPECT_EQ(load_error("team: {uavs: [5]}"), "config: team.uavs[0]: expected a mapping, got '5'");
  EXPECT_EQ(load_error("team: {uavs: {m: 1}}"), "config: team.uavs: expected a list, got a mapping");
}

TEST(ConfigErrors, InvalidYaml) {
  // After "not valid YAML: " comes yaml-cpp's own text (yaml-cpp 0.7, Debian bookworm).
  EXPECT_EQ(load_error("grid: {cells_x: 5"),
            "config: not valid YAML: yaml-cpp: error at line 1, column 1: end of map flow not found");
  EXPECT_EQ(load_error(""), "config: empty file; expected a mapping of mission keys");
}

TEST(ConfigErrors, OriginPrefixesMessages) {
  EXPECT_EQ(error_of([] { load_mission_yaml("sensor: {p_detect: abc}", "mission.yaml"); }),
            "mission.yaml: sensor.p_detect: expected a finite number, got 'abc'");
  EXPECT_EQ(error_of([] { load_mission_file("/nonexistent/dir/mission.yaml"); }),
            "/nonexistent/dir/mission.yaml: cannot open the file");
}

// 4294967297 = 2^32 + 1 must not wrap to int 1 (a valid max_steps).
TEST(ConfigErrors, IntegerOutOfRangeIsAnErrorNotATruncation) {
  EXPECT_EQ(load_error("time: {max_steps: 4294967297}"),
            "config: time.max_steps: '4294967297' is out of range [-2147483648, 2147483647]");
  EXPECT_NE(load_error("grid: {cells_x: 4294967346}"), "<no error>");  // 2^32 + 50 must not become 50
}

// seed is a std::uint64_t: every value to_yaml writes must load back.
TEST(ConfigLoad, FullRangeSeedRoundTrips) {
  MissionConfig cfg;
  cfg.seed = std::numeric_limits<std::uint64_t>::max();
  const std::string text = to_yaml(cfg);  // writes seed: 18446744073709551615
  MissionConfig back;
  EXPECT_EQ(error_of([&] { back = load_mission_yaml(text); }), "<no error>");
  EXPECT_EQ(back.seed, cfg.seed);
}

// ------------------------------------------------------- hostile input (issue 13)

// A key must be a plain name: a list or mapping as a key is an error naming where, in a
// file and in an override's value (it used to escape as a yaml-cpp exception).
TEST(ConfigHostile, NonScalarKeysNameTheLocation) {
  EXPECT_EQ(load_error("[1, 2]: 3"), "config:1:1: top level: a key must be a plain name, got a list as a key");
  EXPECT_EQ(load_error("grid:\n  {a: 1}: 3"), "config:2:3: grid: a key must be a plain name, got a mapping as a key");
  EXPECT_EQ(override_error("grid={[1, 2]: 3}"),
            "override 'grid={[1, 2]: 3}': override: grid: a key must be a plain name, got a list as a key");
  EXPECT_EQ(override_error("team={uavs: [{[1]: 2}]}"),
            "override 'team={uavs: [{[1]: 2}]}': override: team.uavs[0]: a key must be a plain name, got a list as a "
            "key");
}

// The second of two equal keys is an error naming both lines (it used to be ignored:
// the first value won).
TEST(ConfigHostile, DuplicateKeysNameBothLines) {
  EXPECT_EQ(load_error("sensor:\n  p_detect: 0.9\n  p_detect: 7\n"),
            "config:3:3: sensor.p_detect: duplicate key (first at line 2, again at line 3); give each key once");
  EXPECT_EQ(load_error("name: a\nseed: 2\nname: b\n"),
            "config:3:1: name: duplicate key (first at line 1, again at line 3); give each key once");
  EXPECT_EQ(override_error("grid={cells_x: 5, cells_x: 6}"),
            "override 'grid={cells_x: 5, cells_x: 6}': override: grid.cells_x: duplicate key; give each key once");
}

TEST(ConfigHostile, ExtraDocumentsAndTagsAreErrors) {
  const std::string one_document =
      ": text after the first YAML document; a scenario is one document (remove the '---' or '...' separators, or "
      "a stray ',', ']' or '}')";
  EXPECT_EQ(load_error("name: a\n---\nname: b\n"), "config:2:1" + one_document);
  EXPECT_EQ(load_error("name: a\n...\n---\nseed: 3\n"), "config:3:1" + one_document);
  // yaml-cpp's LoadAll never returns on these (fuzz_config finding): an error, at once.
  EXPECT_NE(load_error(","), "<no error>");
  EXPECT_NE(load_error("name: a\n,\n"), "<no error>");
  EXPECT_EQ(load_error("seed: !!str 5"),
            "config:1:7: seed: YAML tags are not accepted (got 'tag:yaml.org,2002:str'); write the plain value");
  EXPECT_EQ(load_error("grid: !custom {cells_x: 5}"),
            "config:1:7: grid: YAML tags are not accepted (got '!custom'); write the plain value");
  EXPECT_NE(load_error("--- !x\nname: a\n").find("YAML tags are not accepted"), std::string::npos);
  EXPECT_NE(override_error("seed=!!int 5").find("YAML tags are not accepted"), std::string::npos);
  EXPECT_NE(override_error("seed=5\n---\n6").find("text after the first YAML document; a value is one document"),
            std::string::npos);
  // Quoted scalars ("!" tag) and plain ones ("?") stay fine.
  EXPECT_EQ(load_error("name: \"quoted\"\nseed: 5\n"), "<no error>");
}

// Depth and alias fan-out are bounded before any key is read ("billion laughs").
TEST(ConfigHostile, DepthAndNodeCountAreBounded) {
  EXPECT_EQ(load_error("name: " + std::string(17, '[') + std::string(17, ']')),
            "config:1:23: name[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]: nested deeper than 16 levels: not a "
            "scenario");
  std::string laughs = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'g'; ++c)
    laughs += std::string(1, c) + ": &" + c + " [*" + char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) +
              ", *" + char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) + ", *" +
              char(c - 1) + ", *" + char(c - 1) + ", *" + char(c - 1) + "]\n";
  EXPECT_EQ(load_error(laughs), "config: more than 100000 YAML nodes (aliases counted each time used): not a scenario");
}

// Text must be UTF-8 without control characters (a non-UTF-8 name made summary.json
// invalid JSON); the name also names the run folder.
TEST(ConfigHostile, StringsAreCleanUtf8AndNamesAreFolderSafe) {
  EXPECT_EQ(load_error("name: \"a\\x07\""),  // YAML's own escape for BEL
            "config: name: 'a\\x07' is not valid UTF-8 text without control characters");
  EXPECT_EQ(load_error("name: \"a\\xff\""), "<no error>");  // YAML's \xff is U+00FF: valid UTF-8
  EXPECT_EQ(load_error(std::string("name: a\xff")),
            "config: name: 'a\\xff' is not valid UTF-8 text without control characters");
  const auto npos = std::string::npos;
  EXPECT_NE(load_error(std::string("name: \"a\\x1b[2J\"")).find("is not valid UTF-8 text without control"), npos);
  EXPECT_NE(load_error(std::string("name: \xc0\xaf")).find("'\\xc0\\xaf' is not valid UTF-8"), npos);  // overlong '/'
  EXPECT_NE(load_error(std::string("name: \xed\xa0\x80")).find("is not valid UTF-8"), npos);            // surrogate
  EXPECT_NE(load_error(std::string("name: \"\\u0085\"")).find("is not valid UTF-8"), npos);           // C1 NEL
  EXPECT_EQ(load_error("name: \"\xc3\xa9t\xc3\xa9 \xe2\x9c\x93\""), "<no error>");          // "été ✓"
  const std::string rule =
      "': must be 1..64 bytes of UTF-8 text without control characters, '/' or '\\', not starting with '.' (it "
      "names the run folder)";
  EXPECT_EQ(load_error("name: ../etc"), "config: name = '../etc" + rule);
  EXPECT_EQ(load_error("name: a/b"), "config: name = 'a/b" + rule);
  EXPECT_EQ(load_error("name: \"\""), "config: name = '" + rule);
  EXPECT_EQ(load_error("name: " + std::string(65, 'x')), "config: name = '" + std::string(60, 'x') + "...(65 bytes)" + rule);
}

// Every duration and size has a range: tiny, huge and degenerate values that used to
// pass (and then broke the run) are refused naming field, value and rule.
TEST(ConfigHostile, AbsurdNumbersAreOutOfRange) {
  EXPECT_EQ(override_error("runtime.step_timeout_s=1e-300"),
            "override 'runtime.step_timeout_s=1e-300': runtime.step_timeout_s = 1e-300: must be in [0.05, 3600] (below "
            "50 ms no DDS round trip and plan fits: every agent would be declared LOST)");
  EXPECT_EQ(override_error("runtime.step_timeout_s=0.05"), "<no error>");
  EXPECT_NE(override_error("runtime.step_timeout_s=1e300").find("must be in [0.05, 3600]"), std::string::npos);
  EXPECT_NE(override_error("runtime.lost_after=2000000").find("must be in [1, 1000000]"), std::string::npos);
  EXPECT_NE(override_error("time.dt_s=1e-300").find("time.dt_s = 1e-300: must be in [0.0001, 3600]"), std::string::npos);
  EXPECT_NE(override_error("grid.cell_size_m=1e-300").find("grid.cell_size_m = 1e-300: must be in [0.01, 100000]"),
            std::string::npos);
  EXPECT_NE(override_error("uav.speed_mps=1e300").find("uav.speed_mps = 1e+300: must be in (0, 100000]"),
            std::string::npos);
  EXPECT_NE(override_error("uav.speed_mps=90000").find("must not exceed the longer side of the grid"), std::string::npos);
  EXPECT_NE(override_error("sensor.radius_m=1e9").find("sensor.radius_m = 1000000000: must not exceed cell_size_m"),
            std::string::npos);
  EXPECT_NE(override_error("maps.q_max=1e300").find("maps.q_max = 1e+300: must be in (0, 50]"), std::string::npos);
  EXPECT_NE(override_error("maps.k_eta=1e300").find("must be in (0, 100]"), std::string::npos);
  EXPECT_NE(override_error("pheromone.t0_s=1e300").find("must be in (0, 1e9]"), std::string::npos);
  EXPECT_NE(override_error("pheromone.d_s=1e300").find("must be in [0, 1000000]"), std::string::npos);
  EXPECT_NE(override_error("comm.range_m=1e300").find("must be in (0, 1e9]"), std::string::npos);
  for (const char* k : {"planner.lambda_a", "planner.lambda_b", "planner.lambda_c", "planner.lambda_d",
                        "planner.rival_gain"})
    EXPECT_NE(override_error(std::string(k) + "=1e300").find("must be in [0, 1000000]"), std::string::npos) << k;
  EXPECT_NE(override_error("planner.collision_penalty=1e300").find("must be in [0, 1000000000]"), std::string::npos);
  EXPECT_NE(override_error("planner.rival_range_m=1e300").find("must be in [0, 1000000000]"), std::string::npos);
  for (const char* v : {"nan", ".nan", "inf", ".inf", "-.inf", "1e999"})
    EXPECT_NE(override_error(std::string("sensor.radius_m=") + v).find("expected a finite number"), std::string::npos) << v;
}

// A --set key is short and shallow: 20,000 dotted levels are refused at once (building
// them used to take super-linear time).
TEST(ConfigHostile, OverrideKeysAreBounded) {
  std::string deep = "a";
  for (int i = 0; i < 20000; ++i) deep += ".a";
  EXPECT_EQ(override_error(deep + "=1").substr(0, 10), "override '");
  EXPECT_NE(override_error(deep + "=1").find("the key is 40001 bytes; keys are at most 256"), std::string::npos);
  EXPECT_NE(override_error("a.b.c.d.e.f.g.h.i=1").find("the key has more than 8 levels"), std::string::npos);
  EXPECT_NE(override_error("sensor..p_detect=1").find("empty level in the key"), std::string::npos);
  EXPECT_NE(override_error(".seed=1").find("empty level in the key"), std::string::npos);
  EXPECT_NE(override_error("seed.=1").find("empty level in the key"), std::string::npos);
}

// Size limits: text over 1 MiB is refused before parsing; a file before reading it, a
// device or pipe after reading at most the limit; a folder by name.
TEST(ConfigHostile, SizeLimitAndNonRegularFiles) {
  const std::string big = "name: x\n" + std::string(kMaxConfigBytes, '#');
  EXPECT_EQ(load_error(big), "config: a scenario is 1048584 bytes, more than the limit of 1048576 (1 MiB, docs/CONFIG.md)");
  const auto dir = std::filesystem::temp_directory_path() / ("swarm_cfg_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = (dir / "big.yaml").string();
  {
    std::ofstream(file) << big;
  }
  EXPECT_EQ(error_of([&] { load_mission_file(file); }),
            file + ": the file is 1048584 bytes, more than the limit of 1048576 bytes (1 MiB, docs/CONFIG.md)");
  EXPECT_EQ(error_of([&] { load_mission_file(dir.string()); }), dir.string() + ": is a folder, not a scenario file");
  std::filesystem::remove_all(dir);
  if (std::filesystem::exists("/dev/zero"))
    EXPECT_EQ(error_of([] { load_mission_file("/dev/zero"); }),
              "/dev/zero: more than 1048576 bytes (1 MiB, docs/CONFIG.md) (not a regular file): not a scenario");
  EXPECT_NE(override_error("name=" + std::string(kMaxConfigBytes + 1, 'x')).find("a value is 1048577 bytes"),
            std::string::npos);
}

// -------------------------------------------------------------- apply_override

// team.size=5 alone breaks the 4-entry table; with placement=random in the same set it
// is valid: overrides are validated together, and a rejected set changes nothing.
TEST(ConfigOverride, SetIsValidatedTogetherAndAtomically) {
  MissionConfig cfg;
  EXPECT_EQ(error_of([&] { apply_overrides(cfg, {"team.size=5"}); }),
            "override 'team.size=5': team.uavs = 4: placement 'table' needs exactly team.size = 5 entries");
  EXPECT_EQ(cfg.team.size, 4);
  apply_overrides(cfg, {"team.size=5", "team.placement=random"});
  EXPECT_EQ(cfg.team.size, 5);
  EXPECT_EQ(cfg.team.placement, Placement::Random);
  EXPECT_EQ(error_of([&] { apply_overrides(cfg, {"sensor.p_detect=0.8", "sensor.p_false=0.9"}); }),
            "overrides 'sensor.p_detect=0.8', 'sensor.p_false=0.9': sensor.p_false = 0.9: must satisfy "
            "0 < p_false < 0.5 < p_detect < 1 (Theorem 1)");
  EXPECT_DOUBLE_EQ(cfg.sensor.p_detect, 0.9);  // unchanged
}

TEST(ConfigOverride, HappyPath) {
  MissionConfig cfg;
  apply_override(cfg, "sensor.p_detect=0.7");
  EXPECT_DOUBLE_EQ(cfg.sensor.p_detect, 0.7);
  apply_override(cfg, "connectivity.mode=full");
  EXPECT_EQ(cfg.connectivity.mode, ConnectivityMode::Full);
  apply_override(cfg, "planner.horizon=4");
  EXPECT_EQ(cfg.planner.horizon, 4);
  apply_override(cfg, "planner.fov_once=true");
  EXPECT_TRUE(cfg.planner.fov_once);
  apply_override(cfg, "name=my run");
  EXPECT_EQ(cfg.name, "my run");
  apply_override(cfg, "seed=99");
  EXPECT_EQ(cfg.seed, 99u);
  apply_override(cfg, "team.placement=random");
  apply_override(cfg, "team.size=6");  // allowed: the table is not used by random placement
  EXPECT_EQ(cfg.team.size, 6);
  apply_override(cfg, "targets.cells=[{m: 1, n: 2}, {m: 3, n: 4}, {m: 5, n: 6}]");
  ASSERT_EQ(cfg.targets.cells.size(), 3u);
  EXPECT_EQ(cfg.targets.cells[2].n, 6);
  // Untouched fields keep their values.
  EXPECT_DOUBLE_EQ(cfg.sensor.p_false, 0.3);
}

TEST(ConfigOverride, Errors) {
  EXPECT_EQ(override_error("sensor.p_detect"), "override 'sensor.p_detect': expected KEY=VALUE, e.g. sensor.p_detect=0.7");
  EXPECT_EQ(override_error("=0.7"), "override '=0.7': expected KEY=VALUE, e.g. sensor.p_detect=0.7");
  EXPECT_EQ(override_error("sensor.radius=60"),
            "override: sensor.radius: unknown key; did you mean 'sensor.radius_m'? (see docs/CONFIG.md for the keys "
            "of 'sensor')");
  EXPECT_EQ(override_error("sensor.p_false=0.6"), "override 'sensor.p_false=0.6': sensor.p_false = 0.6: " + kSensorRule);
  EXPECT_EQ(override_error("planner.horizon=1.5"), "override: planner.horizon: expected an integer, got '1.5'");
  EXPECT_EQ(override_error("connectivity.mode=star"),
            "override: connectivity.mode: 'star' is not one of mst | full | none");
  EXPECT_EQ(override_error("sensor.p_detect="), "override: sensor.p_detect: expected a number, got nothing");
  EXPECT_EQ(override_error("sensor=5"), "override: sensor: expected a mapping, got '5'");
  EXPECT_EQ(override_error("team.size=3"),
            "override 'team.size=3': team.uavs = 4: placement 'table' needs exactly team.size = 3 entries");
  EXPECT_EQ(override_error("sensor.p_detect=["),
            "override 'sensor.p_detect=[': value: not valid YAML: yaml-cpp: error at line 1, column 1: end of "
            "sequence flow not found");
}

// ------------------------------------------------------------------ to_yaml

TEST(ConfigToYaml, RoundTripOfDefaults) {
  const std::string text = to_yaml(MissionConfig{});
  EXPECT_EQ(to_yaml(load_mission_yaml(text)), text);
  EXPECT_NE(text.find("cells_x: 50"), std::string::npos);
  EXPECT_NE(text.find("mode: mst"), std::string::npos);
}

TEST(ConfigToYaml, RoundTripOfAChangedConfig) {
  MissionConfig cfg;
  cfg.name = "round trip";
  cfg.seed = 123456789012345ull;
  cfg.grid = {30, 20, 25.0};
  cfg.time = {0.05, 777};
  cfg.uav.speed_mps = 500.0;  // 25 m per step = one cell
  cfg.sensor = {100.0, 0.85, 0.15};
  cfg.comm = {1234.5, 0.1, 2};
  cfg.maps.fusion = FusionMode::None;
  cfg.maps.k_eta = 1.0 / 3.0;  // needs all 17 digits to round-trip
  cfg.pheromone.revisit = false;
  cfg.pheromone.case2_scope = Case2Scope::All;
  cfg.planner.horizon = 4;
  cfg.planner.fov_once = true;
  cfg.connectivity.mode = ConnectivityMode::None;
  cfg.runtime.realtime = true;
  cfg.team.size = 3;
  cfg.team.placement = Placement::Random;
  cfg.team.uavs = {{1, 2, 0}, {3, 4, 90}};
  cfg.targets = {2, Placement::Table, {{7, 8}, {9, 10}}};
  ASSERT_NO_THROW(cfg.validate());
  const std::string text = to_yaml(cfg);
  const MissionConfig back = load_mission_yaml(text);
  EXPECT_EQ(to_yaml(back), text);
  EXPECT_EQ(back.name, "round trip");
  EXPECT_EQ(back.seed, 123456789012345ull);
  EXPECT_EQ(back.maps.k_eta, 1.0 / 3.0);  // bit-exact
  EXPECT_EQ(back.time.dt_s, 0.05);
  EXPECT_EQ(back.connectivity.mode, ConnectivityMode::None);
  EXPECT_EQ(back.team.placement, Placement::Random);
  ASSERT_EQ(back.team.uavs.size(), 2u);
  EXPECT_EQ(back.team.uavs[1].heading_deg, 90);
  ASSERT_EQ(back.targets.cells.size(), 2u);
  EXPECT_EQ(back.targets.cells[1].m, 9);
}

TEST(ConfigToYaml, ShortestExactNumbers) {
  EXPECT_EQ(format_shortest(0.1), "0.1");
  EXPECT_EQ(format_shortest(1e-9), "1e-09");
  EXPECT_EQ(format_shortest(1000), "1000");
  EXPECT_EQ(format_shortest(0.3), "0.3");
  EXPECT_EQ(format_shortest(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(std::stod(format_shortest(1.0 / 3.0)), 1.0 / 3.0);
  const std::string text = to_yaml(MissionConfig{});
  EXPECT_NE(text.find("dt_s: 0.1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cell_size_m: 40\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("0000000"), std::string::npos) << text;
  MissionConfig cfg;
  cfg.comm.loss_prob = 1e-9;
  cfg.comm.range_m = 1000;
  const std::string changed = to_yaml(cfg);
  EXPECT_NE(changed.find("loss_prob: 1e-09\n"), std::string::npos) << changed;
  EXPECT_NE(changed.find("range_m: 1000\n"), std::string::npos) << changed;
  EXPECT_EQ(load_mission_yaml(changed).comm.loss_prob, 1e-9);
}

// Every shipped scenario: the text of config.yaml and of the mission announcement reads
// back to a config with the same text (the agents rebuild the world's config from it).
TEST(ConfigToYaml, RoundTripOfEveryScenario) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SWARM_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    const MissionConfig cfg = load_mission_file(entry.path().string());
    const std::string text = to_yaml(cfg);
    EXPECT_EQ(to_yaml(load_mission_yaml(text)), text) << entry.path();
    EXPECT_EQ(text.find("0000000"), std::string::npos) << entry.path() << ":\n" << text;
  }
  EXPECT_GE(n, 5);
}

TEST(ConfigNames, EnumStrings) {
  EXPECT_STREQ(to_string(FusionMode::Consensus), "consensus");
  EXPECT_STREQ(to_string(FusionMode::None), "none");
  EXPECT_STREQ(to_string(Case2Scope::Uncertain), "uncertain");
  EXPECT_STREQ(to_string(Case2Scope::All), "all");
  EXPECT_STREQ(to_string(ConnectivityMode::Mst), "mst");
  EXPECT_STREQ(to_string(ConnectivityMode::Full), "full");
  EXPECT_STREQ(to_string(ConnectivityMode::None), "none");
  EXPECT_STREQ(to_string(Placement::Table), "table");
  EXPECT_STREQ(to_string(Placement::Random), "random");
}

// The grid bounds every map sample (MessageBounds): its cell count is a validated limit.
TEST(ConfigErrors, GridCellCountIsBounded) {
  EXPECT_EQ(load_error("grid: {cells_x: 2000, cells_y: 1000}\nteam: {placement: random}"),
            "config: grid.cells_x * grid.cells_y = 2000000: must be at most 1048576 cells (a map of 4 MiB: the bound of "
            "every map sample)");
  EXPECT_EQ(load_error("grid: {cells_x: 1024, cells_y: 1024}\nteam: {placement: random}"), "<no error>");
}

}  // namespace
}  // namespace swarm


// ------------------------------------------------------------------ comm.link, comm.radio, comm.events

namespace swarm {
namespace {

TEST(ConfigRadio, PresetSetsEveryLinkKeyAndLaterKeysOverride) {
  const MissionConfig a = load_mission_yaml("comm: {radio: lora_sf7}");
  EXPECT_EQ(a.comm.link.model, LinkModel::LogDistance);
  EXPECT_EQ(a.comm.link.bitrate_bps, 5470);
  EXPECT_EQ(a.comm.link.processing_gain_db, 21);
  const MissionConfig b = load_mission_yaml("comm: {radio: lora_sf7, link: {bitrate_bps: 1000}}");
  EXPECT_EQ(b.comm.link.bitrate_bps, 1000);
  EXPECT_EQ(b.comm.link.processing_gain_db, 21);
  // --set: the preset replaces comm.link of the file; a later --set overrides one key.
  MissionConfig c = load_mission_yaml("comm: {link: {mtu_bytes: 100}}");
  apply_overrides(c, {"comm.radio=esp_now", "comm.link.queue_limit_shares=2"});
  EXPECT_EQ(c.comm.link.mtu_bytes, 250);
  EXPECT_EQ(c.comm.link.header_bytes, 43);
  EXPECT_EQ(c.comm.link.queue_limit_shares, 2);
  // config.yaml reads back as the same mission.
  EXPECT_EQ(to_yaml(load_mission_yaml(to_yaml(c))), to_yaml(c));
  EXPECT_EQ(override_error("comm.radio=wifi"),
            "override: comm.radio: 'wifi' is not one of none | sik_telemetry | esp_now | "
            "lora_sf7 | wifi_80211a");
}

TEST(ConfigRadio, EventsRoundTripAndAreValidated) {
  const std::string yaml =
      "comm:\n  events:\n"
      "    - {type: partition, start_s: 10, end_s: 30, groups: [[1, 2], [3]]}\n"
      "    - {type: cut, start_s: 1, end_s: 2, links: [[1, 4]], both_directions: false}\n"
      "    - {type: jam, start_s: 0, end_s: 400, shape: rect, x_min_m: -500, y_min_m: -500, x_max_m: 500, "
      "y_max_m: 500, loss_prob: 0.5}\n";
  const MissionConfig cfg = load_mission_yaml(yaml);
  ASSERT_EQ(cfg.comm.events.size(), 3u);
  EXPECT_EQ(cfg.comm.events[0].groups, (std::vector<std::vector<int>>{{1, 2}, {3}}));
  EXPECT_EQ(cfg.comm.events[1].links, (std::vector<std::vector<int>>{{1, 4}}));
  EXPECT_EQ(cfg.comm.events[2].shape, JamShape::Rect);
  EXPECT_EQ(to_yaml(load_mission_yaml(to_yaml(cfg))), to_yaml(cfg));

  EXPECT_EQ(load_error("comm: {events: [{type: partition, start_s: 10, end_s: 500, groups: [[1]]}]}"),
            "config: comm.events[0].end_s = 500: must be in (start_s, time.max_steps * time.dt_s] (inside the mission)");
  EXPECT_EQ(load_error("comm: {events: [{type: partition, start_s: 10, end_s: 5, groups: [[1]]}]}"),
            "config: comm.events[0].end_s = 5: must be in (start_s, time.max_steps * time.dt_s] (inside the mission)");
  EXPECT_EQ(load_error("comm: {events: [{type: partition, start_s: 1, end_s: 5, groups: [[1, 9]]}]}"),
            "config: comm.events[0].groups[0][1] = 9: must name a UAV: in [1, team.size]");
  EXPECT_EQ(load_error("comm: {events: [{type: partition, start_s: 1, end_s: 5, groups: [[1], [1]]}]}"),
            "config: comm.events[0].groups[1][0] = 1: a UAV belongs to one group at most");
  EXPECT_EQ(load_error("comm: {events: [{type: cut, start_s: 1, end_s: 5, links: [[1, 2, 3]]}]}"),
            "config: comm.events[0].links[0] = 3: a link is two UAV ids [src, dst]");
  EXPECT_EQ(load_error("comm: {events: [{type: cut, start_s: 1, end_s: 5, groups: [[1]], links: [[1, 2]]}]}"),
            "config: comm.events[0].groups = 1: only a partition has groups");
  EXPECT_EQ(load_error("comm: {events: [{type: jam, start_s: 1, end_s: 5, radius_m: 0}]}"),
            "config: comm.events[0].radius_m = 0: must be in (0, 1e9] (a jam disk)");
  EXPECT_EQ(load_error("comm: {events: [{type: partition, start_s: 1, end_s: 5, groups: [[1]], radius_m: 9}]}"),
            "config: comm.events[0].type = 'partition': shape, x_m, y_m, radius_m, x/y_min/max_m and loss_prob "
            "belong to a jam event only");
  EXPECT_EQ(load_error("comm: {events: [{type: jam, start_s: 1, end_s: 5, radius_m: 9, loss_prob: 2}]}"),
            "config: comm.events[0].loss_prob = 2: must be in [0, 1] (a probability)");
  EXPECT_EQ(load_error("comm: {events: [{type: jamming}]}"),
            "config: comm.events[0].type: 'jamming' is not one of partition | cut | jam");
}

TEST(ConfigRadio, LinkKeysAreValidated) {
  EXPECT_EQ(load_error("comm: {link: {ge_p: 1.5}}"), "config: comm.link.ge_p = 1.5: must be in [0, 1] (a probability)");
  EXPECT_EQ(load_error("comm: {link: {ge_r: 0}}"),
            "config: comm.link.ge_r = 0: must be in (0, 1] (a probability; 0 would keep a link bad for ever)");
  EXPECT_EQ(load_error("comm: {link: {mtu_bytes: 0}}"), "config: comm.link.mtu_bytes = 0: must be in [1, 65536]");
  EXPECT_EQ(load_error("comm: {link: {bitrate_bps: 0.5}}"),
            "config: comm.link.bitrate_bps = 0.5: must be 0 (no cap) or in [1, 1e12]");
  EXPECT_EQ(load_error("comm: {link: {model: rayleigh}}"),
            "config: comm.link.model: 'rayleigh' is not one of disk | log_distance");
  EXPECT_EQ(load_error("comm: {link: {pairs: [{src: 1, dst: 1}]}}"),
            "config: comm.link.pairs[0].dst = 1: must differ from src (a directed link between two UAVs)");
  EXPECT_EQ(load_error("comm: {link: {pairs: [{src: 1, dst: 5}]}}"),
            "config: comm.link.pairs[0].dst = 5: must name a UAV: in [1, team.size]");
  EXPECT_EQ(load_error("comm: {link: {pairs: [{src: 1, dst: 2}, {src: 1, dst: 2}]}}"),
            "config: comm.link.pairs[1].dst = 2: one override per directed link (src, dst)");
  EXPECT_EQ(load_error("comm: {link: {exponet: 3}}"),
            "config:1:15: comm.link.exponet: unknown key; did you mean 'comm.link.exponent'? (see docs/CONFIG.md for "
            "the keys of 'comm.link')");
}

}  // namespace
}  // namespace swarm
