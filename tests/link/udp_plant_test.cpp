// The controller's plant over UDP against a robot played by the test: its handshake, its
// faults (nobody there, the wrong protocol, the link going quiet, a bump where the object
// cannot be, a wheel dropped) and the stop it sends each time. The waits are for datagrams;
// their limits only bound a hang. The timing of the plant's periods and faults is asserted on a
// test clock (link_plant_test.cpp).
#include "link/plant/udp_plant.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "engine/core/error.h"
#include "link/transport/udp_socket.h"
#include "tests/link/test_disk.h"

namespace pushbench::link {
namespace {

std::string url_of(const UdpSocket& s) { return "udp://127.0.0.1:" + std::to_string(s.port()); }

/// A robot on its own thread: answers every command with ACK (bumps as set), or garbage, or
/// nothing once told to go quiet; counts the STOPs it got.
struct FakeRobot {
  UdpSocket socket = UdpSocket::bind(0);
  std::atomic<bool> quiet{false}, garbage{false}, stands{false}, done{false};
  std::atomic<int> bumps{0}, stops{0}, commands{0};
  std::thread thread{[this] {
    while (!done) {
      auto d = socket.receive(5);
      if (!d) continue;
      Command c;
      try {
        c = parse_command(*d);
      } catch (const ProtocolError&) {
        continue;
      }
      ++commands;
      if (c.kind == Command::Kind::kStop) ++stops;
      if (quiet) continue;
      if (garbage) {
        socket.send("HELLO 1\n");
        continue;
      }
      Ack a;
      a.seq = c.seq;
      a.bumps = static_cast<uint8_t>(bumps.load());
      a.stopped = stands || c.kind != Command::Kind::kVelocity;
      socket.send(format(a));
    }
  }};
  ~FakeRobot() {
    done = true;
    thread.join();
  }
};

TEST(UdpPlant, NobodyThereAndTheWrongProtocolAreBadInputNamingTheUrl) {
  UdpSocket nobody = UdpSocket::bind(0);  // bound, never answers
  try {
    UdpPlant p(url_of(nobody), SceneDef{}, test_disk(), 50);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no robot answers"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(url_of(nobody)), std::string::npos) << e.what();
  }
  FakeRobot r;
  r.garbage = true;
  try {
    UdpPlant p(url_of(r.socket), SceneDef{}, test_disk(), 1000);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not in the PB1 protocol"), std::string::npos) << e.what();
  }
  EXPECT_THROW(UdpPlant("udp://robot:1", SceneDef{}, test_disk()), InputError);
}

TEST(UdpPlant, APeriodSendsTheHeldCommandAndLastsItsTime) {
  FakeRobot r;
  SceneDef scene;
  UdpPlant p(url_of(r.socket), scene, test_disk());
  p.command(0.05, 0.0);
  const double t0 = p.time();
  for (int i = 0; i < 6; ++i) p.advance(scene.substeps());
  // Six periods of 1/30 s on the wall clock: at least that long (a late period is not made up).
  EXPECT_GE(p.time() - t0, 6 * scene.substeps() * scene.time_step - 0.002);
  EXPECT_GE(p.link().stats().acked, 6);
  EXPECT_GE(r.commands.load(), 7);  // the handshake and a command each period
}

TEST(UdpPlant, ALinkGoneQuietFailsAndSendsStop) {
  // Over real datagrams, on the machine's clock: how soon the fault comes depends on the load,
  // so only that it comes after the silence; its exact time is LinkPlant's test's, on a test
  // clock.
  FakeRobot r;
  SceneDef scene;
  UdpPlant p(url_of(r.socket), scene, test_disk());
  p.command(0.05, 0.0);
  for (int i = 0; i < 3; ++i) p.advance(scene.substeps());
  r.quiet = true;
  const int stops_before = r.stops.load();
  try {
    for (int i = 0; i < 100; ++i) p.advance(scene.substeps());
    FAIL() << "the link was never lost";
  } catch (const PlantFault& e) {
    const int64_t quiet = static_cast<int64_t>(p.time() * 1000) - p.heard_ms();
    EXPECT_GE(quiet, kLinkLost_ms) << e.what();
    EXPECT_NE(std::string(e.what()).find("robot link lost"), std::string::npos);
  }
  // The STOPs were sent before the fault was thrown: wait for them to arrive (a state).
  while (r.stops.load() == stops_before) std::this_thread::yield();
}

TEST(UdpPlant, ARobotThatStandsWhenToldToDriveFailsTheJobAsRefused) {
  FakeRobot r;
  SceneDef scene;
  UdpPlant p(url_of(r.socket), scene, test_disk());
  // Standing while told to stand is no refusal.
  for (int i = 0; i < 5; ++i) p.advance(scene.substeps());
  r.stands = true;
  p.command(0.05, 0.0);
  const int stops_before = r.stops.load();
  try {
    for (int i = 0; i < 100; ++i) p.advance(scene.substeps());
    FAIL() << "the robot's refusal was never noticed";
  } catch (const PlantFault& e) {
    EXPECT_NE(std::string(e.what()).find("robot refused: it answers that it stands (stopped 1) "
                                         "to 3 velocity commands in a row"),
              std::string::npos)
        << e.what();
  }
  // The STOPs were sent before the fault was thrown: wait for them to arrive (a state).
  while (r.stops.load() == stops_before) std::this_thread::yield();  // it was told to stop
}

TEST(UdpPlant, ABumpAwayFromTheObjectOrAWheelDropStopsTheJob) {
  FakeRobot r;
  SceneDef scene;
  UdpPlant p(url_of(r.socket), scene, test_disk());
  TrackedState touching;  // robot rim on the disk's edge
  touching.X_WR = {{-(scene.robot.radius + 0.05), 0.0}, 0.0};
  TrackedState far = touching;
  far.X_WR.p.x = -0.4;
  r.bumps = kBumpLeft | kBumpRight;
  p.advance(scene.substeps());
  ASSERT_TRUE(p.last_ack());
  ASSERT_EQ(p.last_ack()->bumps, 3);
  EXPECT_NO_THROW(p.tracked(touching));  // pushing: the bumper is meant to be pressed
  try {
    p.tracked(far);
    FAIL() << "no fault";
  } catch (const PlantFault& e) {
    EXPECT_NE(std::string(e.what()).find("not the object"), std::string::npos) << e.what();
  }
  r.bumps = kBumpWheelDropLeft;
  p.advance(scene.substeps());
  EXPECT_THROW(p.tracked(touching), PlantFault);
}

}  // namespace
}  // namespace pushbench::link
