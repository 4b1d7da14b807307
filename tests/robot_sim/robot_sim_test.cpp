// The simulated robot behind the UDP link, on a clock of the test's own: the commands reach the
// wheels, the deadman stops them 200 ms after the last velocity (the robot's log says when), a
// late datagram does not undo a newer one, and the acknowledgements carry the wheels' travel.
#include "robot_sim/robot_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/scene/assets.h"
#include "link/transport/udp_link.h"

namespace pushbench::robot_sim {
namespace {

constexpr int kHang = 10000;  // ms: bounds a hang only

struct Sim {
  explicit Sim(robot_sim::RobotSimOptions options = {}) : options(options) {}
  robot_sim::RobotSimOptions options;
  SceneDef scene = load_scene(resolve_asset("default", "scenes"));
  ObjectDef object = load_object(resolve_asset("disk", "objects"));
  std::vector<std::string> log;
  robot_sim::RobotSim sim{scene, object,  scene.start,
                          0,     options, [this](const std::string& l) { log.push_back(l); }};
  link::UdpRobotLink link{"udp://127.0.0.1:" + std::to_string(sim.port())};
  /// Waits for the robot to have taken `n` datagrams in all (a state), then advances to `ms`.
  void at(int64_t ms, long n) {
    for (int i = 0; i < kHang / 10 && sim.received() < n; ++i) sim.wait(10);
    ASSERT_GE(sim.received(), n) << "the robot did not get datagram " << n;
    sim.advance_to(ms);
  }
};

TEST(RobotSim, VelocityDrivesTheRobotAndTheDeadmanStopsIt200msAfterTheLast) {
  Sim s;
  const Pose2 X0 = s.sim.world().robot_pose();
  s.link.velocity(0.05, 0.0, 0);
  s.at(0, 1);
  s.sim.advance_to(150);
  EXPECT_FALSE(s.sim.drive().stopped);
  s.link.velocity(0.05, 0.0, 150);  // refreshed at 150 ms: the deadman runs to 350 ms
  s.at(150, 2);
  s.sim.advance_to(349);
  EXPECT_FALSE(s.sim.drive().stopped);
  s.sim.advance_to(1000);
  EXPECT_TRUE(s.sim.drive().stopped);
  // The log has the stop, at 350 ms to within one physics step (4.2 ms), from the deadman.
  ASSERT_GE(s.log.size(), 2u);
  const std::string& stop = s.log.back();
  EXPECT_NE(stop.find("deadman: no VEL since t=150 ms"), std::string::npos) << stop;
  const long at = std::stol(stop.substr(2));
  EXPECT_GE(at, 350);
  EXPECT_LE(at, 355);
  // It drove about 5 cm/s for 350 ms (the actuation noise is 2 %), forward along its heading.
  const Pose2 X1 = s.sim.world().robot_pose();
  EXPECT_NEAR(norm(X1.p - X0.p), 0.05 * 0.35, 0.004);
  const Pose2 X2 = s.sim.world().robot_pose();
  s.sim.advance_to(1500);
  EXPECT_LT(norm(s.sim.world().robot_pose().p - X2.p), 1e-4);  // and stands
  // Both wheels' travel is the distance driven; the acks carry it.
  EXPECT_NEAR(s.sim.left(), norm(X1.p - X0.p), 1e-3);
  EXPECT_NEAR(s.sim.right(), norm(X1.p - X0.p), 1e-3);
  const auto ack = s.link.poll(kHang, 1500);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->seq, 2u);
  EXPECT_FALSE(ack->stopped);  // it was driving when it answered
  EXPECT_EQ(s.link.stats().acked, 2);
}

TEST(RobotSim, StopIsObeyedAndALateDatagramIgnored) {
  Sim s;
  s.link.velocity(0.05, 0.5, 0);
  s.at(0, 1);
  s.link.stop(50);
  s.at(50, 2);
  EXPECT_TRUE(s.sim.drive().stopped);
  EXPECT_NE(s.log.back().find("stopped (STOP)"), std::string::npos) << s.log.back();
  // Another controller's datagrams are not obeyed until it opens a session with HB 1.
  link::UdpSocket other = link::UdpSocket::connect({"127.0.0.1", s.sim.port()});
  other.send("PB1 VEL 5 0.050000 0.500000\n");
  s.at(55, 3);
  EXPECT_TRUE(s.sim.drive().stopped);
  EXPECT_NE(s.log.back().find("ignored seq 5 from 127.0.0.1:"), std::string::npos) << s.log.back();
  other.send("PB1 HB 1\n");
  s.at(58, 4);
  EXPECT_NE(s.log.back().find("session opened by 127.0.0.1:" + std::to_string(other.port())),
            std::string::npos)
      << s.log.back();
  // In the session, a first velocity again, as a late or duplicated datagram would bring it.
  other.send("PB1 VEL 1 0.050000 0.500000\n");
  s.at(60, 5);
  EXPECT_TRUE(s.sim.drive().stopped);
  EXPECT_NE(s.log.back().find("ignored seq 1 (not above 1)"), std::string::npos) << s.log.back();
  // And the first controller, no longer the session's, is not obeyed.
  s.link.velocity(0.05, 0.0, 62);
  s.at(62, 6);
  EXPECT_TRUE(s.sim.drive().stopped);
  EXPECT_NE(s.log.back().find("not the session's controller"), std::string::npos) << s.log.back();
  // A datagram that is no command is refused with the reason, and changes nothing.
  other.send("PB1 VEL 3 9 0\n");
  s.at(70, 7);
  EXPECT_NE(s.log.back().find("refused a datagram: VEL v (m/s): '9' is beyond +-1"),
            std::string::npos)
      << s.log.back();
  EXPECT_TRUE(s.sim.drive().stopped);
}

TEST(RobotSim, DelayedDatagramsTakeEffectLate) {
  robot_sim::RobotSimOptions opt;
  opt.delay_ms = 50;
  Sim s(opt);
  s.link.velocity(0.05, 0.0, 0);
  s.at(0, 1);
  s.sim.advance_to(49);
  EXPECT_TRUE(s.sim.drive().stopped);  // not yet arrived, as far as the robot knows
  s.sim.advance_to(60);
  EXPECT_FALSE(s.sim.drive().stopped);
  ASSERT_FALSE(s.log.empty());
  EXPECT_EQ(s.log.back().rfind("t=50 ms: driving", 0), 0u) << s.log.back();
  s.sim.advance_to(99);
  EXPECT_FALSE(s.link.poll(0, 99).has_value());  // the answer is delayed too
  s.sim.advance_to(100);
  EXPECT_TRUE(s.link.poll(kHang, 100).has_value());
}

}  // namespace
}  // namespace pushbench::robot_sim
