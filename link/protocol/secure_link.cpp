#include "link/protocol/secure_link.h"

#include <sodium.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace pushbench::link {

namespace {

constexpr std::string_view kMagic2 = "PB2";
constexpr char kContext[crypto_kdf_CONTEXTBYTES + 1] = "PB2link_";
// The link key's subkeys (crypto_kdf ids): the handshake's MACs, the sessions' MAC keys, their ids.
constexpr uint64_t kHandshakeKey = 1, kSessionKey = 2, kSessionIdKey = 3;
static_assert(crypto_auth_BYTES == 32 && crypto_auth_KEYBYTES == kKeyBytes);
static_assert(crypto_kdf_KEYBYTES == kKeyBytes);
constexpr size_t kTagHex = 2 * crypto_auth_BYTES;
constexpr size_t kIdBytes = 8;

void start_sodium() {
  static const bool ok = sodium_init() >= 0;
  if (!ok) throw std::runtime_error("libsodium could not start (sodium_init)");
}

using Key32 = std::array<uint8_t, kKeyBytes>;

Key32 subkey(const LinkKey& key, uint64_t id) {
  start_sodium();
  Key32 k{};
  crypto_kdf_derive_from_key(k.data(), k.size(), id, kContext, key.data());
  return k;
}

std::array<uint8_t, crypto_auth_BYTES> mac_of(const Key32& key, std::string_view text) {
  std::array<uint8_t, crypto_auth_BYTES> tag{};
  crypto_auth(tag.data(), reinterpret_cast<const unsigned char*>(text.data()), text.size(),
              key.data());
  return tag;
}

std::string tagged(const Key32& key, const std::string& text) {
  const auto tag = mac_of(key, text);
  return text + " " + to_hex(tag.data(), tag.size()) + "\n";
}

/// True when `tag_hex` is the MAC of `text` under `key` (compared in constant time).
bool valid(const Key32& key, std::string_view text, std::string_view tag_hex) {
  std::array<uint8_t, crypto_auth_BYTES> tag{};
  if (!from_hex(tag_hex, tag.data(), tag.size())) return false;
  return crypto_auth_verify(tag.data(), reinterpret_cast<const unsigned char*>(text.data()),
                            text.size(), key.data()) == 0;
}

/// The part of a line its tag covers: everything before the last field's space (no newline).
std::string_view signed_part(std::string_view d) {
  if (!d.empty() && d.back() == '\n') d.remove_suffix(1);
  return d.substr(0, d.rfind(' '));
}

std::string nonce_hex(const Nonce& n) { return to_hex(n.data(), n.size()); }

bool is_handshake(std::string_view type) {
  return type == "HELLO" || type == "WELCOME" || type == "REFUSED";
}

}  // namespace

std::string to_hex(const uint8_t* bytes, size_t n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (size_t i = 0; i < n; ++i) {
    s[2 * i] = kDigits[bytes[i] >> 4];
    s[2 * i + 1] = kDigits[bytes[i] & 15];
  }
  return s;
}

bool from_hex(std::string_view hex, uint8_t* out, size_t n) {
  if (hex.size() != 2 * n) return false;
  const auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  };
  for (size_t i = 0; i < n; ++i) {
    const int hi = digit(hex[2 * i]), lo = digit(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i] = static_cast<uint8_t>(hi << 4 | lo);
  }
  return true;
}

Nonce fresh_nonce() {
  start_sodium();
  Nonce n{};
  randombytes_buf(n.data(), n.size());
  return n;
}

SessionKeys derive_session(const LinkKey& key, const Nonce& controller, const Nonce& robot) {
  const std::string both = "PB2 SESSION " + nonce_hex(controller) + " " + nonce_hex(robot);
  SessionKeys s;
  s.mac = mac_of(subkey(key, kSessionKey), both);
  const auto id = mac_of(subkey(key, kSessionIdKey), both);
  s.id = to_hex(id.data(), kIdBytes);
  return s;
}

std::string hello_line(const LinkKey& key, const Nonce& controller) {
  return tagged(subkey(key, kHandshakeKey), "PB2 HELLO " + nonce_hex(controller));
}

std::string welcome_line(const LinkKey& key, const Nonce& controller, const Nonce& robot) {
  return tagged(subkey(key, kHandshakeKey),
                "PB2 WELCOME " + nonce_hex(controller) + " " + nonce_hex(robot));
}

std::string refused_line(const Nonce& controller) {
  return "PB2 REFUSED " + nonce_hex(controller) + " key\n";
}

std::string session_line(const SessionKeys& s, const Command& c) {
  return tagged(s.mac, "PB2 " + s.id + " " + body(c));
}

std::string session_line(const SessionKeys& s, const Ack& a) {
  return tagged(s.mac, "PB2 " + s.id + " " + body(a));
}

ControllerSession::ControllerSession(const LinkKey& key, const Nonce& nonce)
    : key_(key), nonce_(nonce) {}

