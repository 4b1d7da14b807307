// A serial port for `serial:/dev/ttyXXX` (the Create 2's 115200 baud, 8N1, raw), and the
// pseudo-terminal robot-sim serves a simulated Create 2 on. POSIX termios inside
// serial_port.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "link/transport/udp_socket.h"  // LinkError

namespace pushbench::link {

class SerialPort {
 public:
  /// Opens `path` raw at 115200 baud; throws LinkError naming it.
  static SerialPort open(const std::string& path);
  /// A new pseudo-terminal's master side, raw; `slave` gets the path a controller opens.
  static SerialPort open_pty(std::string* slave);
  SerialPort(SerialPort&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  SerialPort& operator=(SerialPort&& o) noexcept;
  ~SerialPort();

  /// Writes all of `bytes`, waiting up to 200 ms for room (or, `wait` false, dropping what does
  /// not fit, as a line nobody reads); false when the other side is gone or reads nothing.
  /// `written`, when given, gets how many bytes went (fewer than all: a short write).
  bool write(const std::vector<uint8_t>& bytes, bool wait = true, size_t* written = nullptr);
  /// Appends what has come within `timeout_ms` (0: what is there) to `out`; false when the
  /// other side is gone (a pty's slave closed reads as EIO).
  bool read(int timeout_ms, std::vector<uint8_t>& out);

 private:
  explicit SerialPort(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace pushbench::link
