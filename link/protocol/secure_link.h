// PB2, the robot link's authenticated protocol (docs/ROBOT_LINK.md, "PB2"): PB1's messages inside
// sessions that only holders of the shared key can open. A handshake with a fresh nonce from each
// side derives the session's id and MAC key from the link key; every datagram after it carries
// the session id, its sequence number and a MAC (HMAC-SHA-512-256, libsodium's crypto_auth) over
// the whole line. Both ends are here as pure state (no sockets, nonces given), so that a firmware
// can be tested against them; libsodium stays in the .cpp files.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

#include "link/protocol/link_key.h"
#include "link/protocol/robot_state.h"
#include "link/protocol/udp_protocol.h"

namespace pushbench::link {

constexpr size_t kNonceBytes = 16;  // each side's fresh random bytes (128 bits)
using Nonce = std::array<uint8_t, kNonceBytes>;
constexpr size_t kMaxLine2 = 200;       // bytes a PB2 datagram may hold
constexpr size_t kPendingSessions = 8;  // handshakes the robot keeps open at once (one a peer)
constexpr int kRefusedPerSecond = 4;    // REFUSED answers the robot sends at most (a second)

/// A fresh nonce from the operating system's generator (libsodium's randombytes_buf).
Nonce fresh_nonce();

/// What one session is keyed by, derived from the link key and both nonces.
struct SessionKeys {
  std::string id;                        // 16 lowercase hex digits: names the session on the wire
  std::array<uint8_t, kKeyBytes> mac{};  // the session's MAC key
};
SessionKeys derive_session(const LinkKey& key, const Nonce& controller, const Nonce& robot);

/// The handshake's lines and the session's, as the document writes them (with the newline).
std::string hello_line(const LinkKey& key, const Nonce& controller);
std::string welcome_line(const LinkKey& key, const Nonce& controller, const Nonce& robot);
std::string refused_line(const Nonce& controller);
std::string session_line(const SessionKeys& s, const Command& c);
std::string session_line(const SessionKeys& s, const Ack& a);

/// The controller's end: HELLO out, WELCOME in, then its commands sealed and the robot's
/// acknowledgements checked.
class ControllerSession {
 public:
  ControllerSession(const LinkKey& key, const Nonce& nonce);
  std::string hello() const { return hello_line(key_, nonce_); }
  enum class Reply {
    kOther,    // not an answer to this HELLO (another session's, a stranger's, garbage)
    kRefused,  // the robot said REFUSED to this HELLO: it does not hold this key
    kOpened,   // a WELCOME of this HELLO with a valid MAC: the session is open
  };
  Reply take_reply(std::string_view datagram);
  bool open() const { return session_.has_value(); }
  const std::string& id() const { return session_->id; }  // open() only
  std::string seal(const Command& c) const { return session_line(*session_, c); }
  /// The robot's acknowledgement in this session; throws ProtocolError for anything else (a
  /// bad MAC, another session, not an ACK), naming what.
  Ack open_ack(std::string_view datagram) const;

 private:
  LinkKey key_;
  Nonce nonce_;
  std::optional<SessionKeys> session_;
};

/// The robot's end: which sessions it has, and what each datagram is to it.
class RobotSessions {
 public:
  explicit RobotSessions(const LinkKey& key) : key_(key) {}

  /// Why a datagram is not obeyed (and counted under that name).
  enum class Refusal { kNone, kMalformed, kBadKey, kForeignSession, kWrongPeer, kBadMac, kOld };
  static constexpr size_t kRefusals = 7;  // the kinds above, for tables indexed by them
  struct Verdict {
    Refusal refusal = Refusal::kNone;
    std::string why;      // the refusal in words, for the robot's log
    std::string reply;    // a handshake line to send back to the sender ("": none)
    bool answer = false;  // an authenticated command of the current session: ACK it (sealed)
    Command what;         // ... this one; obeyed unless refusal is kOld
    bool opened = false;  // ... and it opened a new session: the robot stood first
  };
  /// Takes one datagram from `peer` (any number naming the sender's address and port) at the
  /// robot's `now_ms`; `robot_nonce` is used if it is a valid HELLO. An authenticated command of
  /// the current session is given to `state` (a new session's first one to a new state that
  /// stands); one whose seq is not above the last is answered, not obeyed (kOld).
  Verdict take(std::string_view datagram, uint64_t peer, int64_t now_ms, const Nonce& robot_nonce,
               RobotCommandState& state);
  /// The acknowledgement of a command of the current session, sealed in it.
  std::string seal(const Ack& a) const { return session_line(current_->keys, a); }
  bool has_session() const { return current_.has_value(); }
  uint64_t peer() const { return current_ ? current_->peer : 0; }
  const std::string& session_id() const { return current_->keys.id; }  // has_session() only

 private:
  struct Session {
    SessionKeys keys;
    uint64_t peer;
  };
  LinkKey key_;
  std::optional<Session> current_;
  std::deque<Session> pending_;  // handshakes answered, not yet used; at most kPendingSessions
  int64_t refused_second_ = -1;  // the second (robot's clock) REFUSED answers are counted in
  int refused_in_second_ = 0;
};

/// Hex of bytes, lowercase; and back: false unless `hex` is exactly 2n lowercase hex digits.
std::string to_hex(const uint8_t* bytes, size_t n);
bool from_hex(std::string_view hex, uint8_t* out, size_t n);

}  // namespace pushbench::link
