#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "engine/scene/assets.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(Assets, EveryShippedObjectAndSceneIsValid) {
  const auto objects = test::asset_names("objects");
  const auto scenes = test::asset_names("scenes");
  ASSERT_GE(objects.size(), 8u);
  for (const char* want : {"irregular", "irregular-corner", "L-shape", "wire-cutter", "scissors",
                           "snake-shape", "disk", "box"})
    EXPECT_NE(std::find(objects.begin(), objects.end(), want), objects.end()) << want;
  for (const auto& n : objects) EXPECT_NO_THROW(test::object(n)) << n;
  for (const auto& n : scenes) EXPECT_NO_THROW(test::scene(n)) << n;
}

TEST(Assets, PaperObjectsArePlausible) {
  for (const char* n :
       {"irregular", "irregular-corner", "L-shape", "wire-cutter", "scissors", "snake-shape"}) {
    const ObjectDef o = test::object(n);
    double extent = 0.0;
    for (Vec2 a : o.outline)
      for (Vec2 b : o.outline) extent = std::max(extent, norm(a - b));
    EXPECT_GE(extent, 0.10) << n;
    EXPECT_LE(extent, 0.35) << n;
    EXPECT_DOUBLE_EQ(o.marker.size, 0.05) << n;
  }
  // The cutters and scissors are heavy at their joint: a region with factor > 2 holds the marker.
  for (const char* n : {"wire-cutter", "scissors"}) {
    const ObjectDef o = test::object(n);
    ASSERT_FALSE(o.mass_distribution.empty()) << n;
    EXPECT_GT(o.mass_distribution[0].factor, 2.0) << n;
  }
  // irregular-corner is the same outline as irregular with the marker moved toward a corner.
  const ObjectDef a = test::object("irregular"), b = test::object("irregular-corner");
  EXPECT_EQ(a.outline, b.outline);
  const Vec2 c = centroid(a.outline);
  EXPECT_GT(norm(b.marker.at - c), norm(a.marker.at - c) + 0.05);
}

TEST(Assets, SceneFig10HasStartsAtoF) {
  const SceneDef s = test::scene("fig10");
  for (const char* n : {"A", "B", "C", "D", "E", "F"}) EXPECT_NO_THROW(s.start_named(n)) << n;
  EXPECT_THROW(s.start_named("G"), InputError);
  const SceneDef d = test::scene("default");
  EXPECT_NEAR(d.table_size.x, 1.8, 1e-12);
  EXPECT_NEAR(d.table_size.y, 1.3, 1e-12);
  EXPECT_NEAR(d.robot.radius, 0.05, 0.01);
}

