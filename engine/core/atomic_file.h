// Files that survive a crash: whole-file writes that never leave a half-written file under the
// final name, and append-only logs synced line by line. And secrets' files: kept from other
// users, never overwritten.
#pragma once

#include <cstdio>
#include <string>

namespace pushbench {

/// Writes `text` to a temp file beside `path`, fsyncs it, renames it over `path` and fsyncs the
/// directory. Throws InputError naming `path` when any step fails; the temp file is removed.
void write_file_atomically(const std::string& path, const std::string& text);

/// Makes the directories `path` lies in (none when it names no directory). Throws InputError
/// naming the directory when it cannot be made.
void make_parent_directories(const std::string& path);

/// Throws InputError ("FLAG PATH: ...", one line) unless `path` is a regular file that neither
/// its group nor others may read or write (a token's or a key's file).
void require_private_file(const std::string& path, const std::string& flag);
/// Creates `path` with mode 0600 holding `bytes`, synced; refuses (InputError naming it) when a
/// file is there already.
void write_new_private_file(const std::string& path, const std::string& bytes);

/// A file written by appending, each write flushed and (with `sync`) synced to disk, so that a
/// crash loses at most the write in flight.
class SyncedAppender {
 public:
  /// Opens `path`, truncating it or appending to it. Throws InputError naming it.
  SyncedAppender(const std::string& path, bool truncate, bool sync = true);
  ~SyncedAppender();
  SyncedAppender(const SyncedAppender&) = delete;
  SyncedAppender& operator=(const SyncedAppender&) = delete;
  /// Throws InputError naming the file when the write fails.
  void write(const std::string& text);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  bool sync_;
};

}  // namespace pushbench
