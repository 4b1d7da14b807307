// PB2 against docs/ROBOT_LINK.md: the handshake's and the session's lines for a known key and
// known nonces, as the document writes them (computed there with Python's hmac, hashlib.sha512
// and hashlib.blake2b, not with libsodium), and the robot's rule for every datagram that is
// not its controller's: a stranger, a replay, a forged or foreign session, another key.
#include "link/protocol/secure_link.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "engine/core/error.h"
#include "link/protocol/link_key.h"

namespace pushbench::link {
namespace {

using Refusal = RobotSessions::Refusal;

LinkKey counting_key(uint8_t from) {
  LinkKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(from + i);
  return k;
}
Nonce counting_nonce(uint8_t from) {
  Nonce n{};
  for (size_t i = 0; i < n.size(); ++i) n[i] = static_cast<uint8_t>(from + i);
  return n;
}

// The document's example: key bytes 0..31, the controller's nonce 0x10..0x1f, the robot's
// 0x20..0x2f.
const LinkKey kKey = counting_key(0);
const Nonce kNc = counting_nonce(0x10), kNr = counting_nonce(0x20);
const std::string kSid = "5134323085005e65";

TEST(SecureLink, LinesAreTheDocumentsBytes) {
  EXPECT_EQ(hello_line(kKey, kNc),
            "PB2 HELLO 101112131415161718191a1b1c1d1e1f "
            "8be2b27db98e69a8af320ecd636a1495493b4905063edd6eb8e6308bf7b475e5\n");
  EXPECT_EQ(welcome_line(kKey, kNc, kNr),
            "PB2 WELCOME 101112131415161718191a1b1c1d1e1f 202122232425262728292a2b2c2d2e2f "
            "3794a02edd4a4915f17e8afe96103235de066dd3420a4af653d55f13a893145e\n");
  EXPECT_EQ(refused_line(kNc), "PB2 REFUSED 101112131415161718191a1b1c1d1e1f key\n");
  const SessionKeys s = derive_session(kKey, kNc, kNr);
  EXPECT_EQ(s.id, kSid);
  EXPECT_EQ(session_line(s, Command{Command::Kind::kVelocity, 17, 0.05, -0.3}),
            "PB2 5134323085005e65 VEL 17 0.050000 -0.300000 "
            "f4abddf956d63d316b5d3a1144b6ed48fd38bae0bfc6d52eff9eabd2f58a7811\n");
  EXPECT_EQ(session_line(s, Command{Command::Kind::kHeartbeat, 1, 0, 0}),
            "PB2 5134323085005e65 HB 1 "
            "404e58d2984ab1ae1f8bea27381a1bcc1d7106bb0c09cae7c81e0edc4ba86227\n");
  Ack a;
  a.seq = 17, a.t_ms = 5120, a.left = 0.0125, a.right = 0.013;
  EXPECT_EQ(session_line(s, a),
            "PB2 5134323085005e65 ACK 17 5120 0.012500 0.013000 0 0 "
            "d43b8fb261f2f3601ec870499129ceebcf13d1cd9caf425274e85617785ded8c\n");
}

/// A robot and a controller that share a key, a session opened between them from peer 7.
struct Opened {
  RobotSessions robot{kKey};
  RobotCommandState state{false};
  ControllerSession controller{kKey, kNc};
  Opened() {
    const auto w = robot.take(controller.hello(), 7, 0, kNr, state);
    EXPECT_EQ(w.refusal, Refusal::kNone);
    EXPECT_EQ(controller.take_reply(w.reply), ControllerSession::Reply::kOpened);
    const auto hb =
        robot.take(controller.seal({Command::Kind::kHeartbeat, 1, 0, 0}), 7, 10, Nonce{}, state);
    EXPECT_TRUE(hb.answer && hb.opened) << hb.why;
  }
  RobotSessions::Verdict send(const Command& c, uint64_t peer = 7, int64_t ms = 20) {
    return robot.take(controller.seal(c), peer, ms, Nonce{}, state);
  }
};

TEST(SecureLink, AHandshakeOpensASessionAndItsCommandsAndAcksPass) {
  Opened o;
  EXPECT_TRUE(o.robot.has_session());
  EXPECT_EQ(o.robot.session_id(), kSid);
  EXPECT_EQ(o.controller.id(), kSid);
  const auto v = o.send({Command::Kind::kVelocity, 2, 0.05, 0.0});
  EXPECT_TRUE(v.answer);
  EXPECT_EQ(v.refusal, Refusal::kNone);
  EXPECT_FALSE(o.state.drive(20).stopped);
  Ack a;
  a.seq = 2, a.t_ms = 20;
  EXPECT_EQ(o.controller.open_ack(o.robot.seal(a)).seq, 2u);
  // The robot's ack with one bit changed is no ack.
  std::string forged = o.robot.seal(a);
  forged[25] = forged[25] == '1' ? '2' : '1';
  EXPECT_THROW(o.controller.open_ack(forged), ProtocolError);
}

TEST(SecureLink, StrangersReplaysAndForgeriesAreRefusedAndNeitherDrive) {
  Opened o;
  const std::string vel = o.controller.seal({Command::Kind::kVelocity, 2, 0.05, 0.0});
  ASSERT_TRUE(o.robot.take(vel, 7, 20, Nonce{}, o.state).answer);
  ASSERT_EQ(
      o.robot.take(o.controller.seal({Command::Kind::kStop, 3, 0, 0}), 7, 30, Nonce{}, o.state)
          .refusal,
      Refusal::kNone);
  ASSERT_TRUE(o.state.drive(30).stopped);
  // The same VEL again, from the session's own address (a replay with a spoofed source): old.
  auto v = o.robot.take(vel, 7, 40, Nonce{}, o.state);
  EXPECT_EQ(v.refusal, Refusal::kOld);
  EXPECT_TRUE(o.state.drive(40).stopped);
  // From anyone else: not the address that opened the session.
  v = o.robot.take(o.controller.seal({Command::Kind::kVelocity, 9, 0.05, 0}), 8, 40, Nonce{},
                   o.state);
  EXPECT_EQ(v.refusal, Refusal::kWrongPeer);
  EXPECT_FALSE(v.answer);
  // A forged MAC, a session never opened, PB1's lines, and PB1's "STOP 4294967295".
  std::string forged = o.controller.seal({Command::Kind::kVelocity, 10, 0.05, 0});
  forged[forged.size() - 3] = forged[forged.size() - 3] == 'a' ? 'b' : 'a';
  EXPECT_EQ(o.robot.take(forged, 7, 40, Nonce{}, o.state).refusal, Refusal::kBadMac);
  EXPECT_EQ(
      o.robot
          .take("PB2 0123456789abcdef VEL 11 1 0 " + std::string(64, 'a'), 7, 40, Nonce{}, o.state)
          .refusal,
      Refusal::kForeignSession);
  EXPECT_EQ(o.robot.take("PB1 HB 1", 8, 40, Nonce{}, o.state).refusal, Refusal::kMalformed);
  EXPECT_EQ(o.robot.take("PB1 STOP 4294967295", 7, 40, Nonce{}, o.state).refusal,
            Refusal::kMalformed);
  EXPECT_TRUE(o.state.drive(40).stopped);
  // The session's own HB 1 replayed does not reset the count (PB1's rule is off in PB2).
  EXPECT_EQ(
      o.robot.take(o.controller.seal({Command::Kind::kHeartbeat, 1, 0, 0}), 7, 40, Nonce{}, o.state)
          .refusal,
      Refusal::kOld);
  EXPECT_EQ(o.state.last_seq(), 3u);
  // The commands the robot still obeys: the session's next.
  EXPECT_EQ(o.send({Command::Kind::kVelocity, 4, 0.05, 0}, 7, 50).refusal, Refusal::kNone);
  EXPECT_FALSE(o.state.drive(50).stopped);
}

TEST(SecureLink, AReplayedHelloOpensNothingAndAnOldSessionEndsWithTheNext) {
  Opened o;
  const std::string old_vel = o.controller.seal({Command::Kind::kVelocity, 2, 0.05, 0});
  // A stranger replays the controller's HELLO: it gets a WELCOME it cannot use, and the
  // current session goes on.
  const auto w = o.robot.take(o.controller.hello(), 9, 50, counting_nonce(0x40), o.state);
  EXPECT_EQ(w.refusal, Refusal::kNone);
  EXPECT_NE(w.reply.find("PB2 WELCOME"), std::string::npos);
  EXPECT_EQ(o.robot.session_id(), kSid);
  EXPECT_EQ(o.send({Command::Kind::kVelocity, 2, 0.05, 0}).refusal, Refusal::kNone);
  // A new controller (a new nonce) opens the next session; the old one's lines are foreign.
  ControllerSession next(kKey, counting_nonce(0x50));
  const auto w2 = o.robot.take(next.hello(), 11, 60, counting_nonce(0x60), o.state);
  ASSERT_EQ(next.take_reply(w2.reply), ControllerSession::Reply::kOpened);
  EXPECT_EQ(o.robot.session_id(), kSid);  // not before its first command
  const auto first =
      o.robot.take(next.seal({Command::Kind::kHeartbeat, 1, 0, 0}), 11, 70, Nonce{}, o.state);
  EXPECT_TRUE(first.opened);
  EXPECT_TRUE(o.state.drive(70).stopped);  // a new session starts standing
  EXPECT_EQ(o.robot.session_id(), next.id());
  EXPECT_EQ(o.robot.take(old_vel, 7, 80, Nonce{}, o.state).refusal, Refusal::kForeignSession);
  EXPECT_TRUE(o.state.drive(80).stopped);
}

TEST(SecureLink, AnotherKeyIsRefusedAndToldSoAtABoundedRate) {
  RobotSessions robot(counting_key(100));
  RobotCommandState state(false);
  ControllerSession c(kKey, kNc);
  int replies = 0;
  for (int i = 0; i < 100; ++i) {
    const auto v = robot.take(c.hello(), 7, 5, kNr, state);
    EXPECT_EQ(v.refusal, Refusal::kBadKey);
    if (!v.reply.empty()) {
      ++replies;
      EXPECT_EQ(c.take_reply(v.reply), ControllerSession::Reply::kRefused);
    }
  }
  EXPECT_EQ(replies, kRefusedPerSecond);  // within one second of the robot's clock
  EXPECT_FALSE(robot.take(c.hello(), 7, 1005, kNr, state).reply.empty());  // the next second
  EXPECT_FALSE(robot.has_session());
  EXPECT_FALSE(c.open());
}

class KeyFile : public ::testing::Test {
 protected:
  std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("pushbench-link-key-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }();
  ~KeyFile() override { std::filesystem::remove_all(dir); }
  std::string error_of(const std::string& path) {
    try {
      load_key(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(KeyFile, ANewKeyIs32RandomBytesOnlyItsOwnerReadsAndIsNeverOverwritten) {
  const std::string a = (dir / "a.key").string(), b = (dir / "b.key").string();
  write_new_key(a);
  write_new_key(b);
  struct stat st {};
  ASSERT_EQ(::stat(a.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(std::filesystem::file_size(a), kKeyBytes);
  EXPECT_NE(load_key(a), load_key(b));  // 2^-256 to fail by chance
  const LinkKey before = load_key(a);
  EXPECT_THROW(write_new_key(a), InputError);
  EXPECT_EQ(load_key(a), before);
}

TEST_F(KeyFile, AKeyOthersCanReadOrOfTheWrongSizeIsRefusedNamingTheFile) {
  const std::string p = (dir / "k").string();
  write_new_key(p);
  std::filesystem::permissions(p, std::filesystem::perms::group_read,
                               std::filesystem::perm_options::add);
  EXPECT_NE(error_of(p).find("--key " + p + ": other users may read it; chmod 600"),
            std::string::npos)
      << error_of(p);
  const std::string short_key = (dir / "short").string();
  std::ofstream(short_key) << "0123456789";
  std::filesystem::permissions(
      short_key, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_NE(error_of(short_key).find("10 bytes, a key is 32"), std::string::npos)
      << error_of(short_key);
  EXPECT_NE(error_of((dir / "none").string()).find("No such file"), std::string::npos);
}

}  // namespace
}  // namespace pushbench::link
