// libFuzzer target: the robot link's readers on any bytes, as a datagram or a serial stream
// would bring them. A datagram is accepted (then what it says is within the protocol's limits
// and reads back the same when written) or refused with ProtocolError; the OI stream parser
// takes anything, in any pieces, and gives the same frames however the bytes are split.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_outcome.h"
#include "link/protocol/create2_oi.h"
#include "link/protocol/udp_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace pushbench::link;
  namespace fuzz = pushbench::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Command c = parse_command(text);
    if (c.seq == 0 || !(std::abs(c.v) <= kMaxSpeed) || !(std::abs(c.omega) <= kMaxTurnRate))
      std::abort();
    const Command again = parse_command(format(c));
    if (again.kind != c.kind || again.seq != c.seq || std::abs(again.v - c.v) > 1e-6 ||
        std::abs(again.omega - c.omega) > 1e-6)
      std::abort();
    fuzz::report("command");
  } catch (const ProtocolError&) {
    fuzz::report("no command");
  }
  try {
    const Ack a = parse_ack(text);
    if (a.seq == 0 || a.bumps > 15 || parse_ack(format(a)).seq != a.seq) std::abort();
    fuzz::report("ack");
  } catch (const ProtocolError&) {
    fuzz::report("no ack");
  }
  oi::StreamParser whole, split;
  const auto all = whole.feed(data, size);
  size_t n = 0;
  for (size_t at = 0; at < size; at += 3)
    n += split.feed(data + at, std::min<size_t>(3, size - at)).size();
  if (n != all.size() || split.bad_frames() != whole.bad_frames()) std::abort();
  fuzz::report(std::to_string(n) + " sensor frames");
  return 0;
}
