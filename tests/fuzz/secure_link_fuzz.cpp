// libFuzzer target: PB2's readers on any bytes, as a datagram from anyone would bring them. The
// robot meets the input with the document's session open (docs/ROBOT_LINK.md's example key and
// nonces): it refuses it with a reason, answers a valid HELLO with a WELCOME, or obeys a command
// of that session within the protocol's limits; the controller takes it as a reply to its HELLO
// or as the session's ACK, or refuses it with ProtocolError. Nothing else may happen.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_outcome.h"
#include "link/protocol/secure_link.h"

namespace {
using namespace pushbench::link;

template <size_t N>
std::array<uint8_t, N> counting(uint8_t from) {
  std::array<uint8_t, N> a{};
  for (size_t i = 0; i < N; ++i) a[i] = static_cast<uint8_t>(from + i);
  return a;
}

const char* name(RobotSessions::Refusal r) {
  switch (r) {
    case RobotSessions::Refusal::kNone:
      return "taken";
    case RobotSessions::Refusal::kMalformed:
      return "malformed";
    case RobotSessions::Refusal::kBadKey:
      return "another key";
    case RobotSessions::Refusal::kForeignSession:
      return "no such session";
    case RobotSessions::Refusal::kWrongPeer:
      return "another address";
    case RobotSessions::Refusal::kBadMac:
      return "bad MAC";
    case RobotSessions::Refusal::kOld:
      return "old seq";
  }
  return "?";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = pushbench::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const LinkKey key = counting<kKeyBytes>(0);
  const Nonce nc = counting<kNonceBytes>(0x10), nr = counting<kNonceBytes>(0x20);

  RobotSessions robot(key);
  RobotCommandState state(false);
  robot.take(hello_line(key, nc), 7, 0, nr, state);
  robot.take(session_line(derive_session(key, nc, nr), Command{Command::Kind::kHeartbeat, 1, 0, 0}),
             7, 1, Nonce{}, state);
  if (!robot.has_session()) std::abort();
  const auto v = robot.take(text, 7, 2, counting<kNonceBytes>(0x30), state);
  if (v.answer) {
    const Command& c = v.what;
    if (c.seq == 0 || !(std::abs(c.v) <= kMaxSpeed) || !(std::abs(c.omega) <= kMaxTurnRate))
      std::abort();
    if (v.refusal != RobotSessions::Refusal::kNone && v.refusal != RobotSessions::Refusal::kOld)
      std::abort();
  } else if (v.refusal == RobotSessions::Refusal::kNone) {
    if (v.reply.rfind("PB2 WELCOME ", 0) != 0) std::abort();  // only a valid HELLO
  }
  if (!v.answer && !v.reply.empty() && v.reply.rfind("PB2 WELCOME ", 0) != 0 &&
      v.reply.rfind("PB2 REFUSED ", 0) != 0)
    std::abort();
  fuzz::report(std::string("robot: ") + name(v.refusal) + (v.reply.empty() ? "" : ", answered"));

  ControllerSession controller(key, nc);
  const auto r = controller.take_reply(text);
  fuzz::report(r == ControllerSession::Reply::kOpened    ? "controller: opened"
               : r == ControllerSession::Reply::kRefused ? "controller: refused"
                                                         : "controller: other");
  ControllerSession opened(key, nc);
  if (opened.take_reply(welcome_line(key, nc, nr)) != ControllerSession::Reply::kOpened)
    std::abort();
  try {
    const Ack a = opened.open_ack(text);
    if (a.seq == 0 || a.bumps > 15) std::abort();
    fuzz::report("ack");
  } catch (const ProtocolError&) {
    fuzz::report("no ack");
  }
  return 0;
}
