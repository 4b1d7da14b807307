// The robot's command rule on an exact clock, and the UDP link over the loopback interface.
// Nothing here waits for a time: the socket tests wait for a datagram, with a limit that only
// bounds a hang.
#include "link/transport/udp_link.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "link/protocol/robot_state.h"
#include "link/transport/udp_socket.h"

namespace pushbench::link {
namespace {

Command vel(uint32_t seq, double v, double w) { return {Command::Kind::kVelocity, seq, v, w}; }

TEST(RobotCommandState, TheDeadmanStopsTheRobot200msAfterTheLastVelocity) {
  RobotCommandState r;
  EXPECT_TRUE(r.drive(0).stopped);  // before any command
  ASSERT_TRUE(r.accept(vel(1, 0.05, 0.2), 1000));
  EXPECT_FALSE(r.drive(1000).stopped);
  EXPECT_DOUBLE_EQ(r.drive(1199).v, 0.05);
  EXPECT_DOUBLE_EQ(r.drive(1199).omega, 0.2);
  EXPECT_TRUE(r.drive(1200).stopped);  // exactly kDeadman_ms on
  EXPECT_EQ(r.deadline_ms(), 1200);
  // A heartbeat does not extend a velocity; a newer velocity does.
  ASSERT_TRUE(r.accept(vel(2, 0.03, 0.0), 2000));
  ASSERT_TRUE(r.accept({Command::Kind::kHeartbeat, 3, 0, 0}, 2150));
  EXPECT_TRUE(r.drive(2200).stopped);
  ASSERT_TRUE(r.accept(vel(4, 0.03, 0.0), 2300));
  ASSERT_TRUE(r.accept(vel(5, 0.04, 0.0), 2450));
  EXPECT_FALSE(r.drive(2600).stopped);
  EXPECT_DOUBLE_EQ(r.drive(2600).v, 0.04);
  EXPECT_TRUE(r.drive(2650).stopped);
}

TEST(RobotCommandState, LateAndDuplicatedCommandsDoNotUndoNewerOnes) {
  RobotCommandState r;
  ASSERT_TRUE(r.accept(vel(7, 0.05, 0.0), 0));
  ASSERT_TRUE(r.accept({Command::Kind::kStop, 8, 0, 0}, 10));
  EXPECT_FALSE(r.accept(vel(7, 0.05, 0.0), 20));  // the same datagram again, late
  EXPECT_FALSE(r.accept(vel(6, 0.05, 0.0), 30));  // an older one
  EXPECT_TRUE(r.drive(40).stopped);
  EXPECT_EQ(r.last_seq(), 8u);
  EXPECT_EQ(r.deadline_ms(), -1);
}

TEST(RobotCommandState, HeartbeatOneOpensASessionForAControllerStartedAgain) {
  RobotCommandState r;
  ASSERT_TRUE(r.accept(vel(500, 0.05, 0.0), 0));  // the first controller, far into its count
  ASSERT_TRUE(r.accept({Command::Kind::kHeartbeat, 1, 0, 0}, 10));  // a new one opens
  EXPECT_TRUE(r.drive(20).stopped);                                 // opening stops the robot
  EXPECT_EQ(r.last_seq(), 1u);
  EXPECT_EQ(r.sessions(), 1);
  EXPECT_TRUE(r.accept(vel(2, 0.03, 0.0), 30));  // the new count is taken
  EXPECT_DOUBLE_EQ(r.drive(40).v, 0.03);
  EXPECT_FALSE(r.accept(vel(1, 0.05, 0.0), 50));  // only HB 1 opens: a VEL 1 is old
  EXPECT_DOUBLE_EQ(r.drive(60).v, 0.03);
}

TEST(UdpSocket, ANetworkThatLosesTheWayLosesDatagramsNotTheSocket) {
  // No route, no host, nobody listening, a full buffer: the datagram is lost and the silence
  // rule judges the robot (the route taken away mid-job: robot_link.unreachable).
  for (int err :
       {ECONNREFUSED, EHOSTUNREACH, ENETUNREACH, EHOSTDOWN, ENETDOWN, ENOBUFS, EAGAIN, EINTR})
    EXPECT_TRUE(loses_only_this_datagram(err)) << std::strerror(err);
  // The socket's own faults, a datagram too long, a broadcast not allowed: errors.
  for (int err : {EBADF, ENOTSOCK, EINVAL, EMSGSIZE, EACCES, EPERM, EFAULT})
    EXPECT_FALSE(loses_only_this_datagram(err)) << std::strerror(err);
}

TEST(UdpAddress, UrlsAreCheckedAndBadOnesNamed) {
  const UdpAddress a = parse_udp_url("udp://192.168.1.20:9000");
  EXPECT_EQ(a.host, "192.168.1.20");
  EXPECT_EQ(a.port, 9000);
  EXPECT_EQ(parse_udp_url("udp://localhost:1").host, "127.0.0.1");
  const std::pair<std::string, std::string> bad[] = {
      {"tcp://1.2.3.4:5", "not a udp:// address"},
      {"udp://1.2.3.4", "expected udp://HOST:PORT"},
      {"udp://:5", "expected udp://HOST:PORT"},
      {"udp://robot.lab:5", "'robot.lab' is not an IPv4 address"},
      {"udp://1.2.3.4:0", "port '0' is not in 1-65535"},
      {"udp://1.2.3.4:65536", "port '65536' is not in 1-65535"},
      {"udp://1.2.3.4:9x", "port '9x' is not in 1-65535"},
      {"udp://1.2.3.4:", "port '' is not in 1-65535"},
  };
  for (const auto& [url, why] : bad) {
    try {
      parse_udp_url(url);
      ADD_FAILURE() << url << " was accepted";
    } catch (const LinkError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << url << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(url), std::string::npos) << "names the url";
    }
  }
}

constexpr int kHang = 10000;  // ms: bounds a hang only

/// The robot's side, by hand: answers one datagram as the document says.
void answer_one(UdpSocket& robot, RobotCommandState& state, int64_t now_ms, double left = 0.0) {
  const auto d = robot.receive(kHang);
  ASSERT_TRUE(d.has_value()) << "no command reached the robot";
  const Command c = parse_command(*d);
  state.accept(c, now_ms);
  Ack a;
  a.seq = c.seq;
  a.t_ms = static_cast<uint64_t>(now_ms);
  a.left = left;
  a.stopped = state.drive(now_ms).stopped;
  robot.send(format(a));
}

TEST(UdpRobotLink, CommandsAreAnsweredAndRoundTripsMeasured) {
  UdpSocket robot = UdpSocket::bind(0);
  UdpRobotLink link("udp://127.0.0.1:" + std::to_string(robot.port()));
  RobotCommandState state;
  EXPECT_EQ(link.velocity(0.05, -0.1, 100), 1u);
  answer_one(robot, state, 100, 0.002);
  const auto ack = link.poll(kHang, 112);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->seq, 1u);
  EXPECT_DOUBLE_EQ(ack->left, 0.002);
  EXPECT_FALSE(ack->stopped);
  EXPECT_DOUBLE_EQ(link.stats().last_rtt_ms, 12.0);  // on the caller's clock
  EXPECT_EQ(link.stop(120), 2u);
  answer_one(robot, state, 120);
  const auto stopped = link.poll(kHang, 130);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_TRUE(stopped->stopped);
  EXPECT_EQ(link.stats().sent, 2);
  EXPECT_EQ(link.stats().acked, 2);
  EXPECT_DOUBLE_EQ(link.stats().mean_rtt_ms, 11.0);
  EXPECT_FALSE(link.lost(130 + kLinkLost_ms - 1));
  EXPECT_TRUE(link.lost(130 + kLinkLost_ms));
}

