// The MJPEG wire that robot-sim's camera server and the controller's camera client share: the
// part boundary, the size limits, and blocking socket helpers.
#pragma once

#include <atomic>
#include <cstddef>
#include <string>

namespace pushbench::camera::mjpeg {

inline constexpr size_t kMaxHead = 8 * 1024;          // bytes of an HTTP head or a part's headers
inline constexpr size_t kMaxPart = 32 * 1024 * 1024;  // bytes of one JPEG
inline constexpr char kBoundary[] = "pushbenchframe";

/// Sends all `n` bytes; false when the peer is gone.
bool send_all(int fd, const char* p, size_t n);
/// Waits until `fd` is readable or `timeout_ms` passes; false on timeout, an error or `stop`.
bool wait_readable(int fd, int timeout_ms, const std::atomic<bool>& stop);
/// `s` in lower case (ASCII).
std::string lower(std::string s);

}  // namespace pushbench::camera::mjpeg