ControllerSession::Reply ControllerSession::take_reply(std::string_view d) {
  std::vector<std::string_view> f;
  try {
    f = line_fields(d, kMagic2, kMaxLine2);
  } catch (const ProtocolError&) {
    return Reply::kOther;
  }
  if (f.size() < 3 || f[2] != nonce_hex(nonce_)) return Reply::kOther;
  if (f[1] == "REFUSED" && f.size() == 4) return Reply::kRefused;
  if (f[1] != "WELCOME" || f.size() != 5) return Reply::kOther;
  Nonce robot{};
  if (!from_hex(f[3], robot.data(), robot.size())) return Reply::kOther;
  if (!valid(subkey(key_, kHandshakeKey), signed_part(d), f[4])) return Reply::kOther;
  session_ = derive_session(key_, nonce_, robot);
  return Reply::kOpened;
}

Ack ControllerSession::open_ack(std::string_view d) const {
  const auto f = line_fields(d, kMagic2, kMaxLine2);
  if (f.size() < 4 || is_handshake(f[1]))
    throw ProtocolError("robot message: " + quoted(d) + " is no ACK of a session");
  if (f[1] != session_->id)
    throw ProtocolError("ACK of session " + quoted(f[1]) + ", not this one (" + session_->id + ")");
  if (!valid(session_->mac, signed_part(d), f.back()))
    throw ProtocolError("ACK with a MAC that is not the session's (forged or corrupted)");
  return ack_of(std::span(f).subspan(2, f.size() - 3), 3);
}

RobotSessions::Verdict RobotSessions::take(std::string_view d, uint64_t peer, int64_t now_ms,
                                           const Nonce& robot_nonce, RobotCommandState& state) {
  Verdict v;
  const auto refuse = [&](Refusal r, std::string why) {
    v.refusal = r;
    v.why = std::move(why);
    return v;
  };
  std::vector<std::string_view> f;
  try {
    f = line_fields(d, kMagic2, kMaxLine2);
  } catch (const ProtocolError& e) {
    return refuse(Refusal::kMalformed, e.what());
  }
  if (f.size() < 4) return refuse(Refusal::kMalformed, "datagram " + quoted(d) + ": too short");
  if (f[1] == "HELLO") {
    Nonce controller{};
    if (f.size() != 4 || !from_hex(f[2], controller.data(), controller.size()))
      return refuse(Refusal::kMalformed, "HELLO " + quoted(d) + ": not PB2 HELLO NONCE MAC");
    if (!valid(subkey(key_, kHandshakeKey), signed_part(d), f[3])) {
      // Said, at a bounded rate, so that a controller with another key hears why.
      const int64_t second = now_ms / 1000;
      if (second != refused_second_) refused_second_ = second, refused_in_second_ = 0;
      if (refused_in_second_++ < kRefusedPerSecond) v.reply = refused_line(controller);
      return refuse(Refusal::kBadKey, "HELLO with a MAC of another key");
    }
    // One handshake a peer; the oldest goes when too many are open.
    std::erase_if(pending_, [&](const Session& s) { return s.peer == peer; });
    pending_.push_back({derive_session(key_, controller, robot_nonce), peer});
    if (pending_.size() > kPendingSessions) pending_.pop_front();
    v.reply = welcome_line(key_, controller, robot_nonce);
    return v;
  }
  if (is_handshake(f[1]))
    return refuse(Refusal::kMalformed, quoted(f[1]) + " is the robot's, not a command");
  // A session's line: PB2 ID TYPE SEQ ... MAC.
  Session* s = nullptr;
  bool pending = false;
  if (current_ && f[1] == current_->keys.id) {
    s = &*current_;
  } else {
    for (Session& p : pending_)
      if (f[1] == p.keys.id && p.peer == peer) s = &p, pending = true;
  }
  if (!s) return refuse(Refusal::kForeignSession, "session " + quoted(f[1]) + " is not open");
  if (s->peer != peer)
    return refuse(Refusal::kWrongPeer, "session " + s->keys.id + " from another address");
  if (!valid(s->keys.mac, signed_part(d), f.back()))
    return refuse(Refusal::kBadMac, "a MAC that is not session " + s->keys.id + "'s");
  Command c;
  try {
    c = command_of(std::span(f).subspan(2, f.size() - 3), 3);
  } catch (const ProtocolError& e) {
    return refuse(Refusal::kMalformed, e.what());
  }
  if (pending) {
    // The new session's first command: it becomes the current one, and the robot stands.
    current_ = *s;
    std::erase_if(pending_, [&](const Session& p) { return p.keys.id == current_->keys.id; });
    state = RobotCommandState(false);
    v.opened = true;
  }
  v.answer = true;
  v.what = c;
  if (!state.accept(c, now_ms))
    return refuse(Refusal::kOld, "seq " + std::to_string(c.seq) + " not above " +
                                     std::to_string(state.last_seq()));
  return v;
}

}  // namespace pushbench::link