TEST(UdpRobotLink, MalformedAndUnawaitedAcksAreCountedNotTaken) {
  UdpSocket robot = UdpSocket::bind(0);
  UdpRobotLink link("udp://127.0.0.1:" + std::to_string(robot.port()));
  link.heartbeat(0);
  ASSERT_TRUE(robot.receive(kHang).has_value());  // the robot now knows where to answer
  robot.send("PB1 ACK 1 5 0 0 0 9\n");            // stopped must be 0 or 1
  robot.send("PB1 ACK 7 5 0 0 0 0\n");            // seq 7 was never sent
  robot.send("PB1 ACK 1 5 0 0 0 1\n");            // the real answer
  robot.send("PB1 ACK 1 5 0 0 0 1\n");            // and a duplicate of it
  long seen = 0;
  std::optional<Ack> got;
  // Wait for the four datagrams (a state), however the loopback delivers them.
  for (int i = 0; i < 400 && seen < 4; ++i) {
    const auto a = link.poll(25, 10);
    if (a) got = a;
    seen = link.stats().acked + link.stats().malformed;
  }
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->seq, 1u);
  EXPECT_EQ(link.stats().acked, 1);
  EXPECT_EQ(link.stats().malformed, 3);
}

TEST(UdpRobotLink, ARobotThatNeverAnswersIsLostAfter300ms) {
  UdpSocket silent = UdpSocket::bind(0);  // listens, never answers
  UdpRobotLink link("udp://127.0.0.1:" + std::to_string(silent.port()));
  EXPECT_FALSE(link.lost(1000));  // nothing sent yet: nothing to miss
  link.velocity(0.05, 0.0, 1000);
  EXPECT_FALSE(link.poll(0, 1000).has_value());
  EXPECT_FALSE(link.lost(1000 + kLinkLost_ms - 1));
  EXPECT_TRUE(link.lost(1000 + kLinkLost_ms));
}

}  // namespace
}  // namespace pushbench::link
