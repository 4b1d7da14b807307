// The robot link's shared key (docs/ROBOT_LINK.md, "The key"): 32 random bytes in a file only its
// owner can read, given to the controller and to the robot with --key FILE. libsodium's generator
// makes it (pushbench robot-key); nothing else of libsodium shows here.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace pushbench::link {

constexpr size_t kKeyBytes = 32;
using LinkKey = std::array<uint8_t, kKeyBytes>;

/// Reads the key in `path`: a regular file of exactly 32 bytes that neither its group nor others
/// may read or write. Throws InputError with one line naming the file and what is wrong.
LinkKey load_key(const std::string& path);
/// Writes a new random key to `path`, created with mode 0600; refuses (InputError) to overwrite
/// a file that is there, so that a robot's key is never lost by a slip.
void write_new_key(const std::string& path);

}  // namespace pushbench::link
