#include "link/protocol/link_key.h"

#include <sodium.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace pushbench::link {

namespace {
void start_sodium() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium could not start (sodium_init)");
}
}  // namespace

LinkKey load_key(const std::string& path) {
  require_private_file(path, "--key");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("--key " + path + ": cannot be read");
  // One byte more than a key: a longer file is not a key.
  std::vector<char> bytes(kKeyBytes + 1);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const auto n = static_cast<size_t>(in.gcount());
  if (n != kKeyBytes)
    throw InputError("--key " + path + ": " + (n > kKeyBytes ? "more than" : std::to_string(n)) +
                     (n > kKeyBytes ? " 32 bytes" : " bytes") +
                     ", a key is 32 (pushbench robot-key --out FILE makes one)");
  LinkKey key{};
  for (size_t i = 0; i < kKeyBytes; ++i) key[i] = static_cast<uint8_t>(bytes[i]);
  return key;
}

void write_new_key(const std::string& path) {
  start_sodium();
  std::string bytes(kKeyBytes, '\0');
  randombytes_buf(bytes.data(), bytes.size());
  make_parent_directories(path);
  write_new_private_file(path, bytes);
  sodium_memzero(bytes.data(), bytes.size());
}

}  // namespace pushbench::link
