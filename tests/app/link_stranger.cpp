// A hostile host for the robot link's process tests (robot_link_test.sh, case hostile): sends
// to a robot's UDP port what a stranger on the network could.
//   link_stranger PORT stranger   until killed: PB1's HB 1, VEL and STOP 4294967295, and PB2's
//                                 HELLO, session lines and ACKs with made-up nonces and MACs,
//                                 from one socket, a round every millisecond or so
//   link_stranger PORT flood N    N junk datagrams in one burst (random bytes, oversized ones,
//                                 PB1 and PB2 lookalikes), then prints "sent N" and exits
// Seeded (std::mt19937 seed 1), so that a run sends the same bytes each time.
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "link/transport/udp_socket.h"

namespace {

std::mt19937 rng(1);

std::string hex(size_t digits) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(digits, '0');
  for (char& c : s) c = kDigits[rng() % 16];
  return s;
}

/// One made-up datagram of kind `k` (0-7).
std::string junk(unsigned k) {
  switch (k % 8) {
    case 0:
      return "PB1 HB 1\n";
    case 1:
      return "PB1 VEL " + std::to_string(rng() % 4000000000u + 1) + " 1.0 0\n";
    case 2:
      return "PB1 STOP 4294967295\n";
    case 3:
      return "PB2 HELLO " + hex(32) + " " + hex(64) + "\n";
    case 4:
      return "PB2 " + hex(16) + " VEL " + std::to_string(rng() % 1000 + 1) + " 1.000000 0.000000 " +
             hex(64) + "\n";
    case 5:
      return "PB2 " + hex(16) + " ACK 1 0 0 0 0 0 " + hex(64) + "\n";
    case 6: {
      std::string b(rng() % 300, '\0');
      for (char& c : b) c = static_cast<char>(rng());
      return b;
    }
    default:
      return std::string(1400, 'P');
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: link_stranger PORT stranger | PORT flood N\n");
    return 2;
  }
  const int port = std::atoi(argv[1]);
  const std::string mode = argv[2];
  pushbench::link::UdpSocket s =
      pushbench::link::UdpSocket::connect({"127.0.0.1", static_cast<uint16_t>(port)});
  if (mode == "flood" && argc == 4) {
    const long n = std::atol(argv[3]);
    for (long i = 0; i < n; ++i) s.send(junk(static_cast<unsigned>(rng())));
    std::printf("sent %ld\n", n);
    return 0;
  }
  if (mode == "stranger") {
    std::printf("stranger: sending\n");
    std::fflush(stdout);
    for (;;) {
      for (unsigned k = 0; k < 6; ++k) s.send(junk(k));
      s.receive(1);  // a millisecond between rounds (and whatever the robot answers, read)
    }
  }
  std::fprintf(stderr, "link_stranger: unknown mode %s\n", mode.c_str());
  return 2;
}
