#include "engine/strategy/strategy.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/core/error.h"
#include "engine/core/rng.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("pushbench_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

PushStrategy random_strategy(int n, uint64_t seed) {
  Rng rng(seed);
  PushStrategy st;
  st.meta = {{"object", "box"}, {"seed", std::to_string(seed)}};
  for (int i = 0; i < n; ++i) {
    PushSample s;
    s.p = {rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
    s.r = {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)};
    s.s = {rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)};
    s.dtheta = rng.uniform(-1, 1) * 1e-3 / 3.0;  // not exactly representable in short decimals
    s.source = i % 3 ? SampleSource::kInitial : SampleSource::kSupplemental;
    st.samples.push_back(s);
  }
  return st;
}

TEST(StrategyFile, RoundTripIsExact) {
  const PushStrategy st = random_strategy(300, 5);
  const std::string path = temp_path("roundtrip.csv");
  save_strategy(st, path);
  const PushStrategy back = load_strategy(path);
  EXPECT_EQ(back.meta, st.meta);
  ASSERT_EQ(back.samples.size(), st.samples.size());
  for (size_t i = 0; i < st.samples.size(); ++i)
    EXPECT_EQ(back.samples[i], st.samples[i]) << i;  // bitwise
  // No temp file is left beside it.
  int files = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    files += e.path().filename().string().find("roundtrip") != std::string::npos;
  EXPECT_EQ(files, 1);
}

TEST(StrategyFile, EachKindOfBrokenFileGetsItsOwnMessage) {
  struct Case {
    const char* file;
    const char* where;  // line:column
    const char* why;
  };
  const Case cases[] = {
      {"missing_column.csv", ":5:", "missing column"},
      {"not_a_number.csv", ":3:16:", "column 4 is not a number: 'zero'"},
      {"nan.csv", ":4:", "column 5 is not finite"},
      {"wrong_header.csv", ":2:1:", "wrong header"},
      {"wrong_version.csv", ":1:1:", "unsupported strategy version"},
  };
  for (const auto& c : cases) {
    const std::string path = test::data_file(std::string("strategies/") + c.file);
    try {
      load_strategy(path);
      ADD_FAILURE() << c.file << " loaded";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path + c.where), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.why), std::string::npos) << msg;
    }
  }
  EXPECT_THROW(load_strategy(temp_path("does-not-exist.csv")), InputError);
}

TEST(StrategyFile, RowsNoPushOnATableCouldMakeAreRefusedByLine) {
  const std::string head = "# pushbench strategy v1\npx,py,rx,ry,sx,sy,dtheta,source\n";
  const std::string good = "-0.15,0.01,0.05,0,0.03,0.001,0.02,initial\n";
  const std::pair<const char*, const char*> bad[] = {
      {"-1500,100,0.05,0,0.03,0.001,0.02,initial", "stance (px, py) is 1503.3"},
      {"-0.15,0.01,0.05,20,0.03,0.001,0.02,initial", "robot motion (rx, ry) is 20.0"},
      {"-0.15,0.01,0.05,0,-30,0.001,0.02,initial", "object motion (sx, sy) is 30.0"},
      {"-0.15,0.01,0.05,0,0.03,0.001,7,initial", "dtheta is 7.0"},
  };
  for (const auto& [row, why] : bad) {
    try {
      parse_strategy(head + good + row + "\n", "s.csv");
      ADD_FAILURE() << row << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("s.csv:4:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_strategy(head + good, "s.csv").samples.size(), 1u);
}

TEST(StrategyFile, MetadataLinesAreBoundedInCountAndLengthAndRefusedByLine) {
  const std::string magic = "# pushbench strategy v1\n",
                    header = "px,py,rx,ry,sx,sy,dtheta,source\n";
  std::string meta;
  for (int i = 0; i < 256; ++i) meta += "# k" + std::to_string(i) + "=v\n";
  // 256 lines are taken, the 257th (line 258 of the file, after the magic) is one too many.
  EXPECT_EQ(parse_strategy(magic + meta + header, "s.csv").meta.size(), 256u);
  try {
    parse_strategy(magic + meta + "# k256=v\n" + header, "s.csv");
    ADD_FAILURE() << "257 metadata lines accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.csv:258:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than 256 metadata lines"), std::string::npos)
        << e.what();
  }
  // A line of 4096 bytes is taken, one of 4097 is not.
  const std::string long_value(4096 - 4, 'x');
  EXPECT_EQ(parse_strategy(magic + "# k=" + long_value + "\n" + header, "s.csv").meta["k"],
            long_value);
  try {
    parse_strategy(magic + "# k=" + long_value + "x\n" + header, "s.csv");
    ADD_FAILURE() << "a 4097-byte metadata line accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.csv:2:1: metadata line of 4097 bytes (at most 4096)"),
              std::string::npos)
        << e.what();
  }
  // 16 MiB of metadata lines is refused at its 258th line, in one pass.
  std::string flood = magic;
  while (flood.size() < (16u << 20)) flood += "# k" + std::to_string(flood.size()) + "=v\n";
  EXPECT_THROW(parse_strategy(flood + header, "s.csv"), InputError);
}

TEST(StrategyFile, UnwritableDestinationIsAnInputError) {
  EXPECT_THROW(save_strategy(random_strategy(3, 1), "/proc/no/such/dir/s.csv"), InputError);
  EXPECT_THROW(StrategyWriter("/proc/no/such/dir/s.csv", {}), InputError);
}

TEST(StrategyFile, CollectionKilledMidwayKeepsEveryCompletedSample) {
  const std::string path = temp_path("killed.csv");
  const PushStrategy st = random_strategy(40, 9);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The collecting process: append 25 samples, then die without closing anything.
    StrategyWriter w(path, st.meta);
    for (int i = 0; i < 25; ++i) w.append(st.samples[i]);
    ::kill(::getpid(), SIGKILL);
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const PushStrategy back = load_strategy(path);
  ASSERT_EQ(back.samples.size(), 25u);
  for (int i = 0; i < 25; ++i) EXPECT_EQ(back.samples[i], st.samples[i]);
  EXPECT_EQ(back.meta, st.meta);
}

TEST(StrategyFile, RowCutMidWriteIsDroppedWithAWarning) {
  const std::string path = temp_path("cut.csv");
  const PushStrategy st = random_strategy(10, 3);
  std::string text = format_strategy(st);
  text += "0.01,0.02,0.0";  // a crash in the middle of the 11th row
  std::ofstream(path) << text;
  std::string warning;
  const PushStrategy back = load_strategy(path, &warning);
  EXPECT_EQ(back.samples.size(), 10u);
  EXPECT_NE(warning.find(":15: incomplete last row ignored"), std::string::npos) << warning;
}

}  // namespace
}  // namespace pushbench
