// The Create 2 side of the link: the robot's stream frames and command reading (what
// robot-sim's Create 2 speaks) against the controller's parser and drive commands, and the
// controller's plant on a pseudo-terminal with nobody there and with a line of garbage.
#include "link/plant/create2_plant.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "engine/core/error.h"

namespace pushbench::link {
namespace {

TEST(Create2Oi, TheRobotsFramesReadBackAsTheySent) {
  oi::Sensors s;
  s.bump_left = true, s.drop_right = true, s.cliff[2] = true;
  s.left_count = 0x1234, s.right_count = 0xfffe;
  const std::vector<uint8_t> f = oi::sensor_frame(s);
  uint8_t sum = 0;
  for (uint8_t b : f) sum = static_cast<uint8_t>(sum + b);
  EXPECT_EQ(sum, 0);  // the checksum
  oi::StreamParser p;
  // Cut anywhere: one frame, fed a byte at a time.
  std::vector<oi::Sensors> got;
  for (uint8_t b : f)
    for (const auto& x : p.feed(&b, 1)) got.push_back(x);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].bump_left);
  EXPECT_FALSE(got[0].bump_right);
  EXPECT_TRUE(got[0].drop_right);
  EXPECT_TRUE(got[0].cliff[2]);
  EXPECT_FALSE(got[0].cliff[0]);
  EXPECT_EQ(got[0].left_count, 0x1234);
  EXPECT_EQ(got[0].right_count, 0xfffe);
}

TEST(Create2Oi, TheRobotReadsCommandsHoweverTheBytesAreCut) {
  std::vector<uint8_t> bytes = oi::start();
  for (const auto& part : {oi::safe(), oi::stream_sensors(), oi::drive_direct(-200, 350)})
    bytes.insert(bytes.end(), part.begin(), part.end());
  bytes.insert(bytes.begin() + 1, 99);  // an opcode it does not know, skipped
  oi::CommandParser p;
  std::vector<oi::OiCommand> got;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    for (auto& c : p.feed(bytes.data() + i, n)) got.push_back(c);
  }
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].opcode, oi::kStart);
  EXPECT_EQ(got[1].opcode, oi::kSafe);
  EXPECT_EQ(got[2].opcode, oi::kStream);
  EXPECT_EQ(got[2].data.size(), 8u);  // n and the seven ids
  EXPECT_EQ(got[3].opcode, oi::kDriveDirect);
  const auto s16 = [&](int i) {
    return static_cast<int16_t>(got[3].data[i] << 8 | got[3].data[i + 1]);
  };
  EXPECT_EQ(s16(0), -200);  // right first
  EXPECT_EQ(s16(2), 350);
  EXPECT_EQ(p.unknown(), 1);
}

TEST(Create2Plant, NobodyOnTheLineAndGarbageOnItAreBadInputNamingThePort) {
  std::string slave;
  SerialPort master = SerialPort::open_pty(&slave);
  try {
    Create2Plant p(slave, SceneDef{}, ObjectDef{}, 100);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("serial:" + slave + ": no Create 2 answers"),
              std::string::npos)
        << e.what();
  }
  // A line that talks, but not the stream (a wrong baud rate looks like this).
  std::atomic<bool> done{false};
  std::thread noise([&] {
    const std::vector<uint8_t> junk{0x55, 0xaa, 19, 3, 1, 2, 3, 4, 0xff};
    while (!done) {
      master.write(junk, false);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  try {
    Create2Plant p(slave, SceneDef{}, ObjectDef{}, 300);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no Create 2 sensor stream frame"), std::string::npos)
        << e.what();
  }
  done = true;
  noise.join();
}

TEST(Create2Plant, AWriteThatFailsFailsTheJobAsTheLinkLost) {
  std::string slave;
  auto master = std::make_unique<SerialPort>(SerialPort::open_pty(&slave));
  // A Create 2 that streams its sensors until its line goes (a robot losing power).
  std::atomic<bool> done{false};
  std::thread robot([&] {
    const std::vector<uint8_t> frame = oi::sensor_frame(oi::Sensors{});
    while (!done) {
      master->write(frame, false);
      std::vector<uint8_t> ignored;
      master->read(15, ignored);
    }
  });
  SceneDef scene;
  std::unique_ptr<Create2Plant> p;
  ASSERT_NO_THROW(p = std::make_unique<Create2Plant>(slave, scene, ObjectDef{}, 1000));
  p->command(0.05, 0.0);
  p->advance(scene.substeps());
  done = true;
  robot.join();
  master.reset();  // the robot's end closed: writes on the line fail (EIO)
  try {
    for (int i = 0; i < 100; ++i) p->advance(scene.substeps());
    FAIL() << "no fault";
  } catch (const PlantFault& e) {
    EXPECT_NE(std::string(e.what()).find("robot link lost: a write to serial:" + slave + " failed"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pushbench::link
