#include "engine/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "engine/core/error.h"

namespace pushbench {

namespace {
void write_all(int fd, const std::string& text, const std::string& path) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
}
}  // namespace

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string name = ".";  // hidden temp file next to the target, so rename stays on one filesystem
  name += target.filename().string();
  name += ".XXXXXX";
  std::string tmpl = (dir / name).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw InputError(path + ": cannot write: " + std::strerror(errno));
  try {
    ::fchmod(fd, 0644);  // mkstemp makes 0600; these are ordinary data files
    write_all(fd, text, path);
    if (::fsync(fd) != 0) throw InputError(path + ": fsync failed: " + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw;
  }
  ::close(fd);
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmpl.c_str());
    throw InputError(path + ": cannot replace: " + why);
  }
  // Make the rename itself durable.
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

SyncedAppender::SyncedAppender(const std::string& path, bool truncate, bool sync)
    : path_(path), sync_(sync) {
  f_ = std::fopen(path.c_str(), truncate ? "wb" : "ab");
  if (!f_) throw InputError(path + ": cannot write: " + std::strerror(errno));
}

SyncedAppender::~SyncedAppender() {
  if (f_) std::fclose(f_);
}

void SyncedAppender::write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() || std::fflush(f_) != 0)
    throw InputError(path_ + ": write failed: " + std::strerror(errno));
  if (sync_) ::fdatasync(::fileno(f_));
}

void require_private_file(const std::string& path, const std::string& flag) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(flag + " " + path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(flag + " " + path + ": not a regular file");
  if (st.st_mode & (S_IRWXG | S_IRWXO))
    throw InputError(flag + " " + path + ": other users may read it; chmod 600 " + path);
}

void write_new_private_file(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    throw InputError(path + (errno == EEXIST ? std::string(": a file is there already; not "
                                                           "overwritten (remove it first)")
                                             : ": " + std::string(std::strerror(errno))));
  try {
    write_all(fd, bytes, path);
    if (::fsync(fd) != 0) throw InputError(path + ": fsync failed: " + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    ::unlink(path.c_str());
    throw;
  }
  ::close(fd);
}

void make_parent_directories(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create directory: " + ec.message());
}

}  // namespace pushbench
