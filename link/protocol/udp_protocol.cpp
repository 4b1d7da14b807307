#include "link/protocol/udp_protocol.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace pushbench::link {

namespace {

constexpr std::string_view kMagic = "PB1";

std::string quoted(std::string_view s) {
  std::string q = "'";
  for (char c : s.substr(0, 40)) q += (c >= 32 && c < 127) ? c : '?';
  return q + (s.size() > 40 ? "...'" : "'");
}

/// The line's fields: single spaces between them, one optional newline at the end.
std::vector<std::string_view> fields_of(std::string_view d) {
  if (d.size() > kMaxLine)
    throw ProtocolError("datagram of " + std::to_string(d.size()) + " bytes (at most " +
                        std::to_string(kMaxLine) + ")");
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
  if (f[0] != kMagic) throw ProtocolError("datagram " + quoted(d) + ": does not start with PB1");
  return f;
}

void expect_count(const std::vector<std::string_view>& f, size_t n, std::string_view what) {
  if (f.size() != n)
    throw ProtocolError(std::string(what) + ": " + std::to_string(f.size()) + " fields, " +
                        std::to_string(n) + " expected");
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

}  // namespace

std::string format(const Command& c) {
  switch (c.kind) {
    case Command::Kind::kVelocity:
      return "PB1 VEL " + std::to_string(c.seq) + " " + fixed(c.v) + " " + fixed(c.omega) + "\n";
    case Command::Kind::kStop:
      return "PB1 STOP " + std::to_string(c.seq) + "\n";
    case Command::Kind::kHeartbeat:
      return "PB1 HB " + std::to_string(c.seq) + "\n";
  }
  throw std::logic_error("format: unknown command kind");
}

std::string format(const Ack& a) {
  return "PB1 ACK " + std::to_string(a.seq) + " " + std::to_string(a.t_ms) + " " + fixed(a.left) +
         " " + fixed(a.right) + " " + std::to_string(a.bumps) + " " + (a.stopped ? "1" : "0") +
         "\n";
}

Command parse_command(std::string_view d) {
  const auto f = fields_of(d);
  if (f.size() < 2) throw ProtocolError("command: no message type after PB1");
  Command c;
  if (f[1] == "VEL") {
    expect_count(f, 5, "VEL");
    c.kind = Command::Kind::kVelocity;
    c.seq = sequence(f[2]);
    c.v = number(f[3], "VEL v (m/s)", kMaxSpeed);
    c.omega = number(f[4], "VEL omega (rad/s)", kMaxTurnRate);
  } else if (f[1] == "STOP" || f[1] == "HB") {
    expect_count(f, 3, f[1]);
    c.kind = f[1] == "STOP" ? Command::Kind::kStop : Command::Kind::kHeartbeat;
    c.seq = sequence(f[2]);
  } else {
    throw ProtocolError("command: unknown type " + quoted(f[1]) + " (VEL, STOP or HB)");
  }
  return c;
}

Ack parse_ack(std::string_view d) {
  const auto f = fields_of(d);
  if (f.size() < 2 || f[1] != "ACK")
    throw ProtocolError("robot message: " + (f.size() < 2 ? std::string("no type") : quoted(f[1])) +
                        " is not ACK");
  expect_count(f, 8, "ACK");
  Ack a;
  a.seq = sequence(f[2]);
  a.t_ms = integer<uint64_t>(f[3], "ACK t_ms");
  a.left = number(f[4], "ACK left (m)", 1e6);
  a.right = number(f[5], "ACK right (m)", 1e6);
  const unsigned bumps = integer<unsigned>(f[6], "ACK bumps");
  if (bumps > 15) throw ProtocolError("ACK bumps: " + quoted(f[6]) + " has bits above 3");
  a.bumps = static_cast<uint8_t>(bumps);
  if (f[7] != "0" && f[7] != "1")
    throw ProtocolError("ACK stopped: " + quoted(f[7]) + " is not 0 or 1");
  a.stopped = f[7] == "1";
  return a;
}

}  // namespace pushbench::link