/// Loads a broken file and returns all its problems joined.
std::string problems_of(const std::string& file, bool scene = false) {
  try {
    if (scene)
      load_scene(test::data_file(file));
    else
      load_object(test::data_file(file));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Validation, EachBrokenFileGetsItsOwnMessage) {
  struct Case {
    const char* file;
    const char* field;
    const char* reason;
  };
  const Case cases[] = {
      {"broken/self_intersecting.json", "outline", "self-intersecting"},
      {"broken/clockwise.json", "outline", "clockwise"},
      {"broken/marker_off.json", "marker", "marker off the object"},
      {"broken/negative_mass.json", "mass", "must be in [0.01, 20] kg, got -0.2"},
      {"broken/unknown_key.json", "colour", "unknown key"},
      {"broken/truncated.json", "", "invalid JSON at line 3"},
      {"broken/wrong_type.json", "mass", "expected a number, found string"},
  };
  std::set<std::string> messages;
  for (const auto& c : cases) {
    const std::string msg = problems_of(c.file);
    ASSERT_FALSE(msg.empty()) << c.file << " was accepted";
    EXPECT_NE(msg.find(c.file), std::string::npos) << "names the file: " << msg;
    EXPECT_NE(msg.find(c.field), std::string::npos) << "names the field: " << msg;
    EXPECT_NE(msg.find(c.reason), std::string::npos) << "says why: " << msg;
    messages.insert(msg.substr(msg.find(".json") + 5));
  }
  EXPECT_EQ(messages.size(), std::size(cases));  // all different
}

TEST(Validation, SceneProblemsAreAllReported) {
  const std::string msg = problems_of("broken/scene_bad_step.json", true);
  EXPECT_NE(msg.find("table.size[1]: must be in [0.2, 10] m, got -1.3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("physics.time_step: camera period"), std::string::npos) << msg;
}

TEST(Validation, DeadmanTimesAreReadAndChecked) {
  const std::string base =
      R"({"name": "d", "start": {"object": {"at": [0, 0]}, "robot": [-0.3, 0]}, "tracking": )";
  const SceneDef ok =
      parse_scene(base + R"({"deadman_after": 0.2, "give_up_after": 3}})", "d.json");
  EXPECT_DOUBLE_EQ(ok.tracking.deadman_after, 0.2);
  EXPECT_DOUBLE_EQ(ok.tracking.give_up_after, 3.0);
  const SceneDef dflt = parse_scene(base + "{}}", "d.json");
  EXPECT_DOUBLE_EQ(dflt.tracking.deadman_after, 0.1);
  EXPECT_DOUBLE_EQ(dflt.tracking.give_up_after, 10.0);
  EXPECT_EQ(dflt.tracking.noise_stream, 0);
  EXPECT_EQ(parse_scene(base + R"({"noise_stream": 4}})", "d.json").tracking.noise_stream, 4);
  const std::pair<const char*, const char*> bad[] = {
      {R"({"deadman_after": 0.01})",
       "tracking.deadman_after: must be at least one camera period (1/fps)"},  // under a frame
      {R"({"deadman_after": 20})", "tracking.deadman_after: must be in (0, 10] s, got 20"},
      {R"({"give_up_after": 0})", "tracking.give_up_after: must be in (0, 3600] s"},
      {R"({"give_up_after": "soon"})", "give_up_after: expected a number"},
      {R"({"noise_stream": -1})",
       "tracking.noise_stream: must be an integer in [0, 1000000000], got -1"},
      {R"({"noise_stream": 1.5})", "tracking.noise_stream: expected an integer"},
      {R"({"noise_stream": 10000000000})", "tracking.noise_stream: integer out of range"},
  };
  for (const auto& [tracking, message] : bad) {
    try {
      parse_scene(base + tracking + "}", "d.json");
      ADD_FAILURE() << tracking << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("d.json"), std::string::npos) << e.what();
    }
  }
}

// What Box2D or the job loop cannot run is refused by the reader, with the physical range.
TEST(Validation, ObjectsTheSimulationCannotRunAreRefusedWithTheirRange) {
  const std::string outline =
      R"("outline": [[-0.1, -0.05], [0.1, -0.05], [0.1, 0.05], [-0.1, 0.05]])";
  auto object = [&](const std::string& extra, const std::string& shape = "") {
    return "{\"name\": \"x\", " + (shape.empty() ? outline : shape) +
           ", \"marker\": {\"id\": 1, \"at\": [0, 0]}, " + extra + "}";
  };
  std::string thousand = "\"mass\": 0.3, \"mass_distribution\": [";
  for (int i = 0; i < 1000; ++i)
    thousand += std::string(i ? "," : "") + R"({"at": [0, 0], "radius": 0.02, "factor": 2})";
  thousand += "]";
  std::string stacked = "\"mass\": 0.3, \"mass_distribution\": [";
  for (int i = 0; i < 12; ++i)
    stacked += std::string(i ? "," : "") + R"({"at": [0, 0], "radius": 0.02, "factor": 5})";
  stacked += "]";
  const std::pair<std::string, const char*> bad[] = {
      {object("\"mass\": 1e300"), "mass: must be in [0.01, 20] kg, got 1e+300"},
      {object("\"mass\": 1e-9"), "mass: must be in [0.01, 20] kg, got 1e-09"},
      {object(
           R"("mass": 0.3, "mass_distribution": [{"at": [0, 0], "radius": 0.02, "factor": 1e-30}])"),
       "mass_distribution[0].factor: must be in [0.01, 100], got 1e-30"},
      {object(R"("mass": 0.3, "mass_distribution": [{"at": [0, 0], "radius": 1e6, "factor": 2}])"),
       "mass_distribution[0].radius: must be in (0, 1] m, got 1e+06"},
      {object(thousand), "mass_distribution: at most 16 regions, has 1000"},
      {object(stacked), "mass_distribution: overlapping regions multiply"},
      {object("\"mass\": 0.3, \"ground_friction\": 50"),
       "ground_friction: must be in [0, 2], got 50"},
      {object("\"mass\": 0.3",
              R"("outline": [[-0.005, -0.005], [0.005, -0.005], [0.005, 0.005], [-0.005, 0.005]])"),
       "outline: object is 0.014142 m across; must be in [0.02, 1] m"},
      {object(
           "\"mass\": 0.3",
           R"("outline": [[-0.0125, -0.001], [0.0125, -0.001], [0.0125, 0.001], [-0.0125, 0.001]])"),
       "outline: area is 0.500000 cm^2; at least 1 cm^2 needed"},
      {object("\"mass\": 0.3, \"marker\": {\"id\": 1, \"at\": [0, 0], \"size\": 1e9}"),
       "marker.size: must be in (0, 0.5] m, got 1e+09"},  // of duplicate keys, the last counts
  };
  for (const auto& [text, message] : bad) {
    try {
      parse_object(text, "o.json");
      ADD_FAILURE() << text.substr(0, 200) << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("o.json"), std::string::npos) << e.what();
    }
  }
}

TEST(Validation, ScenesTheSimulationCannotRunAreRefusedWithTheirRange) {
  const std::string base =
      R"({"name": "d", "start": {"object": {"at": [0, 0]}, "robot": [-0.3, 0]})";
  const std::pair<const char*, const char*> bad[] = {
      {R"("physics": {"time_step": 3.3333e-7})", "physics.time_step: must be in [0.0001, 0.02] s"},
      {R"("robot": {"max_speed": 1e-9, "fine_speed": 1e-10})",
       "robot.max_speed: must be in [0.001, 2] m/s, got 1e-09"},
      {R"("robot": {"mass": 1e300})", "robot.mass: must be in [0.1, 1000] kg"},
      {R"("camera": {"resolution": [1, 1]})",
       "camera.resolution: each side must be in [32, 4096] px, got 1x1"},
      {R"("camera": {"resolution": [40000, 30000]})",
       "camera.resolution: each side must be in [32, 4096] px, got 40000x30000"},
      {R"("camera": {"resolution": [1e300, 5]})",
       "camera.resolution: each side must be in [32, 4096] px"},
      {R"("camera": {"fps": 0.001})", "camera.fps: must be in [1, 240] Hz"},
      {R"("table": {"size": [1e6, 1]})", "table.size[0]: must be in [0.2, 10] m"},
  };
  for (const auto& [extra, message] : bad) {
    try {
      parse_scene(base + ", " + extra + "}", "d.json");
      ADD_FAILURE() << extra << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(Validation, ObstaclesStayOnTheTableAndHoldNoGoalOrStart) {
  const std::string base =
      R"({"name": "o", "goal": {"at": [0.4, 0.2]}, "start": {"object": {"at": [0, 0]}, "robot": [-0.3, 0]}, "obstacles": )";
  const std::pair<const char*, const char*> bad[] = {
      {"[[[0.8, 0.5], [1.2, 0.5], [1.2, 0.6], [0.8, 0.6]]]",
       "obstacles[0]: reaches outside the table"},
      {"[[[0.3, 0.1], [0.5, 0.1], [0.5, 0.3], [0.3, 0.3]]]",
       "goal.at: (0.400, 0.200) lies inside obstacles[0]"},
      {"[[[-0.1, 0.3], [0.1, 0.3], [0.1, 0.4], [-0.1, 0.4]], [[-0.1, -0.1], [0.1, -0.1], [0.1, "
       "0.1], [-0.1, 0.1]]]",
       "start.object.at: (0.000, 0.000) lies inside obstacles[1]"},
      {"[[[-0.4, -0.1], [-0.2, -0.1], [-0.2, 0.1], [-0.4, 0.1]]]",
       "start.robot: (-0.300, 0.000) lies inside obstacles[0]"},
  };
  for (const auto& [obstacles, message] : bad) {
    try {
      parse_scene(base + obstacles + "}", "o.json");
      ADD_FAILURE() << obstacles << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("o.json"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_scene(base + "[[[0.6, -0.5], [0.7, -0.5], [0.7, -0.4], [0.6, -0.4]]]}", "o.json")
                .obstacles.size(),
            1u);
}

TEST(Validation, MissingFileAndUnknownAssetNameTheCulprit) {
  try {
    load_object("/nonexistent/thing.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/thing.json: cannot open"),
              std::string::npos);
  }
  try {
    resolve_asset("no-such-object", "objects");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'no-such-object' (known: "),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("L-shape"), std::string::npos);
  }
}

TEST(Validation, NamesArePlainNeverPaths) {
  for (const char* ok : {"L-shape", "gen2-07", "irregular_corner", "L-shape-x0.5", "fig10"})
    EXPECT_TRUE(is_plain_name(ok)) << ok;
  for (const std::string& bad :
       {std::string(), std::string("../x"), std::string("/etc/passwd"), std::string("a/b"),
        std::string(".hidden"), std::string("-flag"), std::string("x..y"), std::string("a b"),
        std::string("a\\b"), std::string("tab\t"), std::string(65, 'a')})
    EXPECT_FALSE(is_plain_name(bad)) << bad;
  // An object file whose own name is a path is refused, naming the field: the name becomes the
  // strategy file's name.
  const auto dir = test::fresh_temp_dir("plain-names");
  std::string text = read_text_file(resolve_asset("L-shape", "objects"));
  const std::string from = "\"name\": \"L-shape\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"name\": \"../../x\"");
  const std::string file = (dir / "escape.json").string();
  std::ofstream(file) << text;
  try {
    load_object(file);
    FAIL() << "an object named ../../x was loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("name: '../../x' is not a plain name"), std::string::npos)
        << e.what();
  }
}

TEST(Validation, AssetNamesFromTheNetworkAreOnlyTheAssetDirectorysFiles) {
  const auto dir = test::fresh_temp_dir("asset-names");
  namespace fs = std::filesystem;
  fs::create_directories(dir / "objects");
  const std::string lshape = read_text_file(resolve_asset("L-shape", "objects"));
  std::ofstream(dir / "objects" / "L-shape.json") << lshape;
  std::ofstream(dir / "outside.json") << lshape;
  fs::create_symlink(dir / "outside.json", dir / "objects" / "linked-out.json");
  fs::create_symlink(dir / "objects" / "L-shape.json", dir / "objects" / "linked-in.json");
  {
    std::ofstream big(dir / "objects" / "big.json");
    big << std::string(kMaxAssetBytes + 1, ' ');
  }
  const char* before = std::getenv("PUSHBENCH_ASSETS");
  const std::string saved = before ? before : "";
  ::setenv("PUSHBENCH_ASSETS", dir.c_str(), 1);
  auto refusal = [](const std::string& name) {
    try {
      resolve_asset_name(name, "objects");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(resolve_asset_name("L-shape", "objects"), (dir / "objects" / "L-shape.json").string());
  EXPECT_EQ(refusal("linked-in"), "accepted");
  EXPECT_NE(refusal("linked-out").find("is a link out of"), std::string::npos);
  EXPECT_NE(refusal("big").find("is over 1 MiB"), std::string::npos);
  EXPECT_NE(refusal("../outside").find("is not an asset name"), std::string::npos);
  EXPECT_NE(refusal((dir / "outside.json").string()).find("is not an asset name"),
            std::string::npos);
  EXPECT_NE(refusal("outside").find("unknown object 'outside'"), std::string::npos);
  // A file of the working directory is not an asset, whatever its name.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  EXPECT_NE(refusal("outside.json").find("unknown object 'outside.json'"), std::string::npos);
  fs::current_path(cwd);
  if (before)
    ::setenv("PUSHBENCH_ASSETS", saved.c_str(), 1);
  else
    ::unsetenv("PUSHBENCH_ASSETS");
}

}  // namespace
}  // namespace pushbench
