// The simulated robot behind the UDP link, on a clock of the test's own: the commands reach the
// wheels, the deadman stops them 200 ms after the last velocity (the robot's log says when), a
// late datagram does not undo a newer one, and the acknowledgements carry the wheels' travel.
#include "robot_sim/robot_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/scene/assets.h"
#include "link/protocol/secure_link.h"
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

/// The robot's PB2 key in these tests.
link::LinkKey test_key() {
  link::LinkKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(3 * i + 1);
  return k;
}

/// A PB2 controller played by the test on its own socket, every datagram it sends recorded.
struct Pb2Controller {
  explicit Pb2Controller(Sim& s, const link::LinkKey& key = test_key())
      : s(s), session(key, link::fresh_nonce()) {}
  Sim& s;
  link::UdpSocket socket = link::UdpSocket::connect({"127.0.0.1", s.sim.port()});
  link::ControllerSession session;
  std::vector<std::string> sent;
  void send(const std::string& d, int64_t ms) {
    sent.push_back(d);
    socket.send(d);
    s.at(ms, s.sim.received() + 1);
  }
  void open(int64_t ms) {
    send(session.hello(), ms);
    const auto w = socket.receive(kHang);
    ASSERT_TRUE(w.has_value()) << "no WELCOME";
    ASSERT_EQ(session.take_reply(*w), link::ControllerSession::Reply::kOpened) << *w;
  }
  void command(link::Command::Kind k, uint32_t seq, double v, int64_t ms) {
    send(session.seal({k, seq, v, 0.0}), ms);
  }
};

TEST(RobotSim, AReplayedPb2SessionIsIgnoredFromAnyAddressAndLoggedOnce) {
  robot_sim::RobotSimOptions opt;
  opt.key = test_key();
  Sim s(opt);
  Pb2Controller c(s);
  c.open(0);
  c.command(link::Command::Kind::kHeartbeat, 1, 0, 10);
  c.command(link::Command::Kind::kVelocity, 2, 0.05, 20);
  EXPECT_FALSE(s.sim.drive().stopped);
  c.command(link::Command::Kind::kVelocity, 3, 0.05, 120);
  c.command(link::Command::Kind::kStop, 4, 0, 200);
  EXPECT_TRUE(s.sim.drive().stopped);
  const Pose2 X0 = s.sim.world().robot_pose();
  const size_t log_before = s.log.size();
  // The recording replayed by a stranger, and then from the controller's own address (as a
  // sender that forges its source would): nothing drives.
  link::UdpSocket stranger = link::UdpSocket::connect({"127.0.0.1", s.sim.port()});
  int64_t t = 300;
  for (const std::string& d : c.sent) {
    stranger.send(d);
    s.at(t += 20, s.sim.received() + 1);
    EXPECT_TRUE(s.sim.drive().stopped) << d;
  }
  for (const std::string& d : std::vector(c.sent.begin() + 1, c.sent.end())) {
    c.socket.send(d);
    s.at(t += 20, s.sim.received() + 1);
    EXPECT_TRUE(s.sim.drive().stopped) << d;
  }
  s.sim.advance_to(t + 500);
  EXPECT_LT(norm(s.sim.world().robot_pose().p - X0.p), 1e-4);
  using Refusal = link::RobotSessions::Refusal;
  EXPECT_EQ(s.sim.refused(Refusal::kWrongPeer), 4);  // the stranger's four session lines
  EXPECT_EQ(s.sim.refused(Refusal::kOld), 4);        // the same from the session's address
  // Within one second of the robot's clock the eight refusals made one line of the log.
  long lines = 0;
  for (size_t i = log_before; i < s.log.size(); ++i)
    lines += s.log[i].find("refused a datagram") != std::string::npos;
  EXPECT_EQ(lines, 1);
  // A second controller opens the next session; the first one's recording is then foreign.
  Pb2Controller next(s);
  next.open(t += 20);
  next.command(link::Command::Kind::kHeartbeat, 1, 0, t += 20);
  for (const std::string& d : std::vector(c.sent.begin() + 1, c.sent.end())) {
    c.socket.send(d);
    s.at(t += 20, s.sim.received() + 1);
    EXPECT_TRUE(s.sim.drive().stopped) << d;
  }
  EXPECT_EQ(s.sim.refused(Refusal::kForeignSession), 4);
  // The new controller drives.
  next.command(link::Command::Kind::kVelocity, 2, 0.05, t += 20);
  EXPECT_FALSE(s.sim.drive().stopped);
}

TEST(RobotSim, APb2RobotObeysNoPb1AndNoOtherKey) {
  robot_sim::RobotSimOptions opt;
  opt.key = test_key();
  Sim s(opt);
  s.link.heartbeat(0);  // the Sim's own PB1 controller
  s.at(0, 1);
  s.link.velocity(0.05, 0.0, 10);
  s.at(10, 2);
  EXPECT_TRUE(s.sim.drive().stopped);
  EXPECT_FALSE(s.link.poll(0, 10).has_value());  // nor answered
  link::LinkKey other = test_key();
  other[0] ^= 1;
  Pb2Controller wrong(s, other);
  wrong.send(wrong.session.hello(), 20);
  const auto reply = wrong.socket.receive(kHang);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(wrong.session.take_reply(*reply), link::ControllerSession::Reply::kRefused);
  EXPECT_EQ(s.sim.refused(link::RobotSessions::Refusal::kMalformed), 2);
  EXPECT_EQ(s.sim.refused(link::RobotSessions::Refusal::kBadKey), 1);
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
