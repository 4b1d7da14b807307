#include "link/protocol/udp_protocol.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <vector>

namespace pushbench::link {

namespace {

/// `f` holds a message's fields from its type on; `around` more are the line's own (its name
/// before, a tag after), so that the counts name the whole line's fields.
void expect_count(std::span<const std::string_view> f, size_t around, size_t n,
                  std::string_view what) {
  if (f.size() != n)
    throw ProtocolError(std::string(what) + ": " + std::to_string(f.size() + around) + " fields, " +
                        std::to_string(n + around) + " expected");
}

template <typename T>
T integer(std::string_view s, std::string_view name) {
  T v{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw ProtocolError(std::string(name) + ": " + quoted(s) + " is not an unsigned integer");
  return v;
}

double number(std::string_view s, std::string_view name, double limit) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
    throw ProtocolError(std::string(name) + ": " + quoted(s) + " is not a finite number");
  if (std::abs(v) > limit) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", limit);
    throw ProtocolError(std::string(name) + ": " + quoted(s) + " is beyond +-" + b);
  }
  return v;
}

uint32_t sequence(std::string_view s) {
  const uint32_t seq = integer<uint32_t>(s, "seq");
  if (seq == 0) throw ProtocolError("seq: 0 (sequence numbers start at 1)");
  return seq;
}

std::string fixed(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", v);
  return b;
}

constexpr std::string_view kMagic = "PB1";

}  // namespace

std::string quoted(std::string_view s) {
  std::string q = "'";
  for (char c : s.substr(0, 40)) q += (c >= 32 && c < 127) ? c : '?';
  return q + (s.size() > 40 ? "...'" : "'");
}

std::vector<std::string_view> line_fields(std::string_view d, std::string_view magic,
                                          size_t max_bytes) {
  if (d.size() > max_bytes)
    throw ProtocolError("datagram of " + std::to_string(d.size()) + " bytes (at most " +
                        std::to_string(max_bytes) + ")");
  if (!d.empty() && d.back() == '\n') d.remove_suffix(1);
  if (d.empty()) throw ProtocolError("an empty datagram");
  for (char c : d)
    if (c < 32 || c >= 127)
      throw ProtocolError("datagram " + quoted(d) + ": not one printable line");
  std::vector<std::string_view> f;
  size_t at = 0;
  while (true) {
    const size_t sp = d.find(' ', at);
    f.push_back(d.substr(at, sp == std::string_view::npos ? std::string_view::npos : sp - at));
    if (f.back().empty()) throw ProtocolError("datagram " + quoted(d) + ": an empty field");
    if (sp == std::string_view::npos) break;
    at = sp + 1;
  }
  if (f[0] != magic)
    throw ProtocolError("datagram " + quoted(d) + ": does not start with " + std::string(magic));
  return f;
}

std::string body(const Command& c) {
  switch (c.kind) {
    case Command::Kind::kVelocity:
      return "VEL " + std::to_string(c.seq) + " " + fixed(c.v) + " " + fixed(c.omega);
    case Command::Kind::kStop:
      return "STOP " + std::to_string(c.seq);
    case Command::Kind::kHeartbeat:
      return "HB " + std::to_string(c.seq);
  }
  throw std::logic_error("format: unknown command kind");
}

std::string body(const Ack& a) {
  return "ACK " + std::to_string(a.seq) + " " + std::to_string(a.t_ms) + " " + fixed(a.left) + " " +
         fixed(a.right) + " " + std::to_string(a.bumps) + " " + (a.stopped ? "1" : "0");
}

std::string format(const Command& c) { return "PB1 " + body(c) + "\n"; }
std::string format(const Ack& a) { return "PB1 " + body(a) + "\n"; }

Command command_of(std::span<const std::string_view> f, size_t around) {
  if (f.empty()) throw ProtocolError("command: no message type after PB1");
  Command c;
  if (f[0] == "VEL") {
    expect_count(f, around, 4, "VEL");
    c.kind = Command::Kind::kVelocity;
    c.seq = sequence(f[1]);
    c.v = number(f[2], "VEL v (m/s)", kMaxSpeed);
    c.omega = number(f[3], "VEL omega (rad/s)", kMaxTurnRate);
  } else if (f[0] == "STOP" || f[0] == "HB") {
    expect_count(f, around, 2, f[0]);
    c.kind = f[0] == "STOP" ? Command::Kind::kStop : Command::Kind::kHeartbeat;
    c.seq = sequence(f[1]);
  } else {
    throw ProtocolError("command: unknown type " + quoted(f[0]) + " (VEL, STOP or HB)");
  }
  return c;
}

Ack ack_of(std::span<const std::string_view> f, size_t around) {
  if (f.empty() || f[0] != "ACK")
    throw ProtocolError("robot message: " + (f.empty() ? std::string("no type") : quoted(f[0])) +
                        " is not ACK");
  expect_count(f, around, 7, "ACK");
  Ack a;
  a.seq = sequence(f[1]);
  a.t_ms = integer<uint64_t>(f[2], "ACK t_ms");
  a.left = number(f[3], "ACK left (m)", 1e6);
  a.right = number(f[4], "ACK right (m)", 1e6);
  const unsigned bumps = integer<unsigned>(f[5], "ACK bumps");
  if (bumps > 15) throw ProtocolError("ACK bumps: " + quoted(f[5]) + " has bits above 3");
  a.bumps = static_cast<uint8_t>(bumps);
  if (f[6] != "0" && f[6] != "1")
    throw ProtocolError("ACK stopped: " + quoted(f[6]) + " is not 0 or 1");
  a.stopped = f[6] == "1";
  return a;
}

Command parse_command(std::string_view d) {
  const auto f = line_fields(d, kMagic, kMaxLine);
  return command_of(std::span(f).subspan(1), 1);
}

Ack parse_ack(std::string_view d) {
  const auto f = line_fields(d, kMagic, kMaxLine);
  return ack_of(std::span(f).subspan(1), 1);
}

}  // namespace pushbench::link
